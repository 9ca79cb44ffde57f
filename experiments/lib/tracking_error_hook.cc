#include "experiments/lib/tracking_error_hook.h"

#include <algorithm>

namespace sage {

void TrackingErrorHook::OnStart(const mjModel&, const Scenario& scenario, const Layout&) {
  robots_.assign(scenario.robots.size(), Robot());
  has_plan_ = false;
}

void TrackingErrorHook::CompareDue(Robot& robot, double t, const Eigen::Vector2d& position) const {
  while (robot.next_step < kPredSteps &&
         t + 0.5 * tick_dt_ >= robot.plan_t0 + kStepDt * (robot.next_step + 1)) {
    const double error = (position - robot.positions[robot.next_step]).norm();
    robot.sum += error;
    robot.max = std::max(robot.max, error);
    ++robot.samples;
    ++robot.next_step;
  }
}

void TrackingErrorHook::OnTick(const mjModel&, mjData&, const EpisodeFrame& frame) {
  const double t = frame.tick->time;
  const bool new_plan = frame.plan != nullptr && (!has_plan_ || frame.plan_time != plan_time_);
  for (size_t j = 0; j < robots_.size() && j < frame.tick->robots.size(); ++j) {
    CompareDue(robots_[j], t, frame.tick->robots[j].pose.position);
    if (new_plan && j < frame.plan->chosen.size() && j < frame.plan_origins.size()) {
      Robot& r = robots_[j];
      r.plan_t0 = frame.plan_time;
      r.positions = IntegratePositions(frame.plan_origins[j], frame.plan->chosen[j]);
      r.next_step = 0;
    }
  }
  if (new_plan) {
    has_plan_ = true;
    plan_time_ = frame.plan_time;
  }
}

std::vector<TrackingErrorStats> TrackingErrorHook::Stats() const {
  std::vector<TrackingErrorStats> out;
  for (const Robot& r : robots_) {
    out.push_back({r.samples > 0 ? r.sum / r.samples : 0.0, r.max, r.samples});
  }
  return out;
}

}  // namespace sage
