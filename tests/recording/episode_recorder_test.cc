#include "harness/recording/episode_recorder.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>

#include "harness/recording/png_io.h"
#include "harness/recording/recording_error.h"
#include "tests/recording/recording_test_util.h"

namespace sage {
namespace {

namespace fs = std::filesystem;

// "key=value" lines of ffprobe about the first video stream, decoding every frame to count it.
std::map<std::string, std::string> Probe(const std::string& path) {
  const std::string command =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width,height,r_frame_rate,codec_name,pix_fmt "
      "-of default=noprint_wrappers=1 '" +
      path + "'";
  std::map<std::string, std::string> fields;
  std::FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return fields;
  char line[256];
  while (std::fgets(line, sizeof(line), pipe) != nullptr) {
    std::string text(line);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    const size_t equals = text.find('=');
    if (equals != std::string::npos) fields[text.substr(0, equals)] = text.substr(equals + 1);
  }
  pclose(pipe);
  return fields;
}

RecorderOptions Small() {
  RecorderOptions options;
  options.width = 320;
  options.height = 240;
  options.shadows = false;
  options.multisamples = 0;
  return options;
}

// Steps the physics until `duration`, asking the recorder before each step and on the final
// state, as the episode loop does; returns the number of Capture calls that rendered.
int RunEpisode(const mjModel* model, mjData* data, double duration, EpisodeRecorder* recorder,
               const OverlayFrame& overlay = {}) {
  int captures = 0;
  while (true) {
    if (recorder->Due(data->time) && recorder->Capture(model, data, overlay) > 0) ++captures;
    if (data->time >= duration - 1e-9) break;
    mj_step(model, data);
  }
  return captures;
}

TEST(EpisodeRecorder, OneSecondAtTenFpsGivesTenMp4FramesAndPngsOfTheRequestedSize) {
  const fs::path dir = testing_util::ScratchDir("recorder_mp4");
  const auto model = testing_util::LoadFixture();
  auto data = testing_util::MakeForwardData(model.get());
  RecorderOptions options = Small();
  options.fps = 10;
  options.duration = 1.0;
  options.mp4_path = (dir / "episode.mp4").string();
  options.png_dir = (dir / "frames").string();
  options.png_every = 3;
  EpisodeRecorder recorder(options);
  OverlayFrame overlay;
  overlay.planner = "test";
  overlay.goals = {{5, 3}};
  EXPECT_EQ(RunEpisode(model.get(), data.get(), 1.0, &recorder, overlay), 10);
  EXPECT_FALSE(recorder.Due(data->time));  // t = 1.0 is the end, not an eleventh frame
  EXPECT_NEAR(data->time, 1.0, 1e-9);
  EXPECT_FALSE(fs::exists(options.mp4_path)) << "the video appears only on Finish";
  const RecordingStats stats = recorder.Finish();
  EXPECT_EQ(stats.frames, 10);
  EXPECT_EQ(stats.renders, 10);
  EXPECT_EQ(stats.png_files, 4);  // frames 0, 3, 6, 9
  EXPECT_EQ(stats.dropped_overlay_geoms, 0);
  EXPECT_GT(stats.render_seconds, 0.0);
  EXPECT_GT(stats.readback_seconds, 0.0);
  EXPECT_GT(stats.encode_seconds, 0.0);
  EXPECT_GT(stats.png_seconds, 0.0);

  ASSERT_TRUE(fs::exists(options.mp4_path));
  const auto probe = Probe(options.mp4_path);
  EXPECT_EQ(probe.at("nb_read_frames"), "10");
  EXPECT_EQ(probe.at("width"), "320");
  EXPECT_EQ(probe.at("height"), "240");
  EXPECT_EQ(probe.at("r_frame_rate"), "10/1");
  EXPECT_EQ(probe.at("codec_name"), "h264");
  EXPECT_EQ(probe.at("pix_fmt"), "yuv420p");

  for (const char* name :
       {"frame_000000.png", "frame_000003.png", "frame_000006.png", "frame_000009.png"}) {
    const RgbImage image = ReadPng((fs::path(options.png_dir) / name).string());
    EXPECT_EQ(image.width, 320) << name;
    EXPECT_EQ(image.height, 240) << name;
    EXPECT_GT(testing_util::PixelVariance(image.pixels), 100.0) << name;
  }
  EXPECT_FALSE(fs::exists(fs::path(options.png_dir) / "frame_000001.png"));

  // The video's first frame, decoded, is the first PNG up to H.264's loss: the rows, their
  // order and the channels went to ffmpeg as they should.
  const std::string decoded = (dir / "decoded.png").string();
  ASSERT_EQ(
      std::system(("ffmpeg -v error -y -i '" + options.mp4_path + "' -frames:v 1 '" + decoded + "'")
                      .c_str()),
      0);
  const RgbImage first_png = ReadPng((fs::path(options.png_dir) / "frame_000000.png").string());
  const RgbImage first_video = ReadPng(decoded);
  ASSERT_EQ(first_video.pixels.size(), first_png.pixels.size());
  double difference = 0.0;
  for (size_t i = 0; i < first_png.pixels.size(); ++i) {
    difference += std::abs(int(first_png.pixels[i]) - int(first_video.pixels[i]));
  }
  EXPECT_LT(difference / first_png.pixels.size(), 4.0);  // 1.7 measured
  fs::remove(decoded);
  // Nothing else: no temporaries or ffmpeg logs left beside the video.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
  fs::remove_all(dir);
}

// Render threads change when a frame is drawn, not what: every PNG of a threaded recording (3
// workers, more than the frames in flight at the start) equals the one rendered in Capture, in
// the same order, with overlays that change from frame to frame.
TEST(EpisodeRecorder, RenderThreadsGiveTheSameFramesInTheSameOrder) {
  const fs::path dir = testing_util::ScratchDir("recorder_threads");
  const auto model = testing_util::LoadFixture();
  std::vector<std::string> folders;
  for (const int threads : {0, 3}) {
    auto data = testing_util::MakeForwardData(model.get());
    RecorderOptions options = Small();
    options.fps = 20;
    options.duration = 0.8;
    options.render_threads = threads;
    options.png_dir = (dir / ("threads" + std::to_string(threads))).string();
    EpisodeRecorder recorder(options);
    int captures = 0;
    while (true) {
      if (recorder.Due(data->time)) {
        OverlayFrame overlay;
        overlay.time = data->time;
        overlay.goals = {{-4.0 + 10.0 * data->time, 1.0}};  // moves: frames differ
        if (recorder.Capture(model.get(), data.get(), overlay) > 0) ++captures;
      }
      if (data->time >= 0.8 - 1e-9) break;
      mj_step(model.get(), data.get());
    }
    EXPECT_EQ(captures, 16);
    const RecordingStats stats = recorder.Finish();
    EXPECT_EQ(stats.frames, 16);
    EXPECT_EQ(stats.png_files, 16);
    folders.push_back(options.png_dir);
  }
  for (int slot = 0; slot < 16; ++slot) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06d.png", slot);
    const RgbImage inline_frame = ReadPng((fs::path(folders[0]) / name).string());
    const RgbImage threaded = ReadPng((fs::path(folders[1]) / name).string());
    EXPECT_EQ(inline_frame.pixels, threaded.pixels) << name;
  }
  const RgbImage first = ReadPng((fs::path(folders[0]) / "frame_000000.png").string());
  const RgbImage last = ReadPng((fs::path(folders[0]) / "frame_000015.png").string());
  EXPECT_NE(first.pixels, last.pixels);
  fs::remove_all(dir);
}

TEST(EpisodeRecorder, FrameTimesFollowSimulatedTimeNotPhysicsSteps) {
  const auto model = testing_util::LoadFixture();
  {
    // 500 Hz physics, 30 fps: one frame per 1/30 s.
    auto data = testing_util::MakeForwardData(model.get());
    RecorderOptions options = Small();
    options.fps = 30;
    options.duration = 1.0;
    EpisodeRecorder recorder(options);
    RunEpisode(model.get(), data.get(), 1.0, &recorder);
    EXPECT_EQ(recorder.Finish().frames, 30);
  }
  {
    // 7 fps over 1 s: frames at 0, 1/7, ..., 6/7.
    auto data = testing_util::MakeForwardData(model.get());
    RecorderOptions options = Small();
    options.fps = 7;
    options.duration = 1.0;
    EpisodeRecorder recorder(options);
    RunEpisode(model.get(), data.get(), 1.0, &recorder);
    EXPECT_EQ(recorder.Finish().frames, 7);
  }
  {
    // Physics at 10 Hz, video at 20 fps: each render fills two frame slots, the final state
    // (t = 1) the slot of t = 0.95.
    auto slow = testing_util::LoadFixture();
    slow->opt.timestep = 0.1;
    auto data = testing_util::MakeForwardData(slow.get());
    RecorderOptions options = Small();
    options.fps = 20;
    options.duration = 1.0;
    EpisodeRecorder recorder(options);
    RunEpisode(slow.get(), data.get(), 1.0, &recorder);
    const RecordingStats stats = recorder.Finish();
    EXPECT_EQ(stats.frames, 20);
    EXPECT_EQ(stats.renders, 11);
  }
}

TEST(EpisodeRecorder, DueAndCaptureAgreeOnTheFrameClock) {
  const auto model = testing_util::LoadFixture();
  auto data = testing_util::MakeForwardData(model.get());
  RecorderOptions options = Small();
  options.fps = 4;  // frames at 0, 0.25, 0.5, ...
  EpisodeRecorder recorder(options);
  EXPECT_TRUE(recorder.Due(0.0));
  EXPECT_EQ(recorder.Capture(model.get(), data.get(), {}), 1);
  EXPECT_FALSE(recorder.Due(0.0));
  EXPECT_FALSE(recorder.Due(0.2499));
  EXPECT_TRUE(recorder.Due(0.25 - 1e-12));  // accumulated rounding of 0.25
  data->time = 0.2;
  EXPECT_EQ(recorder.Capture(model.get(), data.get(), {}), 0) << "not due: nothing rendered";
  data->time = 0.8;  // slots 0.25, 0.5 and 0.75 are all due
  EXPECT_EQ(recorder.Capture(model.get(), data.get(), {}), 3);
  EXPECT_EQ(recorder.stats().frames, 4);
  EXPECT_EQ(recorder.stats().renders, 2);
  recorder.Finish();
  EXPECT_FALSE(recorder.Due(5.0));
  EXPECT_THROW(recorder.Capture(model.get(), data.get(), {}), RecordingError);
}

TEST(EpisodeRecorder, RecordingDoesNotChangeTheSimulation) {
  const auto model = testing_util::LoadFixture();
  auto plain = testing_util::MakeForwardData(model.get());
  auto recorded = testing_util::MakeForwardData(model.get());
  // Give the robots some motion so that contacts and friction matter.
  for (mjData* data : {plain.get(), recorded.get()}) {
    for (int i = 0; i < model->nv; ++i) data->qvel[i] = 0.3 * std::sin(1.7 * i + 0.4);
  }
  RecorderOptions options = Small();
  options.fps = 25;
  EpisodeRecorder recorder(options);
  OverlayFrame overlay;
  overlay.ellipses.push_back({{0, -1}, 0.0, 2.0, 1.0, Role::kPha});
  for (int step = 0; step < 250; ++step) {
    if (recorder.Due(recorded->time)) recorder.Capture(model.get(), recorded.get(), overlay);
    mj_step(model.get(), plain.get());
    mj_step(model.get(), recorded.get());
  }
  EXPECT_EQ(recorder.Finish().frames, 13);  // t = 0, 0.04, ..., 0.48 before the last step
  EXPECT_EQ(std::memcmp(plain->qpos, recorded->qpos, sizeof(mjtNum) * model->nq), 0);
  EXPECT_EQ(std::memcmp(plain->qvel, recorded->qvel, sizeof(mjtNum) * model->nv), 0);
  EXPECT_EQ(plain->time, recorded->time);
}

TEST(EpisodeRecorder, DisabledEglIsAClearRecordingError) {
  setenv("SAGE_DISABLE_EGL", "1", 1);
  try {
    EpisodeRecorder recorder(Small());
    unsetenv("SAGE_DISABLE_EGL");
    FAIL() << "no error";
  } catch (const RecordingError& error) {
    unsetenv("SAGE_DISABLE_EGL");
    EXPECT_STREQ(error.what(), "EGL: disabled by SAGE_DISABLE_EGL=1");
  }
  RecorderOptions options = Small();
  options.egl.disable = true;
  EXPECT_THROW(EpisodeRecorder recorder(options), RecordingError);
}

TEST(EpisodeRecorder, UnusableOptionsAreClearErrors) {
  const auto expect_error = [](const RecorderOptions& options, const std::string& message) {
    try {
      EpisodeRecorder recorder(options);
      ADD_FAILURE() << "no error for " << message;
    } catch (const RecordingError& error) {
      EXPECT_EQ(std::string(error.what()), message);
    }
  };
  RecorderOptions odd = Small();
  odd.width = 321;
  odd.mp4_path = "/tmp/never.mp4";
  expect_error(odd,
               "recording: options: an MP4 (H.264, yuv420p) needs an even width and height, got "
               "321x240");
  RecorderOptions no_ffmpeg = Small();
  no_ffmpeg.mp4_path = "/tmp/never.mp4";
  no_ffmpeg.ffmpeg = "sage-no-such-ffmpeg";
  expect_error(no_ffmpeg,
               "recording: options: mp4_path is set but the program \"sage-no-such-ffmpeg\" was "
               "not found (install ffmpeg, or leave mp4_path empty)");
  RecorderOptions zero_fps = Small();
  zero_fps.fps = 0;
  expect_error(zero_fps, "recording: options: fps must be positive");
  RecorderOptions png_every = Small();
  png_every.png_every = 0;
  expect_error(png_every, "recording: options: png_every must be at least 1");
  RecorderOptions threads = Small();
  threads.render_threads = 100;
  expect_error(threads, "recording: options: render_threads must be in [0, 16], got 100");
}

TEST(EpisodeRecorder, TooSmallOffscreenBufferFailsAtTheFirstCapture) {
  const auto model = testing_util::LoadFixture();
  auto data = testing_util::MakeForwardData(model.get());
  RecorderOptions options;
  options.width = 1920;
  options.height = 1080;
  EpisodeRecorder recorder(options);
  EXPECT_THROW(recorder.Capture(model.get(), data.get(), {}), RecordingError);
}

TEST(EpisodeRecorder, ADifferentModelMidEpisodeIsAnError) {
  const auto model = testing_util::LoadFixture();
  const auto other = testing_util::LoadFixture();
  auto data = testing_util::MakeForwardData(model.get());
  RecorderOptions options = Small();
  EpisodeRecorder recorder(options);
  recorder.Capture(model.get(), data.get(), {});
  data->time = 1.0;
  EXPECT_THROW(recorder.Capture(other.get(), data.get(), {}), RecordingError);
}

}  // namespace
}  // namespace sage
