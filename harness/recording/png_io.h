// PNG frames through libpng's simplified API: rgb24 images written atomically and read back
// (any PNG, converted to rgb24) for tests and tools.
#pragma once

#include <string>
#include <vector>

namespace sage {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> pixels;  // rgb24, top row first, 3 * width * height bytes
};

// Writes a temporary beside `path`, then renames it into place; throws RecordingError
// "<path>: cannot write PNG: <reason>".
void WritePng(const std::string& path, int width, int height, const unsigned char* rgb);
inline void WritePng(const std::string& path, const RgbImage& image) {
  WritePng(path, image.width, image.height, image.pixels.data());
}

// Throws RecordingError "<path>: cannot read PNG: <reason>".
RgbImage ReadPng(const std::string& path);

}  // namespace sage
