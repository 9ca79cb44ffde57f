#include "sage_core/planners/orca_planner.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "sage_core/planners/orca_constraints.h"
#include "sage_core/planners/orca_linear_program.h"

namespace sage {
namespace {

constexpr int kCylinderSides = 16;

void Require(bool ok, const std::string& option, const std::string& what) {
  if (!ok) throw std::invalid_argument("orca: " + option + ": " + what);
}

void RequirePositive(double value, const std::string& option) {
  Require(std::isfinite(value) && value > 0.0, option, "must be positive and finite");
}

// Radius of an agent's circumscribed circle; point data (zero geometry) gets its role's default
// footprint, since a pedestrian recorded as a point still has a body.
double AgentRadius(Role role, const Eigen::Vector2d& geometry) {
  if (geometry.x() > 0.0 && geometry.y() > 0.0) {
    return CircumscribedRadius(geometry.x(), geometry.y());
  }
  const RoleTraits& traits = TraitsOf(role);
  return CircumscribedRadius(traits.length, traits.width);
}

// Constant velocity from the last two valid history positions (zero with fewer than two).
Eigen::Vector2d HistoryVelocity(const History& history, const HistoryMask& valid) {
  int last = -1;
  for (int i = kObsSteps - 1; i >= 0; --i) {
    if (!valid[i]) continue;
    if (last < 0) {
      last = i;
      continue;
    }
    return (history[last] - history[i]) / (kStepDt * (last - i));
  }
  return Eigen::Vector2d::Zero();
}

// An edge of a convex obstacle outline, counter-clockwise, with its outward normal.
struct Segment {
  Eigen::Vector2d a, b, outward;
};

void AddPolygon(const std::vector<Eigen::Vector2d>& ccw, std::vector<Segment>* segments) {
  for (size_t i = 0; i < ccw.size(); ++i) {
    const Eigen::Vector2d& a = ccw[i];
    const Eigen::Vector2d& b = ccw[(i + 1) % ccw.size()];
    const Eigen::Vector2d edge = b - a;
    if (edge.norm() < 1e-12) continue;
    segments->push_back({a, b, Eigen::Vector2d(edge.y(), -edge.x()).normalized()});
  }
}

// Box edges; a cylinder as the regular polygon circumscribing it (so that the polygon covers it).
std::vector<Segment> ObstacleSegments(const std::vector<Obstacle>& obstacles) {
  std::vector<Segment> segments;
  for (const Obstacle& o : obstacles) {
    std::vector<Eigen::Vector2d> outline;
    if (o.shape == Obstacle::Shape::kBox) {
      const Eigen::Rotation2Dd rotation(o.yaw);
      const Eigen::Vector2d h = o.half_extents;
      for (const Eigen::Vector2d& corner :
           {Eigen::Vector2d(-h.x(), -h.y()), Eigen::Vector2d(h.x(), -h.y()),
            Eigen::Vector2d(h.x(), h.y()), Eigen::Vector2d(-h.x(), h.y())}) {
        outline.push_back(o.center + rotation * corner);
      }
    } else {
      const double r = o.radius / std::cos(M_PI / kCylinderSides);
      for (int k = 0; k < kCylinderSides; ++k) {
        const double angle = 2.0 * M_PI * k / kCylinderSides;
        outline.push_back(o.center + r * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
      }
    }
    AddPolygon(outline, &segments);
  }
  return segments;
}

double SegmentDistance(const Segment& s, const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = s.b - s.a;
  const double t = std::clamp((p - s.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (s.a + t * ab - p).norm();
}

struct Agent {
  Eigen::Vector2d position, velocity;
  double radius = 0.0;
};

}  // namespace

void OrcaPlannerOptions::Validate() const {
  RequirePositive(time_horizon, "time_horizon");
  RequirePositive(obstacle_time_horizon, "obstacle_time_horizon");
  RequirePositive(neighbor_distance, "neighbor_distance");
  Require(max_neighbors >= 1, "max_neighbors", "must be at least 1");
  Require(std::isfinite(radius_margin) && radius_margin >= 0.0 && radius_margin <= 1.0,
          "radius_margin", "must be in [0, 1] m");
  RequirePositive(cruise_speed, "cruise_speed");
  RequirePositive(max_speed, "max_speed");
  RequirePositive(stop_deceleration, "stop_deceleration");
  RequirePositive(internal_dt, "internal_dt");
  const double ratio = kStepDt / internal_dt;
  Require(internal_dt <= kStepDt && std::abs(ratio - std::round(ratio)) < 1e-9, "internal_dt",
          "must divide 0.4 s");
  Require(std::isfinite(entity_responsibility) && entity_responsibility > 0.0 &&
              entity_responsibility <= 1.0,
          "entity_responsibility", "must be in (0, 1]");
  Require(std::isfinite(pass_right_bias) && pass_right_bias >= 0.0 && pass_right_bias < 0.5,
          "pass_right_bias", "must be in [0, 0.5) rad");
  stall.Validate("orca: ");
  Require(std::isfinite(stall_entity_responsibility) && stall_entity_responsibility > 0.0 &&
              stall_entity_responsibility <= 1.0,
          "stall_entity_responsibility", "must be in (0, 1]");
  RequirePositive(stall_time_horizon, "stall_time_horizon");
  Require(std::isfinite(stall_radius) && stall_radius > 0.0 && stall_radius <= 2.0, "stall_radius",
          "must be in (0, 2] m");
}

OrcaPlanner::OrcaPlanner(OrcaPlannerOptions options) : options_(options) { options_.Validate(); }

PlanSet OrcaPlanner::Plan(const Observation& observation, uint64_t /*seed*/) {
  const auto start = std::chrono::steady_clock::now();
  const OrcaPlannerOptions& o = options_;
  const double speed_limit = std::min(o.max_speed, observation.profile.v_max);
  const double dt = o.internal_dt;

  // Robots first, then entities: one agent list, so that neighbours are found alike.
  const size_t num_robots = observation.robots.size();
  std::vector<Agent> agents;
  agents.reserve(num_robots + observation.entities.size());
  for (const RobotObservation& robot : observation.robots) {
    agents.push_back({robot.position, robot.velocity,
                      AgentRadius(Role::kRobot, robot.geometry) + o.radius_margin});
  }
  for (const EntityObservation& entity : observation.entities) {
    agents.push_back({entity.position(), HistoryVelocity(entity.history, entity.valid),
                      AgentRadius(entity.role, entity.geometry)});
  }
  const std::vector<Segment> segments = ObstacleSegments(observation.obstacles);

  // The preferred velocity: straight for the local goal at the cruise speed; on the final goal,
  // slowing down to stop on it without passing it within a step.
  const auto preferred = [&](size_t r) -> Eigen::Vector2d {
    const RobotObservation& robot = observation.robots[r];
    const Eigen::Vector2d target = robot.LocalOrFinalGoal();
    const Eigen::Vector2d to_target = target - agents[r].position;
    const double distance = to_target.norm();
    if (distance < 1e-9) return Eigen::Vector2d::Zero();
    double speed = std::min({o.cruise_speed, speed_limit, distance / dt});
    if ((target - robot.goal).norm() < 1e-9) {
      speed = std::min(speed, std::sqrt(2.0 * o.stop_deceleration * distance));
    }
    return (speed / distance) * to_target;
  };

  std::vector<char> stalled(num_robots, 0);
  for (size_t r = 0; r < num_robots; ++r) {
    stalled[r] = RobotStalled(observation.robots[r], o.stall, observation.profile.d_goal);
  }

  std::vector<HalfPlane> planes;
  std::vector<std::pair<double, size_t>> neighbors;
  const auto new_velocity = [&](size_t r) -> Eigen::Vector2d {
    const Agent& self = agents[r];
    planes.clear();
    // Static obstacles first: the linear program keeps them hard when it has to relax.
    const double reach = o.obstacle_time_horizon * speed_limit + self.radius;
    for (const Segment& s : segments) {
      if ((self.position - s.a).dot(s.outward) < 0.0) continue;  // behind the outline's front
      if (SegmentDistance(s, self.position) > reach) continue;
      planes.push_back(ObstacleHalfPlane(s.a, s.b, self.position, self.velocity, self.radius,
                                         o.obstacle_time_horizon, dt));
    }
    const int num_hard = static_cast<int>(planes.size());
    neighbors.clear();
    for (size_t k = 0; k < agents.size(); ++k) {
      if (k == r) continue;
      const double distance = (agents[k].position - self.position).norm();
      if (distance <= o.neighbor_distance) neighbors.emplace_back(distance, k);
    }
    const size_t count = std::min(neighbors.size(), static_cast<size_t>(o.max_neighbors));
    std::partial_sort(neighbors.begin(), neighbors.begin() + count, neighbors.end());
    for (size_t n = 0; n < count; ++n) {
      const Agent& other = agents[neighbors[n].second];
      const bool robot = neighbors[n].second < num_robots;
      const bool assertive = !robot && stalled[r];
      const double radius = assertive ? std::min(self.radius, o.stall_radius) : self.radius;
      const AgentPair pair{other.position - self.position, self.velocity, other.velocity,
                           radius + other.radius};
      planes.push_back(AgentHalfPlane(
          pair, robot ? 0.5 : (assertive ? o.stall_entity_responsibility : o.entity_responsibility),
          assertive ? o.stall_time_horizon : o.time_horizon, dt, o.pass_right_bias));
    }
    return SolveOrcaLinearProgram(planes, num_hard, speed_limit, preferred(r)).velocity;
  };

  const int substeps = static_cast<int>(std::lround(kStepDt / dt));
  JointSample sample(num_robots);
  std::vector<Eigen::Vector2d> before(num_robots), velocity(num_robots);
  for (int t = 0; t < kPredSteps; ++t) {
    for (size_t r = 0; r < num_robots; ++r) before[r] = agents[r].position;
    for (int k = 0; k < substeps; ++k) {
      // Every robot decides on the same state, then all move: ORCA's simultaneous update.
      for (size_t r = 0; r < num_robots; ++r) velocity[r] = new_velocity(r);
      for (size_t r = 0; r < num_robots; ++r) agents[r].velocity = velocity[r];
      for (Agent& agent : agents) agent.position += dt * agent.velocity;
    }
    for (size_t r = 0; r < num_robots; ++r) {
      sample[r][t] = (agents[r].position - before[r]) / kStepDt;
    }
  }

  return SingleSamplePlan(
      sample, "single deterministic plan (orca)",
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace sage
