#include "harness/recording/render_pipeline.h"

#include <chrono>

#include "harness/recording/recording_error.h"

namespace sage {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

RenderPipeline::RenderPipeline(const mjModel* model, const RenderSettings& settings,
                               const EglOptions& egl, int workers)
    : model_(model),
      settings_(settings),
      egl_(egl),
      layout_(LayoutFrame(settings.width, settings.height, settings.side_panel)),
      queues_(static_cast<size_t>(std::max(1, workers))) {
  std::vector<std::promise<void>> ready(queues_.size());
  std::exception_ptr error;
  try {
    for (size_t w = 0; w < queues_.size(); ++w) {
      threads_.emplace_back(&RenderPipeline::Work, this, static_cast<int>(w), &ready[w]);
    }
  } catch (...) {  // no thread could be started: stop those that were
    error = std::current_exception();
  }
  for (size_t w = 0; w < threads_.size(); ++w) {
    try {
      ready[w].get_future().get();
    } catch (...) {
      if (error == nullptr) error = std::current_exception();
    }
  }
  if (error != nullptr) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    work_ready_.notify_all();
    for (std::thread& thread : threads_) thread.join();
    std::rethrow_exception(error);
  }
}

RenderPipeline::~RenderPipeline() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (std::thread& thread : threads_) thread.join();
}

void RenderPipeline::ThrowIfFailed() {
  if (failure_ != nullptr) std::rethrow_exception(failure_);
}

void RenderPipeline::Submit(const mjData* data, const mjvCamera& camera,
                            const OverlayFrame& overlay, const OverlaySwitches& switches,
                            const OverlayStyle& style, int slots, const Sink& sink) {
  const int64_t limit = 2 * static_cast<int64_t>(queues_.size());
  while (true) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ThrowIfFailed();
      if (submitted_ - emitted_ < limit) break;
    }
    EmitNext(sink, true);
  }
  std::unique_ptr<Job> job;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!spare_.empty()) {
      job = std::move(spare_.back());
      spare_.pop_back();
    }
  }
  if (job == nullptr) {
    job = std::make_unique<Job>();
    job->data.reset(mj_makeData(model_));
    if (job->data == nullptr) throw RecordingError("recording: mj_makeData failed");
  }
  mj_copyData(job->data.get(), model_, data);
  job->camera = camera;
  job->overlay = overlay;
  job->switches = switches;
  job->style = style;
  job->slots = slots;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    job->index = submitted_++;
    queues_[static_cast<size_t>(job->index) % queues_.size()].push_back(std::move(job));
  }
  work_ready_.notify_all();
  Drain(sink, false);
}

bool RenderPipeline::EmitNext(const Sink& sink, bool wait) {
  RenderedFrame frame;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (wait) {
      frame_done_.wait(lock, [&] {
        return failure_ != nullptr || emitted_ == submitted_ || done_.count(emitted_) > 0;
      });
    }
    ThrowIfFailed();
    const auto it = done_.find(emitted_);
    if (it == done_.end()) return false;
    frame = std::move(it->second);
    done_.erase(it);
    ++emitted_;
  }
  sink(frame);
  return true;
}

void RenderPipeline::Drain(const Sink& sink, bool wait) {
  while (EmitNext(sink, wait)) {
  }
}

void RenderPipeline::Work(int worker, std::promise<void>* ready) {
  std::unique_ptr<EglContext> gl;
  std::unique_ptr<OffscreenRenderer> renderer;
  try {
    gl = std::make_unique<EglContext>(egl_);
    renderer = std::make_unique<OffscreenRenderer>(*gl, model_, settings_);
    ready->set_value();
  } catch (...) {
    ready->set_exception(std::current_exception());
    return;
  }
  std::deque<std::unique_ptr<Job>>& queue = queues_[static_cast<size_t>(worker)];
  while (true) {
    std::unique_ptr<Job> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [&] { return stopping_ || !queue.empty(); });
      if (queue.empty()) break;  // stopping, and nothing left to render
      job = std::move(queue.front());
      queue.pop_front();
    }
    RenderedFrame frame;
    frame.slots = job->slots;
    try {
      Clock::time_point start = Clock::now();
      frame.geoms =
          renderer->Render(job->data.get(), job->camera, job->overlay, job->switches, job->style);
      frame.render_seconds = SecondsSince(start);
      start = Clock::now();
      renderer->ReadPixels(&frame.rgb);
      frame.readback_seconds = SecondsSince(start);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (failure_ == nullptr) failure_ = std::current_exception();
      frame_done_.notify_all();
      continue;  // the job is dropped: the pipeline has failed
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      done_.emplace(job->index, std::move(frame));
      spare_.push_back(std::move(job));
    }
    frame_done_.notify_all();
  }
  // The renderer's OpenGL objects need this thread's context: free them before it.
  renderer.reset();
  gl.reset();
}

}  // namespace sage
