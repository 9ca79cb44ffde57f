// SHA-256 digests (OpenSSL) of files and strings: the checkpoint hash recorded with every result
// and the key of the dataset caches.
#pragma once

#include <string>

namespace sage {

std::string Sha256Hex(const std::string& bytes);
// Throws std::runtime_error naming the file when it cannot be read.
std::string Sha256File(const std::string& path);

}  // namespace sage
