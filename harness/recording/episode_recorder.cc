#include "harness/recording/episode_recorder.h"

#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "harness/recording/png_io.h"
#include "harness/recording/recording_error.h"

namespace sage {
namespace {

// Slack on simulated time, far below any physics step, so that a frame due at 0.3 s is taken
// by the step whose accumulated time reads 0.29999999999.
constexpr double kTimeTolerance = 1e-6;

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

const RecorderOptions& Validated(const RecorderOptions& options) {
  const auto fail = [](const std::string& what) {
    return RecordingError("recording: options: " + what);
  };
  if (options.width <= 0 || options.height <= 0) {
    throw fail("width and height must be positive, got " + std::to_string(options.width) + "x" +
               std::to_string(options.height));
  }
  if (!(options.fps > 0.0) || !std::isfinite(options.fps)) throw fail("fps must be positive");
  if (!(options.duration >= 0.0) || !std::isfinite(options.duration)) {
    throw fail("duration must be finite and not negative");
  }
  if (options.png_every < 1) throw fail("png_every must be at least 1");
  if (options.render_threads < 0 || options.render_threads > 16) {
    throw fail("render_threads must be in [0, 16], got " + std::to_string(options.render_threads));
  }
  if (options.max_overlay_geoms < 0) throw fail("max_overlay_geoms must not be negative");
  if (!options.mp4_path.empty()) {
    if (options.width % 2 != 0 || options.height % 2 != 0) {
      throw fail("an MP4 (H.264, yuv420p) needs an even width and height, got " +
                 std::to_string(options.width) + "x" + std::to_string(options.height));
    }
    if (FindProgram(options.ffmpeg).empty()) {
      throw fail("mp4_path is set but the program \"" + options.ffmpeg +
                 "\" was not found (install ffmpeg, or leave mp4_path empty)");
    }
  }
  if (!options.png_dir.empty()) {
    std::error_code error;
    std::filesystem::create_directories(options.png_dir, error);
    if (error) throw fail(options.png_dir + ": cannot create the PNG folder: " + error.message());
  }
  return options;
}

}  // namespace

EpisodeRecorder::EpisodeRecorder(const RecorderOptions& options)
    : options_(Validated(options)), gl_(options.egl) {
  mjv_defaultCamera(&camera_);
}

EpisodeRecorder::~EpisodeRecorder() = default;

int EpisodeRecorder::SlotsDueBy(double sim_time) const {
  if (!std::isfinite(sim_time) || sim_time < -kTimeTolerance) return 0;
  const double reached = std::floor((sim_time + kTimeTolerance) * options_.fps) + 1.0;
  double slots = reached;
  if (options_.duration > 0.0) {
    slots = std::min(slots, std::ceil(options_.duration * options_.fps - kTimeTolerance));
  }
  return static_cast<int>(std::min(slots, static_cast<double>(INT_MAX)));
}

bool EpisodeRecorder::Due(double sim_time) const {
  return !finished_ && SlotsDueBy(sim_time) > next_slot_;
}

RenderSettings EpisodeRecorder::Settings() const {
  RenderSettings settings;
  settings.width = options_.width;
  settings.height = options_.height;
  settings.max_overlay_geoms = options_.max_overlay_geoms;
  settings.shadows = options_.shadows;
  settings.multisamples = options_.multisamples;
  settings.shadow_size = options_.shadow_size;
  settings.reflections = options_.reflections;
  settings.side_panel = options_.side_panel;
  return settings;
}

int EpisodeRecorder::Capture(const mjModel* model, const mjData* data,
                             const OverlayFrame& overlay) {
  if (finished_) throw RecordingError("recording: Capture after Finish");
  if (model == nullptr || data == nullptr) throw RecordingError("recording: no model or data");
  const int slots = SlotsDueBy(data->time);
  if (slots <= next_slot_) return 0;

  if (model_ == nullptr) {
    if (options_.camera.mode == CameraSpec::Mode::kOverview) {
      arena_ = options_.camera.arena ? *options_.camera.arena : ArenaBoundsFromWalls(model);
    } else {
      followed_body_ = FollowedBodyId(model, options_.camera);
    }
    if (options_.render_threads > 0) {
      pipeline_ = std::make_unique<RenderPipeline>(model, Settings(), options_.egl,
                                                   options_.render_threads);
    } else {
      renderer_ = std::make_unique<OffscreenRenderer>(gl_, model, Settings());
    }
    model_ = model;
  } else if (model_ != model) {
    throw RecordingError("recording: Capture got a different model than the episode's first");
  }

  const mjrRect& view =
      pipeline_ != nullptr ? pipeline_->layout().scene : renderer_->layout().scene;
  camera_ = options_.camera.mode == CameraSpec::Mode::kOverview
                ? OverviewCamera(arena_, options_.camera.margin, model->vis.global.fovy,
                                 static_cast<double>(view.width) / view.height)
                : FollowCamera(model, data, followed_body_, options_.camera);

  const int count_slots = slots - next_slot_;
  next_slot_ = slots;
  stats_.frames += count_slots;  // filled now, written when rendered
  ++stats_.renders;
  if (pipeline_ != nullptr) {
    pipeline_->Submit(data, camera_, overlay, options_.overlays, options_.style, count_slots,
                      [this](const RenderedFrame& frame) { Emit(frame); });
    return count_slots;
  }
  RenderedFrame frame;
  frame.slots = count_slots;
  Clock::time_point start = Clock::now();
  frame.geoms = renderer_->Render(data, camera_, overlay, options_.overlays, options_.style);
  frame.render_seconds = SecondsSince(start);
  start = Clock::now();
  renderer_->ReadPixels(&frame.rgb);
  frame.readback_seconds = SecondsSince(start);
  Emit(frame);
  return count_slots;
}

void EpisodeRecorder::Emit(const RenderedFrame& frame) {
  stats_.render_seconds += frame.render_seconds;
  stats_.readback_seconds += frame.readback_seconds;
  stats_.dropped_overlay_geoms += frame.geoms.dropped;
  if (!options_.mp4_path.empty()) {
    const Clock::time_point start = Clock::now();
    if (video_ == nullptr) {
      VideoSettings video;
      video.width = options_.width;
      video.height = options_.height;
      video.fps = options_.fps;
      video.ffmpeg = options_.ffmpeg;
      video.crf = options_.crf;
      video_ = std::make_unique<FfmpegVideoWriter>(options_.mp4_path, video);
    }
    for (int i = 0; i < frame.slots; ++i) video_->WriteFrame(frame.rgb.data());
    stats_.encode_seconds += SecondsSince(start);
  }
  if (!options_.png_dir.empty()) {
    const Clock::time_point start = Clock::now();
    WritePngs(frame.rgb, emitted_slot_, frame.slots);
    stats_.png_seconds += SecondsSince(start);
  }
  emitted_slot_ += frame.slots;
}

void EpisodeRecorder::WritePngs(const std::vector<unsigned char>& rgb, int first_slot, int count) {
  for (int slot = first_slot; slot < first_slot + count; ++slot) {
    if (slot % options_.png_every != 0) continue;
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06d.png", slot);
    WritePng((std::filesystem::path(options_.png_dir) / name).string(), options_.width,
             options_.height, rgb.data());
    ++stats_.png_files;
  }
}

RecordingStats EpisodeRecorder::Finish() {
  if (finished_) return stats_;
  finished_ = true;
  if (pipeline_ != nullptr) {
    pipeline_->Drain([this](const RenderedFrame& frame) { Emit(frame); }, true);
    pipeline_.reset();
  }
  if (video_ != nullptr) {
    const Clock::time_point start = Clock::now();
    video_->Finish();
    stats_.encode_seconds += SecondsSince(start);
    video_.reset();
  }
  return stats_;
}

}  // namespace sage
