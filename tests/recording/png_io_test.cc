#include "harness/recording/png_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "harness/recording/recording_error.h"
#include "tests/recording/recording_test_util.h"

namespace sage {
namespace {

TEST(PngIo, RoundTripsEveryPixel) {
  const auto dir = testing_util::ScratchDir("png_round_trip");
  RgbImage image;
  image.width = 7;  // odd sizes catch stride mistakes
  image.height = 5;
  for (int row = 0; row < image.height; ++row) {
    for (int column = 0; column < image.width; ++column) {
      image.pixels.push_back(static_cast<unsigned char>(30 * column));
      image.pixels.push_back(static_cast<unsigned char>(50 * row));
      image.pixels.push_back(static_cast<unsigned char>(255 - 7 * (row * 7 + column)));
    }
  }
  const std::string path = (dir / "pattern.png").string();
  WritePng(path, image);
  const RgbImage back = ReadPng(path);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.pixels, image.pixels);
  // Only the file itself: the temporary was renamed into place.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1);
  std::filesystem::remove_all(dir);
}

TEST(PngIo, UnreadableFilesAreErrorsNamingTheFile) {
  const auto dir = testing_util::ScratchDir("png_errors");
  const std::string missing = (dir / "missing.png").string();
  try {
    ReadPng(missing);
    FAIL() << "no error";
  } catch (const RecordingError& error) {
    EXPECT_EQ(std::string(error.what()), missing + ": cannot read PNG: No such file or directory");
  }
  const std::string text = (dir / "text.png").string();
  std::ofstream(text) << "not a png";
  try {
    ReadPng(text);
    FAIL() << "no error";
  } catch (const RecordingError& error) {
    EXPECT_EQ(std::string(error.what()).rfind(text + ": cannot read PNG: ", 0), 0u) << error.what();
  }
  const unsigned char pixel[3] = {1, 2, 3};
  const std::string no_dir = (dir / "no_such_dir" / "x.png").string();
  EXPECT_THROW(WritePng(no_dir, 1, 1, pixel), RecordingError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sage
