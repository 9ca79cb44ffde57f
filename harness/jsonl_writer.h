// Append-only JSON-lines files flushed after every record, and atomic whole-file writes, so a log
// stays valid after a kill and a summary is either complete or absent.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

namespace sage {

class JsonlWriter {
 public:
  // Truncates or creates `path`; throws HarnessError naming the file on failure.
  explicit JsonlWriter(const std::string& path);
  // One record: a line without its newline (a JSON object in .jsonl files, a row in .csv files).
  void Write(const std::string& line);
  const std::string& path() const { return path_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::string path_;
  std::unique_ptr<std::FILE, FileCloser> file_;
};

}  // namespace sage
