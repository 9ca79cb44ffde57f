#include "sage_core/planners/social_force_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>

#include "common/number_format.h"
#include "world/layout.h"

namespace sage {
namespace {

// Radius an agent occupies in the force model; point data (zero geometry) gets its role's
// default footprint, since a pedestrian recorded as a point still has a body.
double ForceRadius(Role role, const Eigen::Vector2d& geometry) {
  if (geometry.x() > 0.0 && geometry.y() > 0.0)
    return CircumscribedRadius(geometry.x(), geometry.y());
  const RoleTraits& traits = TraitsOf(role);
  return CircumscribedRadius(traits.length, traits.width);
}

// Constant velocity from the last two valid history positions (zero with fewer than two).
Eigen::Vector2d HistoryVelocity(const History& history, const HistoryMask& valid) {
  int last = -1;
  int previous = -1;
  for (int i = kObsSteps - 1; i >= 0; --i) {
    if (!valid[i]) continue;
    if (last < 0) {
      last = i;
    } else {
      previous = i;
      break;
    }
  }
  if (last < 0 || previous < 0) return Eigen::Vector2d::Zero();
  return (history[last] - history[previous]) / (kStepDt * (last - previous));
}

// Heading of an entity from its history: the direction of its newest displacement of at least
// 5 cm from an earlier valid point; nullopt when it has not moved that far in the window.
std::optional<double> HistoryHeading(const History& history, const HistoryMask& valid) {
  const int last = kObsSteps - 1;
  if (!valid[last]) return std::nullopt;
  for (int i = last - 1; i >= 0; --i) {
    if (!valid[i]) continue;
    const Eigen::Vector2d d = history[last] - history[i];
    if (d.norm() >= 0.05) return std::atan2(d.y(), d.x());
  }
  return std::nullopt;
}

// The gap from a robot to an entity and the unit direction from the robot into it: to the box of
// an entity with a footprint, else between the circles.
struct EntityGap {
  double gap;
  Eigen::Vector2d direction;
};

EntityGap GapTo(const SocialForceAgent& robot, const SocialForceAgent& entity) {
  if (entity.footprint.x() > 0.0 && entity.footprint.y() > 0.0) {
    Obstacle box;
    box.shape = Obstacle::Shape::kBox;
    box.center = entity.position;
    box.half_extents = 0.5 * entity.footprint;
    box.yaw = entity.yaw;
    return {SignedDistance(box, robot.position) - robot.radius,
            -ObstacleNormal(box, robot.position)};
  }
  const Eigen::Vector2d d = entity.position - robot.position;
  const double distance = d.norm();
  if (distance < 1e-9) return {-robot.radius - entity.radius, Eigen::Vector2d::Zero()};
  return {distance - robot.radius - entity.radius, d / distance};
}

// Removes the part of the robot's velocity towards `other` that exceeds the speed from which it
// could stop, after the reaction time, `margin` short of it: v t_r + v^2 / (2 a) = gap.
void LimitClosing(const SocialForcePlannerOptions::Headway& headway, const SocialForceAgent& other,
                  SocialForceAgent& robot) {
  const EntityGap g = GapTo(robot, other);
  if (g.gap > headway.range) return;
  const double closing = robot.velocity.dot(g.direction);
  if (closing <= 0.0) return;
  if (other.velocity.dot(g.direction) < -headway.oncoming_speed) return;
  const double a = headway.deceleration;
  const double t_r = headway.reaction_time;
  const double room = std::max(0.0, g.gap - headway.margin);
  const double allowed = a * (std::sqrt(t_r * t_r + 2.0 * room / a) - t_r);
  if (closing > allowed) robot.velocity -= (closing - allowed) * g.direction;
}

// The headway behind every entity (agents from num_robots on).
void ApplyHeadway(const SocialForcePlannerOptions::Headway& headway,
                  const std::vector<SocialForceAgent>& agents, size_t num_robots,
                  SocialForceAgent& robot) {
  for (size_t e = num_robots; e < agents.size(); ++e) {
    // Only true bodies: a pedestrian's circle, a rider's or vehicle's box. The circumscribed
    // circle of a vehicle whose heading is unknown would hold a robot 1.5 m off its flank.
    const bool has_box = agents[e].footprint.x() > 0.0 && agents[e].footprint.y() > 0.0;
    if (!has_box && agents[e].role != Role::kPha) continue;
    LimitClosing(headway, agents[e], robot);
  }
}

}  // namespace

void SocialForcePlannerOptions::Headway::Validate(const char* prefix) const {
  const std::string p(prefix);
  auto check = [&p](double value, double lo, double hi, const char* field, const char* unit) {
    if (!std::isfinite(value) || value < lo || value > hi) {
      throw std::invalid_argument(p + field + ": must be in [" + FormatNumber(lo) + ", " +
                                  FormatNumber(hi) + "] " + unit);
    }
  };
  check(deceleration, 0.0, 10.0, "headway_deceleration", "m/s^2");
  check(reaction_time, 0.0, 2.0, "headway_reaction_time", "s");
  check(margin, 0.0, 2.0, "headway_margin", "m");
  check(range, 0.0, 20.0, "headway_range", "m");
  check(oncoming_speed, 0.0, 10.0, "headway_oncoming_speed", "m/s");
}

SocialForceParams SocialForcePlannerOptions::DefaultForces() {
  SocialForceParams p;
  p.role[RoleId(Role::kRobot)].max_interaction = 1e9;
  // The robots follow routes planned 0.1 m clear of the walls (world/route.h), so the walls
  // need only keep the tracking error off them: half the range, B_w = 0.1 m. With the
  // pedestrians' 0.2 m, the jambs of the 1.2 m door (0.21 m either side of the 0.39 m circle)
  // push a robot back harder than its 2 m/s^2 drive pulls it on, and it stops 0.6 m short of
  // the door; at 0.1 m the wall still pushes at 3.7 m/s^2 at the route's 0.1 m margin and at
  // 10 m/s^2 on contact.
  p.role[RoleId(Role::kRobot)].wall_range_factor = 0.5;
  // Robots keep a wider berth from each other than pedestrians do (exerted A = 4 m/s^2,
  // B = 0.5 m, as the cyclists' row): each robot lags its plan by its acceleration and yaw-rate
  // limits, and with the pedestrians' 2.1 / 0.3 two robots swerving late met in a quarter of
  // the three-robot episodes.
  p.role[RoleId(Role::kRobot)].agent_strength = 4.0;
  p.role[RoleId(Role::kRobot)].agent_range = 0.5;
  // Riders and vehicles repel from the boxes they are (oriented by their observed motion), not
  // from their circumscribed circles: a parked car's 2.4 m circle kept robots 1.7 m beyond its
  // 0.9 m flank, short of goals beside it.
  p.use_footprints = true;
  return p;
}

SocialForcePlanner::SocialForcePlanner(SocialForcePlannerOptions options) : options_(options) {
  const double ratio = kStepDt / options_.internal_dt;
  if (!(options_.internal_dt > 0.0) || std::abs(ratio - std::round(ratio)) > 1e-9) {
    throw std::invalid_argument("SocialForcePlanner: internal_dt must divide 0.4 s");
  }
  options_.stall.Validate("SocialForcePlanner: ");
  if (!std::isfinite(options_.stall_entity_range_scale) ||
      options_.stall_entity_range_scale <= 0.0 || options_.stall_entity_range_scale > 1.0) {
    throw std::invalid_argument("SocialForcePlanner: stall_entity_range_scale: must be in (0, 1]");
  }
  options_.headway.Validate("SocialForcePlanner: ");
  options_.passage.Validate("SocialForcePlanner: ");
  for (const auto& [value, field, hi] :
       {std::tuple{options_.yield_range, "yield_range", 20.0},
        std::tuple{options_.yield_distance, "yield_distance", 20.0},
        std::tuple{options_.yield_passage_width, "yield_passage_width", 20.0},
        std::tuple{options_.yield_speed, "yield_speed", 5.0}}) {
    if (!std::isfinite(value) || value < 0.0 || value > hi) {
      throw std::invalid_argument(std::string("SocialForcePlanner: ") + field +
                                  ": must be in [0, " + FormatNumber(hi) + "]");
    }
  }
}

PlanSet SocialForcePlanner::Plan(const Observation& observation, uint64_t /*seed*/) {
  const auto start = std::chrono::steady_clock::now();
  SocialForceParams params = options_.forces;
  const double v_max = observation.profile.v_max;
  SocialForceRoleParams& robot_params = params.role[RoleId(Role::kRobot)];
  robot_params.max_speed = std::min(robot_params.max_speed, v_max);
  const SocialForceModel model(params);
  std::vector<char> stalled(observation.robots.size(), 0);
  bool any_stalled = false;
  for (size_t r = 0; r < observation.robots.size(); ++r) {
    stalled[r] = RobotStalled(observation.robots[r], options_.stall, observation.profile.d_goal);
    any_stalled = any_stalled || stalled[r];
  }
  // The entities' rows set the repulsion they exert; the robot row (robot-robot) stays.
  SocialForceParams assertive_params = params;
  for (int role = 0; role < kNumRoles; ++role) {
    if (role == RoleId(Role::kRobot)) continue;
    assertive_params.role[role].agent_range *= options_.stall_entity_range_scale;
  }
  const SocialForceModel assertive_model(assertive_params);
  std::vector<Eigen::Vector2d> assertive_acceleration;

  const size_t num_robots = observation.robots.size();
  std::vector<SocialForceAgent> agents;
  agents.reserve(num_robots + observation.entities.size());
  for (const RobotObservation& robot : observation.robots) {
    SocialForceAgent a;
    a.position = robot.position;
    a.velocity = robot.velocity;
    // Along the route: attracted by the local goal, slowing down only for the final one.
    a.goal = robot.LocalOrFinalGoal();
    a.radius = ForceRadius(Role::kRobot, robot.geometry);
    a.desired_speed = std::min(std::max(robot.velocity.norm(), options_.cruise_speed), v_max);
    a.role = Role::kRobot;
    a.reactive = true;
    a.stop_at_goal = (a.goal - robot.goal).norm() < 1e-9;
    agents.push_back(a);
  }
  // Turns in one-lane passages: a robot giving way stops at its give-way point.
  const std::vector<std::optional<Eigen::Vector2d>> give_way =
      PassageGiveWayPoints(observation, options_.passage);
  for (size_t r = 0; r < num_robots; ++r) {
    if (!give_way[r]) continue;
    agents[r].goal = *give_way[r];
    agents[r].stop_at_goal = true;
  }
  // Robot-robot deadlocks: of two stalled robots face to face (each heads for a goal on the
  // other's side: within 60 degrees of the line between them), the higher index backs off.
  const auto heads_towards = [&](size_t from, size_t to) {
    const Eigen::Vector2d line = agents[to].position - agents[from].position;
    const Eigen::Vector2d heading = agents[from].goal - agents[from].position;
    return heading.norm() > 1e-9 && line.dot(heading) > 0.5 * line.norm() * heading.norm();
  };
  // A passage too narrow for both lies between them: the narrowest free chord through points
  // 0.1 m apart on the line joining them (points inside a wall skipped) is below the threshold.
  const auto narrow_between = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    if (options_.yield_passage_width <= 0.0) return true;
    const int samples = 1 + static_cast<int>(std::ceil((b - a).norm() / 0.1));
    for (int i = 0; i <= samples; ++i) {
      const Eigen::Vector2d p = a + (static_cast<double>(i) / samples) * (b - a);
      const double width = PassageWidth(observation.obstacles, p, options_.yield_passage_width);
      if (width > 0.0 && width < options_.yield_passage_width) return true;
    }
    return false;
  };
  for (size_t r = 1; r < num_robots && options_.yield_range > 0.0; ++r) {
    if (!stalled[r]) continue;
    for (size_t q = 0; q < r; ++q) {
      const Eigen::Vector2d away = agents[r].position - agents[q].position;
      if (!stalled[q] || away.norm() > options_.yield_range || away.norm() < 1e-9) continue;
      if (!heads_towards(r, q) || !heads_towards(q, r)) continue;
      if (!narrow_between(agents[q].position, agents[r].position)) continue;
      agents[r].goal = agents[r].position + options_.yield_distance * away.normalized();
      agents[r].desired_speed = options_.yield_speed;
      agents[r].stop_at_goal = true;
      break;
    }
  }
  std::vector<Eigen::Vector2d> entity_velocity;
  for (const EntityObservation& entity : observation.entities) {
    SocialForceAgent a;
    a.position = entity.position();
    a.velocity = HistoryVelocity(entity.history, entity.valid);
    a.goal = a.position;
    a.radius = ForceRadius(entity.role, entity.geometry);
    a.desired_speed = a.velocity.norm();
    a.role = entity.role;
    a.reactive = false;
    if (entity.role != Role::kPha && entity.geometry.x() > 0.0 && entity.geometry.y() > 0.0) {
      if (const std::optional<double> yaw = HistoryHeading(entity.history, entity.valid)) {
        a.footprint = entity.geometry;
        a.yaw = *yaw;
      }
    }
    agents.push_back(a);
  }
  static const std::vector<Obstacle> kNoObstacles;
  const std::vector<Obstacle>& obstacles =
      options_.use_obstacles ? observation.obstacles : kNoObstacles;

  const int substeps = static_cast<int>(std::lround(kStepDt / options_.internal_dt));
  const double dt = options_.internal_dt;
  const double tau = params.role[RoleId(Role::kRobot)].relaxation_time;
  const double c = std::cos(options_.pass_right_bias), s = std::sin(options_.pass_right_bias);
  std::vector<Eigen::Vector2d> acceleration;
  JointSample sample(num_robots);
  std::vector<Eigen::Vector2d> before(num_robots);
  for (int t = 0; t < kPredSteps; ++t) {
    for (size_t r = 0; r < num_robots; ++r) before[r] = agents[r].position;
    for (int k = 0; k < substeps; ++k) {
      model.Accelerations(agents, obstacles, acceleration);
      if (any_stalled) assertive_model.Accelerations(agents, obstacles, assertive_acceleration);
      // Robots: semi-implicit Euler with the interaction part rotated, speeds capped.
      for (size_t r = 0; r < num_robots; ++r) {
        SocialForceAgent& a = agents[r];
        const Eigen::Vector2d drive = (DesiredVelocity(a, params) - a.velocity) / tau;
        const Eigen::Vector2d f =
            (stalled[r] ? assertive_acceleration[r] : acceleration[r]) - drive;
        a.velocity += dt * (drive + Eigen::Vector2d(c * f.x() - s * f.y(), s * f.x() + c * f.y()));
        const double cap = model.SpeedCap(a);
        const double speed = a.velocity.norm();
        if (speed > cap) a.velocity *= cap / speed;
        // A stalled robot edges in (the deadlock breaker) instead of keeping its headway.
        if (options_.headway.deceleration > 0.0 && !stalled[r]) {
          ApplyHeadway(options_.headway, agents, num_robots, a);
        }
        a.position += dt * a.velocity;
      }
      for (size_t e = num_robots; e < agents.size(); ++e) {
        agents[e].position += dt * agents[e].velocity;
      }
    }
    for (size_t r = 0; r < num_robots; ++r) {
      sample[r][t] = (agents[r].position - before[r]) / kStepDt;
    }
  }

  return SingleSamplePlan(
      sample, "single deterministic plan",
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace sage
