// Renders recorded frames on worker threads, each with its own EGL context, MuJoCo scene and copy
// of the state, and returns them in submission order: rendering overlaps the simulation, the
// other workers and ffmpeg, so a software renderer can use both cores.
#pragma once

#include <mujoco/mujoco.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "harness/recording/egl_context.h"
#include "harness/recording/offscreen_renderer.h"
#include "harness/recording/overlay_frame.h"

namespace sage {

struct RenderedFrame {
  std::vector<unsigned char> rgb;  // top row first, width x height x 3
  int slots = 0;                   // video frame slots this state fills
  OverlayGeomCount geoms;
  double render_seconds = 0.0;    // on its worker
  double readback_seconds = 0.0;  // on its worker
};

class RenderPipeline {
 public:
  // Starts `workers` (>= 1) threads and makes each one's context and renderer before returning,
  // so that a missing EGL or a too small framebuffer throws (RecordingError) here. `model` must
  // outlive the pipeline.
  RenderPipeline(const mjModel* model, const RenderSettings& settings, const EglOptions& egl,
                 int workers);
  ~RenderPipeline();  // finishes the frames in flight and joins the threads
  RenderPipeline(const RenderPipeline&) = delete;
  RenderPipeline& operator=(const RenderPipeline&) = delete;

  using Sink = std::function<void(const RenderedFrame&)>;

  // Copies the state and the overlay and queues the frame; while 2 x workers frames are in
  // flight, first waits for the oldest and hands it to `sink`. Rethrows a worker's error.
  void Submit(const mjData* data, const mjvCamera& camera, const OverlayFrame& overlay,
              const OverlaySwitches& switches, const OverlayStyle& style, int slots,
              const Sink& sink);
  // Hands every finished frame to `sink`, in submission order; with `wait`, every submitted one.
  // Rethrows a worker's error.
  void Drain(const Sink& sink, bool wait);

  const FrameLayout& layout() const { return layout_; }
  int workers() const { return static_cast<int>(threads_.size()); }

 private:
  struct Job {
    int64_t index = 0;
    std::unique_ptr<mjData, void (*)(mjData*)> data{nullptr, mj_deleteData};
    mjvCamera camera;
    OverlayFrame overlay;
    OverlaySwitches switches;
    OverlayStyle style;
    int slots = 0;
  };

  void Work(int worker, std::promise<void>* ready);
  void ThrowIfFailed();  // with mutex_ held
  // Emits the oldest frame not yet emitted if it is finished (or, with `wait`, once it is);
  // false when there is none to emit.
  bool EmitNext(const Sink& sink, bool wait);

  const mjModel* model_;
  RenderSettings settings_;
  EglOptions egl_;
  FrameLayout layout_;
  std::mutex mutex_;
  std::condition_variable work_ready_, frame_done_;
  std::vector<std::deque<std::unique_ptr<Job>>> queues_;  // per worker
  std::vector<std::unique_ptr<Job>> spare_;               // jobs whose mjData can be reused
  std::map<int64_t, RenderedFrame> done_;
  int64_t submitted_ = 0, emitted_ = 0;
  bool stopping_ = false;
  std::exception_ptr failure_;
  std::vector<std::thread> threads_;
};

}  // namespace sage
