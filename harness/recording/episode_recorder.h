// Records an episode headlessly: frames at t = i / fps of simulated time (decoupled from the
// physics rate), rendered with overlays, to an H.264 MP4 and/or PNG files, with timing stats.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "harness/recording/camera.h"
#include "harness/recording/egl_context.h"
#include "harness/recording/ffmpeg_video_writer.h"
#include "harness/recording/offscreen_renderer.h"
#include "harness/recording/overlay_frame.h"
#include "harness/recording/render_pipeline.h"

namespace sage {

struct RecorderOptions {
  int width = 640;  // even when an MP4 is written
  int height = 480;
  double fps = 10.0;
  // Frames at t >= duration are never due, so an episode of duration D gives ceil(D * fps)
  // frames; 0 means no end.
  double duration = 0.0;
  CameraSpec camera;
  OverlaySwitches overlays;
  OverlayStyle style;
  int shadows = RenderSettings::kAuto;  // see RenderSettings
  bool side_panel = true;  // text and legend beside the scene (RenderSettings::side_panel)
  int multisamples = RenderSettings::kAuto;  // see RenderSettings
  int shadow_size = RenderSettings::kAuto;
  int reflections = RenderSettings::kAuto;
  int max_overlay_geoms = 20000;
  // Frames rendered on this many worker threads, each with its own OpenGL context, while the
  // caller simulates (render_pipeline.h); 0 renders in Capture itself. The frames are the same.
  int render_threads = 2;
  std::string mp4_path;  // empty: no video
  std::string png_dir;   // empty: no PNG files; created when missing
  int png_every = 1;     // a PNG for every n-th frame (frame_000000.png, frame_000005.png, ...)
  std::string ffmpeg = "ffmpeg";
  int crf = 20;
  EglOptions egl;
};

struct RecordingStats {
  int frames = 0;   // video frame slots filled (duration x fps)
  int renders = 0;  // frames actually rendered: fewer when the physics is slower than fps
  int png_files = 0;
  long long dropped_overlay_geoms = 0;  // overlays that did not fit the scene (all frames)
  // Summed over the render threads, so with several they can exceed the wall time.
  double render_seconds = 0.0;    // scene update, overlays, mjr_render, text, glFinish
  double readback_seconds = 0.0;  // mjr_readPixels and the row flip
  double encode_seconds = 0.0;    // streaming to ffmpeg and waiting for it in Finish
  double png_seconds = 0.0;       // PNG compression and file writing
};

// Usage, once per episode: ask before each physics step and once more on the final state,
//   if (recorder.Due(d->time)) recorder.Capture(m, d, overlay);
// then recorder.Finish(). A frame slot i / fps is filled by the first state at or after it, so
// with RecorderOptions::duration = D the video has ceil(D * fps) frames (the final state fills
// the last slots when the physics step is coarser than 1 / fps). Only reads mjData.
class EpisodeRecorder {
 public:
  // Validates the options and makes the EGL context (so a missing EGL or ffmpeg fails before
  // the episode starts); throws RecordingError.
  explicit EpisodeRecorder(const RecorderOptions& options);
  ~EpisodeRecorder();
  EpisodeRecorder(const EpisodeRecorder&) = delete;
  EpisodeRecorder& operator=(const EpisodeRecorder&) = delete;

  // True when the next frame's time i / fps has been reached at sim_time.
  bool Due(double sim_time) const;
  // Renders data's state (at data->time) once and fills every frame slot due by then; returns
  // how many (0 when none is due). The model must be the same for the whole episode.
  int Capture(const mjModel* model, const mjData* data, const OverlayFrame& overlay);
  // Waits for the frames still rendering, closes the video (the MP4 appears only now) and
  // returns the stats; no Capture after it.
  RecordingStats Finish();

  const RecordingStats& stats() const { return stats_; }
  const EglContext& gl() const { return gl_; }
  // The camera of the last Capture.
  const mjvCamera& last_camera() const { return camera_; }

 private:
  int SlotsDueBy(double sim_time) const;
  RenderSettings Settings() const;
  // Writes a rendered frame to the video and the PNGs, in order, and counts it.
  void Emit(const RenderedFrame& frame);
  void WritePngs(const std::vector<unsigned char>& rgb, int first_slot, int count);

  RecorderOptions options_;
  EglContext gl_;
  std::unique_ptr<OffscreenRenderer> renderer_;  // render_threads == 0
  std::unique_ptr<RenderPipeline> pipeline_;     // render_threads > 0
  const mjModel* model_ = nullptr;
  std::unique_ptr<FfmpegVideoWriter> video_;
  ArenaBounds arena_;
  int followed_body_ = -1;
  int next_slot_ = 0;     // slots submitted
  int emitted_slot_ = 0;  // slots written
  bool finished_ = false;
  mjvCamera camera_;
  RecordingStats stats_;
};

}  // namespace sage
