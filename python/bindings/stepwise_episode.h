// A closed-loop episode advanced one replanning instant at a time by its caller, as a
// gymnasium-style environment steps: the harness runs on a worker thread and, at each planning
// instant, hands the observation out and waits for the plan to come back.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "harness/episode.h"
#include "harness/recording_hook.h"
#include "sage_core/observation.h"
#include "sage_core/plan.h"
#include "world/scenario.h"

namespace sage::python {

class StepwiseEpisode {
 public:
  // Starts the episode (RunEpisode with `config`, logs into out_dir, recorded by `recorder` when
  // given) and returns once it asks for its first plan or has ended.
  StepwiseEpisode(Scenario scenario, EpisodeConfig config, std::string out_dir,
                  std::unique_ptr<RecordingHook> recorder);
  // Ends an episode still running (its logs record it as failed: "ended by the caller") and
  // joins the worker.
  ~StepwiseEpisode();
  StepwiseEpisode(const StepwiseEpisode&) = delete;
  StepwiseEpisode& operator=(const StepwiseEpisode&) = delete;

  // The observation of the pending planning instant; nullopt once the episode has ended.
  const std::optional<Observation>& observation() const { return observation_; }
  bool ended() const { return result_.has_value(); }
  // The finished episode's result (throws std::logic_error before it has ended).
  const EpisodeResult& result() const;

  // Executes `plan` from the pending instant and returns once the next plan is asked for or the
  // episode has ended. Throws std::logic_error when it has ended already.
  void Step(const JointSample& plan);

 private:
  class ChannelPlanner;
  void WaitForRequestOrEnd(std::unique_lock<std::mutex>& lock);

  Scenario scenario_;
  EpisodeConfig config_;
  std::string out_dir_;
  std::unique_ptr<RecordingHook> recorder_;
  std::unique_ptr<ChannelPlanner> planner_;

  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<Observation> observation_;  // a plan is asked for
  std::optional<JointSample> plan_;         // the caller's answer
  bool abort_ = false;                      // the caller ends the episode early
  std::optional<EpisodeResult> result_;     // set when RunEpisode has returned
  std::string error_;                       // what RunEpisode threw, if it did
  std::thread worker_;
};

}  // namespace sage::python
