// Recording an episode: the MP4 has duration x fps frames, PNGs have the requested size, and the
// log is byte-identical with and without recording (recording never changes the simulation).
#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "harness/episode.h"
#include "harness/recording_hook.h"
#include "harness_test_util.h"
#include "sage_core/planners/social_force_planner.h"

namespace sage {
namespace {

using testing::ReadFile;
using testing::TempDir;

int FfprobeFrames(const std::string& path) {
  const std::string command =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of csv=p=0 '" +
      path + "'";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return -1;
  int frames = -1;
  if (std::fscanf(pipe.get(), "%d", &frames) != 1) return -1;
  return frames;
}

TEST(RecordedEpisodeTest, VideoFramesPngSizeAndIdenticalLogs) {
  const Scenario scenario = LoadScenario(SAGE_SOURCE_DIR "/scenarios/crossing.json");
  EpisodeConfig config;
  config.duration = 2.0;
  config.offscreen_width = 320;
  config.offscreen_height = 240;

  SocialForcePlanner plain_planner;
  const EpisodeResult plain = RunEpisode(scenario, plain_planner, config, TempDir("plain"));

  const std::string dir = TempDir("recorded");
  RecorderOptions options;
  options.width = 320;
  options.height = 240;
  options.fps = 10.0;
  options.duration = config.duration;
  options.mp4_path = dir + "/episode.mp4";
  options.png_dir = dir + "/frames";
  options.png_every = 5;
  RecordingHook hook(options);
  SocialForcePlanner recorded_planner;
  const EpisodeResult recorded = RunEpisode(scenario, recorded_planner, config, dir, &hook);
  ASSERT_FALSE(recorded.failed) << recorded.failure;

  EXPECT_EQ(ReadFile(plain.out_dir + "/log.jsonl"), ReadFile(dir + "/log.jsonl"));
  EXPECT_EQ(ReadFile(plain.out_dir + "/events.jsonl"), ReadFile(dir + "/events.jsonl"));
  EXPECT_EQ(ReadFile(plain.out_dir + "/plans.jsonl"), ReadFile(dir + "/plans.jsonl"));

  EXPECT_EQ(hook.stats().frames, 20);  // 2 s x 10 fps
  EXPECT_EQ(FfprobeFrames(options.mp4_path), 20);
  int pngs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(options.png_dir)) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    ASSERT_TRUE(png_image_begin_read_from_file(&image, entry.path().c_str()));
    EXPECT_EQ(image.width, 320u);
    EXPECT_EQ(image.height, 240u);
    png_image_free(&image);
    ++pngs;
  }
  EXPECT_EQ(pngs, 4);  // frames 0, 5, 10, 15
}

}  // namespace
}  // namespace sage
