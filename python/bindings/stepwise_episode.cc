#include "python/bindings/stepwise_episode.h"

#include <chrono>
#include <exception>
#include <stdexcept>
#include <utility>

#include "common/input_error.h"

namespace sage::python {

// The planner of a stepwise episode: each Plan call publishes the observation and blocks the
// worker until the caller's plan (or the order to stop) arrives.
class StepwiseEpisode::ChannelPlanner : public Planner {
 public:
  explicit ChannelPlanner(StepwiseEpisode& episode) : episode_(episode) {}
  std::string Name() const override { return "python_env"; }

  PlanSet Plan(const Observation& observation, uint64_t /*seed*/) override {
    const auto start = std::chrono::steady_clock::now();
    std::unique_lock<std::mutex> lock(episode_.mutex_);
    episode_.observation_ = observation;
    episode_.plan_.reset();
    episode_.changed_.notify_all();
    episode_.changed_.wait(lock, [&] { return episode_.plan_ || episode_.abort_; });
    if (episode_.abort_) throw std::runtime_error("ended by the caller before its end");
    const JointSample plan = std::move(*episode_.plan_);
    episode_.plan_.reset();
    episode_.observation_.reset();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return SingleSamplePlan(plan, "from the Python environment's step", ms);
  }

 private:
  StepwiseEpisode& episode_;
};

StepwiseEpisode::StepwiseEpisode(Scenario scenario, EpisodeConfig config, std::string out_dir,
                                 std::unique_ptr<RecordingHook> recorder)
    : scenario_(std::move(scenario)),
      config_(std::move(config)),
      out_dir_(std::move(out_dir)),
      recorder_(std::move(recorder)),
      planner_(std::make_unique<ChannelPlanner>(*this)) {
  worker_ = std::thread([this] {
    std::optional<EpisodeResult> result;
    std::string error;
    try {
      result = RunEpisode(scenario_, *planner_, config_, out_dir_, recorder_.get());
    } catch (const std::exception& e) {
      error = e.what();  // bad input found by the harness (an unreachable goal, ...)
      result.emplace();
      result->failed = true;
      result->failure = error;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    result_ = std::move(result);
    error_ = std::move(error);
    observation_.reset();
    changed_.notify_all();
  });
  std::unique_lock<std::mutex> lock(mutex_);
  WaitForRequestOrEnd(lock);
  if (!error_.empty()) {
    lock.unlock();
    worker_.join();
    throw InputError(error_);
  }
}

StepwiseEpisode::~StepwiseEpisode() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    abort_ = true;
    changed_.notify_all();
  }
  if (worker_.joinable()) worker_.join();
}

void StepwiseEpisode::WaitForRequestOrEnd(std::unique_lock<std::mutex>& lock) {
  changed_.wait(lock, [&] { return observation_.has_value() || result_.has_value(); });
}

const EpisodeResult& StepwiseEpisode::result() const {
  if (!result_) throw std::logic_error("the episode has not ended");
  return *result_;
}

void StepwiseEpisode::Step(const JointSample& plan) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (result_ || !observation_) throw std::logic_error("the episode has ended: reset it first");
  plan_ = plan;
  observation_.reset();
  changed_.notify_all();
  WaitForRequestOrEnd(lock);
}

}  // namespace sage::python
