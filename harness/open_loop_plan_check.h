// The kinematic feasibility of an open-loop plan, as planned and as executed: a hook that takes
// the episode's first plan, compares every planned step with the motion the robot showed over
// that step, and counts the limit violations of each (plan files, sage_run --open-loop).
#pragma once

#include <vector>

#include "harness/episode_types.h"

namespace sage {

class OpenLoopPlanCheck : public EpisodeHook {
 public:
  // tick_dt: the control period (s); a step's executed position is read at the tick nearest to
  // its end.
  explicit OpenLoopPlanCheck(double tick_dt) : tick_dt_(tick_dt) {}

  void OnStart(const mjModel& model, const Scenario& scenario, const Layout& layout) override;
  void OnTick(const mjModel& model, const mjData& data, const EpisodeFrame& frame) override;
  void OnFinish(const EpisodeResult&) override {}

  // Per robot: the steps and the violations as planned and over the steps' executed maxima.
  std::vector<RobotPlanCheck> Results() const;

 private:
  void TakePlan(const EpisodeFrame& frame);

  double tick_dt_;
  SafetyProfile profile_;
  bool has_plan_ = false;
  std::vector<RobotPlanCheck> robots_;
};

}  // namespace sage
