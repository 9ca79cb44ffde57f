#include "harness/jsonl_writer.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "harness/mujoco_handles.h"

namespace sage {

JsonlWriter::JsonlWriter(const std::string& path)
    : path_(path), file_(std::fopen(path.c_str(), "w")) {
  if (!file_) throw HarnessError(path + ": cannot open for writing: " + std::strerror(errno));
}

void JsonlWriter::Write(const std::string& line) {
  std::FILE* f = file_.get();
  if (std::fwrite(line.data(), 1, line.size(), f) != line.size() || std::fputc('\n', f) == EOF ||
      std::fflush(f) != 0) {
    throw HarnessError(path_ + ": write failed: " + std::strerror(errno));
  }
}

}  // namespace sage
