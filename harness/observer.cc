#include "harness/observer.h"

#include <cmath>

#include "world/scenario_routes.h"

namespace sage {
namespace {

// Fills a history from the newest-last samples of agent `a`; pads the front with the earliest.
void FillHistory(const std::deque<std::vector<Eigen::Vector2d>>& samples, size_t a,
                 const Eigen::Vector2d& fallback, History& history, HistoryMask& valid) {
  const int n = static_cast<int>(samples.size());
  const int missing = kObsSteps - n;
  for (int i = 0; i < kObsSteps; ++i) {
    const int s = i - missing;
    valid[i] = s >= 0;
    history[i] = n == 0 ? fallback : samples[std::max(s, 0)][a];
  }
}

}  // namespace

Observer::Observer(const Scenario& scenario, Layout layout, std::vector<Route> routes)
    : profile_(scenario.profile), layout_(std::move(layout)), routes_(std::move(routes)) {
  const double robot_length = TraitsOf(Role::kRobot).length;
  const double robot_width = TraitsOf(Role::kRobot).width;
  for (const RobotSpec& r : scenario.robots) {
    goals_.push_back(r.goal);
    robot_geometry_.emplace_back(robot_length, robot_width);
  }
  for (const EntitySpec& e : scenario.entities) {
    EntityState info;
    info.role = e.role;
    info.geometry = EntityGeometry(e);
    entity_info_.push_back(info);
  }
}

void Observer::Record(const std::vector<Pose2>& robots, const std::vector<EntityState>& entities) {
  std::vector<Eigen::Vector2d> r(robots.size());
  for (size_t j = 0; j < robots.size(); ++j) r[j] = robots[j].position;
  std::vector<Eigen::Vector2d> e(entities.size());
  for (size_t k = 0; k < entities.size(); ++k) e[k] = entities[k].position;
  robot_samples_.push_back(std::move(r));
  entity_samples_.push_back(std::move(e));
  if (robot_samples_.size() > static_cast<size_t>(kObsSteps)) {
    robot_samples_.pop_front();
    entity_samples_.pop_front();
  }
}

Observation Observer::Build(double t, const std::vector<Pose2>& robots) const {
  Observation obs;
  obs.time = t;
  obs.profile = profile_;
  obs.obstacles = layout_.obstacles;
  for (size_t j = 0; j < robots.size(); ++j) {
    RobotObservation r;
    r.id = static_cast<int>(j);
    r.position = robots[j].position;
    r.heading = robots[j].yaw;
    r.goal = goals_[j];
    if (j < routes_.size()) {
      r.local_goal = LocalGoal(routes_[j], r.position, LocalGoalLookahead(kRouteCruiseSpeed),
                               &layout_, RouteClearance());
    }
    r.geometry = robot_geometry_[j];
    FillHistory(robot_samples_, j, robots[j].position, r.history, r.valid);
    const int n = static_cast<int>(robot_samples_.size());
    if (n >= 2) {
      r.velocity = (robot_samples_[n - 1][j] - robot_samples_[n - 2][j]) / kStepDt;
    }
    obs.robots.push_back(r);
  }
  for (size_t k = 0; k < entity_info_.size(); ++k) {
    EntityObservation e;
    e.id = static_cast<int>(k);
    e.role = entity_info_[k].role;
    e.geometry = entity_info_[k].geometry;
    const Eigen::Vector2d fallback =
        entity_samples_.empty() ? Eigen::Vector2d::Zero() : entity_samples_.back()[k];
    FillHistory(entity_samples_, k, fallback, e.history, e.valid);
    obs.entities.push_back(e);
  }
  return obs;
}

}  // namespace sage
