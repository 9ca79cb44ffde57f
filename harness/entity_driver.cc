#include "harness/entity_driver.h"

#include <algorithm>
#include <cmath>

#include "harness/mujoco_handles.h"
#include "world/route.h"

namespace sage {
namespace {

// Below this speed an entity keeps its heading: the direction of a near-zero displacement is noise.
constexpr double kHeadingSpeed = 0.05;

// Tightest turning radius of a simulated rider or vehicle (m): its heading turns at most at
// speed / radius, so a body on wheels does not spin in place when the forces jitter its velocity
// (a walker turns on the spot; the force model itself is holonomic). A bicycle at walking pace
// turns within about 1 m, a small car within about 3 m.
double TurningRadius(Role role) {
  switch (role) {
    case Role::kHnaa:
      return 1.0;
    case Role::kSsaa:
      return 3.0;
    default:
      return 0.0;
  }
}
// A waypoint counts as reached within this distance (m); the next one becomes the goal.
constexpr double kWaypointReach = 0.5;
// How often an entity checks that its next waypoint is in sight (s), and the margin beyond its
// circumscribed radius that a detour keeps from the walls (m). A check is a segment test; only a
// blocked entity plans (A* on a 0.2 m grid), at most this often.
constexpr double kDetourCheckPeriod = 0.5;
constexpr double kDetourMargin = 0.05;
constexpr double kDetourResolution = 0.2;

// Attention (world/scenario.h): a distracted entity does not anticipate where others are going
// (it reacts to where they are, hence late) and feels half their social repulsion; a hurried one
// walks 30 % faster and keeps 0.6 times the berth (repulsion range), close to the factor by which
// the berth of the faster half of a crowd is smaller. Contact forces are unchanged: bodies do not
// pass through each other however absent-minded their owner.
constexpr double kDistractedRepulsionGain = 0.5;
constexpr double kHurriedSpeedFactor = 1.3;
constexpr double kHurriedRangeFactor = 0.6;

void ApplyAttention(Attention attention, SocialForceAgent& agent) {
  switch (attention) {
    case Attention::kAttentive:
      break;
    case Attention::kDistracted:
      agent.repulsion_gain = kDistractedRepulsionGain;
      agent.anticipation_factor = 0.0;
      break;
    case Attention::kHurried:
      agent.range_factor = kHurriedRangeFactor;
      break;
  }
}

SocialForceBehaviour BehaviourFromTrajectory(const TimedTrajectory& trajectory) {
  // Waypoints every 2 s of the recording keep the simulated entity on the recorded route.
  SocialForceBehaviour b;
  b.start = trajectory.points.front();
  b.start_time = trajectory.t0;
  const int stride = std::max(1, static_cast<int>(std::lround(2.0 / trajectory.dt)));
  double length = 0.0;
  for (size_t i = 1; i < trajectory.points.size(); ++i) {
    length += (trajectory.points[i] - trajectory.points[i - 1]).norm();
    if (i % stride == 0 || i + 1 == trajectory.points.size()) {
      b.waypoints.push_back(trajectory.points[i]);
    }
  }
  const double duration = trajectory.EndTime() - trajectory.t0;
  b.desired_speed = duration > 0 ? length / duration : 0.0;
  if (b.waypoints.empty()) b.waypoints.push_back(b.start);
  return b;
}

}  // namespace

std::string_view EntityMotionModeName(EntityMotionMode mode) {
  switch (mode) {
    case EntityMotionMode::kScenario:
      return "scenario";
    case EntityMotionMode::kReplay:
      return "replay";
    case EntityMotionMode::kSocialForce:
      return "social_force";
  }
  return "?";
}

EntityDriver::EntityDriver(const Scenario& scenario, const Layout& layout, EntityMotionMode mode,
                           const SocialForceParams& params)
    : specs_(scenario.entities), layout_(layout), obstacles_(layout.obstacles), model_(params) {
  states_.resize(specs_.size());
  simulated_flag_.assign(specs_.size(), false);
  for (size_t k = 0; k < specs_.size(); ++k) {
    const EntitySpec& spec = specs_[k];
    EntityState& s = states_[k];
    s.role = spec.role;
    s.geometry = EntityGeometry(spec);
    s.radius = CircumscribedRadius(s.geometry.x(), s.geometry.y());
    bool simulate = false;
    SocialForceBehaviour behaviour;
    switch (mode) {
      case EntityMotionMode::kScenario:
        simulate = spec.behaviour.has_value();
        if (simulate) behaviour = *spec.behaviour;
        break;
      case EntityMotionMode::kReplay:
        if (!spec.trajectory) {
          throw HarnessError("entities[" + std::to_string(k) + "] (" + spec.name +
                             "): replay mode needs a recorded trajectory");
        }
        break;
      case EntityMotionMode::kSocialForce:
        simulate = true;
        behaviour = spec.behaviour ? *spec.behaviour : BehaviourFromTrajectory(*spec.trajectory);
        break;
    }
    if (!simulate && !spec.trajectory) {
      throw HarnessError("entities[" + std::to_string(k) + "] (" + spec.name +
                         "): neither a trajectory nor a behaviour");
    }
    simulated_flag_[k] = simulate;
    if (simulate) {
      Simulated sim;
      sim.entity = static_cast<int>(k);
      sim.waypoints = behaviour.waypoints;
      sim.start_time = behaviour.start_time;
      sim.desired_speed =
          behaviour.desired_speed > 0 ? behaviour.desired_speed : TraitsOf(spec.role).nominal_speed;
      if (behaviour.attention == Attention::kHurried) sim.desired_speed *= kHurriedSpeedFactor;
      sim.loop = behaviour.loop;
      sim.robot_awareness = behaviour.robot_awareness;
      sim.attention = behaviour.attention;
      simulated_.push_back(sim);
      s.position = behaviour.start;
      const Eigen::Vector2d first = sim.waypoints.empty() ? s.position : sim.waypoints.front();
      const Eigen::Vector2d d = first - s.position;
      s.heading = d.norm() > 1e-9 ? std::atan2(d.y(), d.x()) : 0.0;
    } else {
      UpdateReplay(static_cast<int>(k), 0.0);
      // The initial heading looks ahead along the recording rather than at a standing start.
      const TimedTrajectory& tr = *spec.trajectory;
      for (size_t i = 1; i < tr.points.size(); ++i) {
        const Eigen::Vector2d d = tr.points[i] - tr.points[0];
        if (d.norm() > 1e-3) {
          s.heading = std::atan2(d.y(), d.x());
          break;
        }
      }
    }
  }
}

void EntityDriver::UpdateHeading(EntityState& s) {
  if (s.velocity.norm() > kHeadingSpeed) s.heading = std::atan2(s.velocity.y(), s.velocity.x());
}

void EntityDriver::UpdateSimulatedHeading(EntityState& s, double dt) {
  const double speed = s.velocity.norm();
  if (speed <= kHeadingSpeed) return;
  const double target = std::atan2(s.velocity.y(), s.velocity.x());
  const double radius = TurningRadius(s.role);
  if (radius <= 0.0) {
    s.heading = target;
    return;
  }
  const double turn = std::remainder(target - s.heading, 2.0 * M_PI);
  const double max_turn = speed / radius * dt;
  s.heading = std::remainder(s.heading + std::clamp(turn, -max_turn, max_turn), 2.0 * M_PI);
}

void EntityDriver::UpdateReplay(int k, double t) {
  const TimedTrajectory& tr = *specs_[k].trajectory;
  EntityState& s = states_[k];
  s.position = tr.PositionAt(t);
  s.velocity = tr.VelocityAt(t);
  UpdateHeading(s);
}

void EntityDriver::Update(double t, const std::vector<Pose2>& robot_poses,
                          const std::vector<Eigen::Vector2d>& robot_velocities) {
  const double dt = t - time_;
  for (size_t k = 0; k < specs_.size(); ++k) {
    if (!simulated_flag_[k]) UpdateReplay(static_cast<int>(k), t);
  }
  if (!simulated_.empty() && dt > 0) {
    agents_.clear();
    for (Simulated& sim : simulated_) {
      EntityState& s = states_[sim.entity];
      SocialForceAgent a;
      a.position = s.position;
      a.velocity = s.velocity;
      a.radius = s.radius;
      a.role = s.role;
      // Advance along the route; the final waypoint is held (or the route restarts when looping).
      while (sim.next_waypoint < sim.waypoints.size() &&
             (sim.waypoints[sim.next_waypoint] - s.position).norm() < kWaypointReach &&
             (sim.loop || sim.next_waypoint + 1 < sim.waypoints.size())) {
        sim.next_waypoint =
            sim.loop ? (sim.next_waypoint + 1) % sim.waypoints.size() : sim.next_waypoint + 1;
        if (sim.loop && sim.waypoints.size() == 1) break;
      }
      const Eigen::Vector2d waypoint =
          sim.waypoints.empty() ? s.position : sim.waypoints[sim.next_waypoint];
      const bool waiting = t < sim.start_time;
      const bool arrived = !sim.loop && sim.next_waypoint + 1 >= sim.waypoints.size() &&
                           (waypoint - s.position).norm() < 0.2;
      if (sim.detour && (*sim.detour - s.position).norm() < kWaypointReach) {
        sim.detour.reset();
        sim.next_detour_check = t;
      }
      if (!waiting && t >= sim.next_detour_check) {
        sim.next_detour_check = t + kDetourCheckPeriod;
        sim.detour.reset();
        if (!SegmentClear(layout_, s.position, waypoint, s.radius, kDetourResolution)) {
          RoutePlannerOptions options;
          options.clearance = s.radius + kDetourMargin;
          options.resolution = kDetourResolution;
          if (!detour_grid_) detour_grid_.emplace(layout_, kDetourResolution);
          const std::optional<Route> route =
              PlanRoute(layout_, s.position, waypoint, options, &*detour_grid_);
          if (route && route->points.size() > 2) sim.detour = route->points[1];
        }
      }
      a.goal = sim.detour ? *sim.detour : waypoint;
      a.desired_speed = waiting || arrived ? 0.0 : sim.desired_speed;
      a.reactive = !waiting;
      // Riders and vehicles meet robots as their boxes (a pedestrian's circle fits its body).
      if (s.role != Role::kPha) {
        a.footprint = s.geometry;
        a.yaw = s.heading;
      }
      a.sees_robots = sim.robot_awareness == RobotAwareness::kAware;
      ApplyAttention(sim.attention, a);
      agents_.push_back(a);
    }
    // Replayed entities and robots push simulated ones but are not pushed back.
    for (size_t k = 0; k < specs_.size(); ++k) {
      if (simulated_flag_[k]) continue;
      SocialForceAgent a;
      a.position = states_[k].position;
      a.velocity = states_[k].velocity;
      a.radius = states_[k].radius;
      a.role = states_[k].role;
      a.reactive = false;
      agents_.push_back(a);
    }
    const RoleTraits& robot = TraitsOf(Role::kRobot);
    for (size_t j = 0; j < robot_poses.size(); ++j) {
      SocialForceAgent a;
      a.position = robot_poses[j].position;
      a.yaw = robot_poses[j].yaw;
      a.velocity = j < robot_velocities.size() ? robot_velocities[j] : Eigen::Vector2d::Zero();
      a.footprint = Eigen::Vector2d(robot.length, robot.width);
      a.radius = CircumscribedRadius(robot.length, robot.width);
      a.role = Role::kRobot;
      a.reactive = false;
      agents_.push_back(a);
    }
    model_.Step(agents_, obstacles_, dt);
    for (size_t i = 0; i < simulated_.size(); ++i) {
      EntityState& s = states_[simulated_[i].entity];
      if (!agents_[i].reactive) {
        s.velocity.setZero();
        continue;
      }
      s.position = agents_[i].position;
      s.velocity = agents_[i].velocity;
      UpdateSimulatedHeading(s, dt);
    }
  }
  time_ = t;
}

Eigen::Vector2d EntityDriver::PositionAt(int k, double t) const {
  if (!simulated_flag_[k]) return specs_[k].trajectory->PositionAt(t);
  return states_[k].position + (t - time_) * states_[k].velocity;
}

}  // namespace sage
