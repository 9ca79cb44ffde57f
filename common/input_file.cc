#include "common/input_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "common/input_error.h"

namespace sage {

void CheckInputFile(const std::string& path, uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    throw InputError(
        path + ": cannot open file: " +
        (ec && ec != std::errc::no_such_file_or_directory ? ec.message() : "no such file"));
  }
  switch (status.type()) {
    case fs::file_type::regular:
      break;
    case fs::file_type::directory:
      throw InputError(path + ": is a directory, not a file");
    case fs::file_type::fifo:
      throw InputError(path + ": is a named pipe, not a regular file");
    case fs::file_type::character:
    case fs::file_type::block:
      throw InputError(path + ": is a device, not a regular file");
    case fs::file_type::socket:
      throw InputError(path + ": is a socket, not a regular file");
    default:
      throw InputError(path + ": is not a regular file");
  }
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path + ": cannot read file (" + ec.message() + ")");
  if (size > max_bytes) {
    throw InputError(path + ": is " + std::to_string(size) + " bytes, more than the limit " +
                     std::to_string(max_bytes));
  }
}

std::string ReadInputFile(const std::string& path, uintmax_t max_bytes) {
  CheckInputFile(path, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read file");
  return text.str();
}

}  // namespace sage
