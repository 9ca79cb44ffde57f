// The one input layer: regular files within a size limit are read; a missing file, a directory,
// a named pipe or a device is a one-line error naming the path, at once (never a hang).
#include "common/input_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/input_error.h"

namespace sage {
namespace {

class InputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() / ("input_file_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  std::filesystem::path dir_;
};

std::string ErrorOf(const std::string& path, uintmax_t max_bytes = kMaxTextInputBytes) {
  try {
    ReadInputFile(path, max_bytes);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(InputFileTest, ReadsARegularFileWhole) {
  std::ofstream(Path("a.json"), std::ios::binary) << "{\"a\": 1}\n";
  EXPECT_EQ(ReadInputFile(Path("a.json")), "{\"a\": 1}\n");
  std::ofstream(Path("empty.json")).flush();
  EXPECT_EQ(ReadInputFile(Path("empty.json")), "");
}

TEST_F(InputFileTest, WhatIsNotARegularFileIsRefusedByName) {
  EXPECT_EQ(ErrorOf(Path("absent.json")), Path("absent.json") + ": cannot open file: no such file");
  EXPECT_EQ(ErrorOf(dir_.string()), dir_.string() + ": is a directory, not a file");
  ASSERT_EQ(::mkfifo(Path("pipe").c_str(), 0600), 0);
  EXPECT_EQ(ErrorOf(Path("pipe")), Path("pipe") + ": is a named pipe, not a regular file");
  EXPECT_EQ(ErrorOf("/dev/zero"), "/dev/zero: is a device, not a regular file");
}

TEST_F(InputFileTest, AFileAboveTheLimitIsRefusedBeforeItIsRead) {
  std::ofstream(Path("big.json")) << std::string(1000, ' ');
  EXPECT_EQ(ErrorOf(Path("big.json"), 999),
            Path("big.json") + ": is 1000 bytes, more than the limit 999");
  EXPECT_EQ(ReadInputFile(Path("big.json"), 1000).size(), 1000u);
}

TEST_F(InputFileTest, ASymbolicLinkToARegularFileIsRead) {
  std::ofstream(Path("target.json")) << "[]";
  std::filesystem::create_symlink(Path("target.json"), Path("link.json"));
  EXPECT_EQ(ReadInputFile(Path("link.json")), "[]");
}

}  // namespace
}  // namespace sage
