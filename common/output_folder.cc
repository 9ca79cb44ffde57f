#include "common/output_folder.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "common/input_error.h"

namespace sage {

void CreateOutputFolder(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  const std::string name = what + " " + path + ": ";
  if (path.empty()) throw InputError(what + ": empty path");
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (fs::exists(status) && !fs::is_directory(status)) {
    throw InputError(name + "exists and is not a directory");
  }
  if (!fs::exists(status) && !fs::create_directories(path, error) && error) {
    throw InputError(name + "cannot create: " + error.message());
  }
  if (::access(path.c_str(), W_OK | X_OK) != 0) {
    throw InputError(name + "not writable: " + std::strerror(errno));
  }
}

}  // namespace sage
