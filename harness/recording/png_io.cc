#include "harness/recording/png_io.h"

#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "harness/recording/recording_error.h"

namespace sage {
namespace {

// Frees what libpng allocated for a png_image (its png_struct and png_info) on every path.
class PngImage {
 public:
  PngImage() {
    std::memset(&image_, 0, sizeof(image_));
    image_.version = PNG_IMAGE_VERSION;
  }
  ~PngImage() { png_image_free(&image_); }
  PngImage(const PngImage&) = delete;
  PngImage& operator=(const PngImage&) = delete;
  png_image* get() { return &image_; }
  const char* message() const { return image_.message; }

 private:
  png_image image_;
};

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

}  // namespace

void WritePng(const std::string& path, int width, int height, const unsigned char* rgb) {
  const auto fail = [&](const std::string& reason) {
    return RecordingError(path + ": cannot write PNG: " + reason);
  };
  if (width <= 0 || height <= 0 || rgb == nullptr) throw fail("empty image");
  PngImage image;
  image.get()->width = static_cast<png_uint_32>(width);
  image.get()->height = static_cast<png_uint_32>(height);
  image.get()->format = PNG_FORMAT_RGB;
  image.get()->flags = PNG_IMAGE_FLAG_FAST;  // frames are many: favour speed over size

  // Encode in memory first so that a failure leaves no file behind.
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(*image.get());
  std::vector<unsigned char> encoded(size);
  if (!png_image_write_to_memory(image.get(), encoded.data(), &size, 0, rgb, 0, nullptr)) {
    throw fail(image.message());
  }

  std::string temp_name = path + ".XXXXXX";
  const int fd = mkstemp(temp_name.data());
  if (fd < 0) throw fail(std::strerror(errno));
  File file(fdopen(fd, "wb"));
  if (file == nullptr) {
    const int error = errno;
    close(fd);
    unlink(temp_name.c_str());
    throw fail(std::strerror(error));
  }
  const bool written = std::fwrite(encoded.data(), 1, size, file.get()) == size;
  const bool closed = std::fclose(file.release()) == 0;
  if (!written || !closed) {
    const int error = errno;
    unlink(temp_name.c_str());
    throw fail(std::strerror(error));
  }
  // mkstemp makes the file private; frames are ordinary outputs.
  chmod(temp_name.c_str(), 0644);
  if (std::rename(temp_name.c_str(), path.c_str()) != 0) {
    const int error = errno;
    unlink(temp_name.c_str());
    throw fail(std::strerror(error));
  }
}

RgbImage ReadPng(const std::string& path) {
  const auto fail = [&](const std::string& reason) {
    return RecordingError(path + ": cannot read PNG: " + reason);
  };
  File file(std::fopen(path.c_str(), "rb"));
  if (file == nullptr) throw fail(std::strerror(errno));
  PngImage image;
  if (!png_image_begin_read_from_stdio(image.get(), file.get())) throw fail(image.message());
  image.get()->format = PNG_FORMAT_RGB;
  RgbImage result;
  result.width = static_cast<int>(image.get()->width);
  result.height = static_cast<int>(image.get()->height);
  result.pixels.resize(PNG_IMAGE_SIZE(*image.get()));
  if (!png_image_finish_read(image.get(), nullptr, result.pixels.data(), 0, nullptr)) {
    throw fail(image.message());
  }
  return result;
}

}  // namespace sage
