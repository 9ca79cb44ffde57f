#include "harness/jsonl_writer.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "harness/mujoco_handles.h"

namespace sage {

JsonlWriter::JsonlWriter(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "w")) {
  if (!file_) throw HarnessError(path + ": cannot open for writing: " + std::strerror(errno));
}

void JsonlWriter::Write(const std::string& line) {
  std::FILE* f = file_.get();
  if (std::fwrite(line.data(), 1, line.size(), f) != line.size() || std::fputc('\n', f) == EOF ||
      std::fflush(f) != 0) {
    throw HarnessError(path_ + ": write failed: " + std::strerror(errno));
  }
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr) throw HarnessError(tmp + ": cannot open for writing: " + std::strerror(errno));
  const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size() &&
                  std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  std::fclose(f);
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw HarnessError(path + ": cannot write atomically: " + std::strerror(errno));
  }
}

}  // namespace sage
