#include "harness/recording/ffmpeg_video_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "harness/recording/recording_error.h"
#include "tests/recording/recording_test_util.h"

namespace sage {
namespace {

size_t FilesIn(const std::filesystem::path& dir) {
  return static_cast<size_t>(std::distance(std::filesystem::directory_iterator(dir),
                                           std::filesystem::directory_iterator()));
}

TEST(FindProgram, FindsFfmpegOnPathAndNothingForMissingNames) {
  EXPECT_FALSE(FindProgram("ffmpeg").empty());
  EXPECT_EQ(FindProgram("sage-no-such-program"), "");
  EXPECT_EQ(FindProgram("/nonexistent/ffmpeg"), "");
}

TEST(FfmpegVideoWriter, MissingProgramIsAClearError) {
  const auto dir = testing_util::ScratchDir("video_missing_program");
  VideoSettings settings;
  settings.ffmpeg = "/nonexistent/ffmpeg";
  const std::string path = (dir / "out.mp4").string();
  try {
    FfmpegVideoWriter writer(path, settings);
    FAIL() << "no error";
  } catch (const RecordingError& error) {
    EXPECT_EQ(std::string(error.what()),
              path +
                  ": cannot write video: the program \"/nonexistent/ffmpeg\" was not found "
                  "(install ffmpeg, or record PNG frames only)");
  }
  EXPECT_EQ(FilesIn(dir), 0u);
  std::filesystem::remove_all(dir);
}

TEST(FfmpegVideoWriter, OddFrameSizeIsRefused) {
  VideoSettings settings;
  settings.width = 641;
  EXPECT_THROW(FfmpegVideoWriter("/tmp/never.mp4", settings), RecordingError);
}

// An encoder option ffmpeg rejects makes it exit non-zero: the error carries its message and
// neither the video nor a temporary is left behind.
TEST(FfmpegVideoWriter, FfmpegFailureIsReportedWithItsMessage) {
  const auto dir = testing_util::ScratchDir("video_ffmpeg_fails");
  VideoSettings settings;
  settings.width = 64;
  settings.height = 48;
  settings.preset = "no-such-preset";
  const std::string path = (dir / "out.mp4").string();
  const std::vector<unsigned char> frame(3 * 64 * 48, 128);
  try {
    FfmpegVideoWriter writer(path, settings);
    for (int i = 0; i < 50; ++i) writer.WriteFrame(frame.data());
    writer.Finish();
    FAIL() << "no error";
  } catch (const RecordingError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind(path + ": cannot write video: ffmpeg", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  EXPECT_EQ(FilesIn(dir), 0u);
  std::filesystem::remove_all(dir);
}

TEST(FfmpegVideoWriter, AbandonedWriterLeavesNoFiles) {
  const auto dir = testing_util::ScratchDir("video_abandoned");
  VideoSettings settings;
  settings.width = 64;
  settings.height = 48;
  {
    FfmpegVideoWriter writer((dir / "out.mp4").string(), settings);
    const std::vector<unsigned char> frame(3 * 64 * 48, 200);
    writer.WriteFrame(frame.data());
  }
  EXPECT_EQ(FilesIn(dir), 0u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sage
