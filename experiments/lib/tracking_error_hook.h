// Planned-versus-executed tracking error of closed-loop episodes, read through the episode hook:
// each plan is compared at its step times up to and including the tick its successor arrives.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "harness/episode.h"

namespace sage {

struct TrackingErrorStats {
  double mean = 0.0;  // m, over every compared step
  double max = 0.0;
  long samples = 0;
};

// Why not RobotMetrics' own tracking error: with replanning every kStepDt the harness installs
// the next plan before comparing, so a plan's first step (due on the very tick it is replaced)
// is never compared and closed-loop episodes report 0 samples. This hook compares the due
// steps of the outgoing plan first, then takes the new one; open loop it equals the harness's.
class TrackingErrorHook : public EpisodeHook {
 public:
  explicit TrackingErrorHook(double tick_dt) : tick_dt_(tick_dt) {}

  void OnStart(const mjModel& model, const Scenario& scenario, const Layout& layout) override;
  void OnTick(const mjModel& model, mjData& data, const EpisodeFrame& frame) override;
  void OnFinish(const EpisodeResult&) override {}

  std::vector<TrackingErrorStats> Stats() const;

 private:
  struct Robot {
    double plan_t0 = 0.0;
    std::array<Eigen::Vector2d, kPredSteps> positions;
    int next_step = kPredSteps;  // nothing to compare before the first plan
    double sum = 0.0;
    double max = 0.0;
    long samples = 0;
  };
  void CompareDue(Robot& robot, double t, const Eigen::Vector2d& position) const;

  double tick_dt_;
  bool has_plan_ = false;
  double plan_time_ = 0.0;
  std::vector<Robot> robots_;
};

}  // namespace sage
