#include "harness/open_loop_plan_check.h"

#include <algorithm>
#include <cmath>

#include "controllers/velocity_kinematics.h"

namespace sage {

void OpenLoopPlanCheck::OnStart(const mjModel&, const Scenario& scenario, const Layout&) {
  profile_ = scenario.profile;
  robots_.assign(scenario.robots.size(), RobotPlanCheck());
  has_plan_ = false;
}

void OpenLoopPlanCheck::TakePlan(const EpisodeFrame& frame) {
  const double t = frame.plan_time;
  for (size_t j = 0; j < robots_.size(); ++j) {
    // The plan was made at this tick, from the pose the tick measured.
    const Pose2& pose = frame.tick->robots[j].pose;
    RobotPlanCheck& check = robots_[j];
    const std::vector<Eigen::Vector2d> velocities(frame.plan->chosen[j].begin(),
                                                  frame.plan->chosen[j].end());
    const VelocityKinematics k = ComputeVelocityKinematics(velocities, pose.yaw, kStepDt);
    check.planned =
        CountKinematicViolations(k, {profile_.v_max, profile_.v_lat_max, profile_.omega_max});
    const auto positions = IntegratePositions(pose.position, frame.plan->chosen[j]);
    check.steps.resize(kPredSteps);
    for (int s = 0; s < kPredSteps; ++s) {
      PlanStepCheck& step = check.steps[s];
      step.time = t + kStepDt * (s + 1);
      step.planned_speed = k.speed[s];
      step.planned_lateral = k.lateral[s];
      step.planned_yaw_rate = k.yaw_rate[s];
      step.planned_position = positions[s];
    }
  }
  has_plan_ = true;
}

void OpenLoopPlanCheck::OnTick(const mjModel&, const mjData&, const EpisodeFrame& frame) {
  if (!has_plan_ && frame.plan != nullptr) TakePlan(frame);
  const double t = frame.tick->time;
  const double eps = 1e-9;
  for (size_t j = 0; j < robots_.size(); ++j) {
    const RobotTickState& r = frame.tick->robots[j];
    for (PlanStepCheck& step : robots_[j].steps) {
      // A tick belongs to the step whose interval (time - dt, time] contains it.
      if (t > step.time - kStepDt + eps && t <= step.time + eps) {
        step.executed_speed = std::max(step.executed_speed, r.velocity.norm());
        if (std::abs(r.lateral) > std::abs(step.executed_lateral))
          step.executed_lateral = r.lateral;
        if (std::abs(r.yaw_rate) > std::abs(step.executed_yaw_rate)) {
          step.executed_yaw_rate = r.yaw_rate;
        }
      }
      if (std::abs(t - step.time) < 0.5 * tick_dt_) {
        step.executed_position = r.pose.position;
        step.position_error = (r.pose.position - step.planned_position).norm();
      }
    }
  }
}

std::vector<RobotPlanCheck> OpenLoopPlanCheck::Results() const {
  std::vector<RobotPlanCheck> results = robots_;
  for (RobotPlanCheck& check : results) {
    check.executed.steps = static_cast<int>(check.steps.size());
    for (const PlanStepCheck& s : check.steps) {
      const double lat = std::abs(s.executed_lateral), yaw = std::abs(s.executed_yaw_rate);
      check.executed.speed += s.executed_speed > profile_.v_max;
      check.executed.lateral += lat > profile_.v_lat_max;
      check.executed.yaw_rate += yaw > profile_.omega_max;
      check.executed.max_speed = std::max(check.executed.max_speed, s.executed_speed);
      check.executed.max_lateral = std::max(check.executed.max_lateral, lat);
      check.executed.max_yaw_rate = std::max(check.executed.max_yaw_rate, yaw);
    }
  }
  return results;
}

}  // namespace sage
