#include "common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace sage {
namespace {

// Owns the temporary: closes the descriptor and, unless released, removes the file.
class TempFile {
 public:
  explicit TempFile(const std::string& target) : name_(target + ".XXXXXX") {
    std::vector<char> pattern(name_.begin(), name_.end());
    pattern.push_back('\0');
    fd_ = mkstemp(pattern.data());
    created_ = fd_ >= 0;
    if (created_) name_.assign(pattern.data());
  }
  ~TempFile() {
    if (fd_ >= 0) close(fd_);
    if (created_ && !released_) unlink(name_.c_str());
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  bool ok() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  const std::string& name() const { return name_; }
  bool Close() {
    const int rc = close(fd_);
    fd_ = -1;
    return rc == 0;
  }
  void Release() { released_ = true; }

 private:
  std::string name_;
  int fd_ = -1;
  bool created_ = false;
  bool released_ = false;  // renamed into place: nothing to remove
};

[[noreturn]] void Fail(const std::string& path, int error) {
  throw std::runtime_error(path + ": cannot write: " + std::strerror(error));
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  TempFile temp(path);
  if (!temp.ok()) Fail(path, errno);
  // mkstemp creates 0600; scenario and scene files are ordinary shared outputs.
  if (fchmod(temp.fd(), 0644) != 0) Fail(path, errno);
  size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = write(temp.fd(), contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      Fail(path, errno);
    }
    written += static_cast<size_t>(n);
  }
  if (fsync(temp.fd()) != 0) Fail(path, errno);
  if (!temp.Close()) Fail(path, errno);
  if (std::rename(temp.name().c_str(), path.c_str()) != 0) Fail(path, errno);
  temp.Release();
}

}  // namespace sage
