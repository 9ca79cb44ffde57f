#include "controllers/collision_monitor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace sage {
namespace {

// Nearer than standing still by more than this counts as closing in (m): below it the difference
// is the arc's rounding, not motion towards the body.
constexpr double kClosingTolerance = 1e-3;
constexpr int kBisections = 6;

Pose2 UnicyclePose(const Pose2& pose, double v, double omega, double t) {
  if (std::abs(omega) < 1e-9) {
    return {pose.position + v * t * Eigen::Vector2d(std::cos(pose.yaw), std::sin(pose.yaw)),
            pose.yaw};
  }
  const double yaw = pose.yaw + omega * t;
  return {pose.position + (v / omega) * Eigen::Vector2d(std::sin(yaw) - std::sin(pose.yaw),
                                                        std::cos(pose.yaw) - std::cos(yaw)),
          yaw};
}

bool IsBox(const MonitoredBody& body) {
  return body.half_extents.x() > 0.0 || body.half_extents.y() > 0.0;
}

double BoundingRadius(const MonitoredBody& body) {
  return IsBox(body) ? body.half_extents.norm() : body.radius;
}

std::array<Eigen::Vector2d, 4> Corners(const MonitoredBody& box) {
  const Eigen::Vector2d ax(std::cos(box.heading), std::sin(box.heading));
  const Eigen::Vector2d ay(-ax.y(), ax.x());
  const Eigen::Vector2d hx = box.half_extents.x() * ax, hy = box.half_extents.y() * ay;
  return {box.position + hx + hy, box.position + hx - hy, box.position - hx + hy,
          box.position - hx - hy};
}

MonitoredBody RobotBody(const Pose2& pose, const Eigen::Vector2d& half_extents) {
  MonitoredBody robot;
  robot.position = pose.position;
  robot.heading = pose.yaw;
  robot.half_extents = half_extents;
  return robot;
}

}  // namespace

void ValidateCollisionMonitorConfig(const CollisionMonitorConfig& config) {
  const auto fail = [](const std::string& field, const std::string& what) {
    throw std::invalid_argument("collision monitor: " + field + ": " + what);
  };
  if (!std::isfinite(config.horizon) || config.horizon <= 0.0) {
    fail("horizon", "must be positive and finite");
  }
  if (!std::isfinite(config.step) || config.step <= 0.0)
    fail("step", "must be positive and finite");
  if (config.step > config.horizon) fail("step", "must not exceed the horizon");
  if (!std::isfinite(config.margin) || config.margin < 0.0) {
    fail("margin", "must be non-negative and finite");
  }
  if (!(config.creep_speed >= 0.0 && config.creep_speed <= 0.1)) {
    fail("creep_speed", "must lie in [0, 0.1] m/s");
  }
}

double DistanceToBody(const MonitoredBody& body, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - body.position;
  if (!IsBox(body)) return d.norm() - body.radius;
  const double c = std::cos(body.heading), s = std::sin(body.heading);
  const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  const Eigen::Vector2d q = local.cwiseAbs() - body.half_extents;
  return q.cwiseMax(0.0).norm() + std::min(std::max(q.x(), q.y()), 0.0);
}

double DistanceBetween(const MonitoredBody& a, const MonitoredBody& b) {
  if (!IsBox(b)) return DistanceToBody(a, b.position) - b.radius;
  if (!IsBox(a)) return DistanceToBody(b, a.position) - a.radius;
  double d = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& corner : Corners(a)) d = std::min(d, DistanceToBody(b, corner));
  for (const Eigen::Vector2d& corner : Corners(b)) d = std::min(d, DistanceToBody(a, corner));
  return d;
}

CollisionMonitor::CollisionMonitor(const CollisionMonitorConfig& config, const Layout& layout)
    : config_(config) {
  ValidateCollisionMonitorConfig(config_);
  for (const Obstacle& o : layout.obstacles) {
    MonitoredBody wall;
    wall.position = o.center;
    if (o.shape == Obstacle::Shape::kBox) {
      wall.half_extents = o.half_extents;
      wall.heading = o.yaw;
    } else {
      wall.radius = o.radius;
    }
    walls_.push_back(wall);
  }
}

double CollisionMonitor::WallGap(const MonitoredBody& robot) const {
  double gap = std::numeric_limits<double>::infinity();
  for (const MonitoredBody& wall : walls_) gap = std::min(gap, DistanceBetween(robot, wall));
  return gap;
}

CollisionMonitorResult CollisionMonitor::Check(const Pose2& pose,
                                               const Eigen::Vector2d& robot_half_extents, double v,
                                               double omega,
                                               const std::vector<MonitoredBody>& bodies,
                                               const std::vector<int>& near,
                                               double wall_gap_standing) const {
  CollisionMonitorResult result;
  const MonitoredBody standing = RobotBody(pose, robot_half_extents);
  const int steps = static_cast<int>(std::floor(config_.horizon / config_.step + 1e-9));
  for (int k = 1; k <= steps; ++k) {
    const double t = k * config_.step;
    const MonitoredBody robot = RobotBody(UnicyclePose(pose, v, omega, t), robot_half_extents);
    const double wall_gap = WallGap(robot);
    if (wall_gap < config_.margin && wall_gap < wall_gap_standing - kClosingTolerance) {
      result.scale = 0.0;
      result.cause = CollisionMonitorResult::Cause::kWall;
      return result;
    }
    for (int i : near) {
      MonitoredBody moved = bodies[i];
      if (config_.predict_bodies) moved.position += t * moved.velocity;
      const double gap = DistanceBetween(robot, moved);
      if (gap >= config_.margin) continue;
      if (gap < DistanceBetween(standing, moved) - kClosingTolerance) {
        result.scale = 0.0;
        result.cause = CollisionMonitorResult::Cause::kBody;
        result.body = i;
        return result;
      }
    }
  }
  return result;
}

CollisionMonitorResult CollisionMonitor::Limit(const Pose2& pose,
                                               const Eigen::Vector2d& robot_half_extents, double v,
                                               double omega,
                                               const std::vector<MonitoredBody>& bodies,
                                               int self) const {
  if (v == 0.0 && omega == 0.0) return {};
  // Only bodies that the robot and they can bring within the margin over the horizon (turning,
  // its outline stays within its bounding circle).
  const double robot_reach =
      std::abs(v) * config_.horizon + robot_half_extents.norm() + config_.margin;
  std::vector<int> near;
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (static_cast<int>(i) == self) continue;
    const MonitoredBody& b = bodies[i];
    const double body_reach = config_.predict_bodies ? b.velocity.norm() * config_.horizon : 0.0;
    const double reach = robot_reach + body_reach + BoundingRadius(b);
    if ((b.position - pose.position).norm() < reach) near.push_back(static_cast<int>(i));
  }
  const double wall_gap_standing = WallGap(RobotBody(pose, robot_half_extents));
  const auto safe = [&](double v_scale, double omega_scale, const std::vector<int>& among) {
    return Check(pose, robot_half_extents, v_scale * v, omega_scale * omega, bodies, among,
                 wall_gap_standing)
               .cause == CollisionMonitorResult::Cause::kNone;
  };
  CollisionMonitorResult full =
      Check(pose, robot_half_extents, v, omega, bodies, near, wall_gap_standing);
  if (full.cause == CollisionMonitorResult::Cause::kNone) return full;
  // The largest safe scale in [lo, hi) by bisection, lo = 0 being safe.
  const auto largest = [](const std::function<bool(double)>& is_safe) {
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < kBisections; ++i) {
      const double mid = 0.5 * (lo + hi);
      (is_safe(mid) ? lo : hi) = mid;
    }
    return lo;
  };
  // Standing still is safe by definition. Turning on the spot usually is, but the outline's
  // corners sweep as it turns: where they would close in, the robot stands and turns slower.
  if (!safe(0.0, 1.0, near)) {
    full.scale = 0.0;
    full.omega_scale = largest([&](double s) { return safe(0.0, s, near); });
    return full;
  }
  full.scale = largest([&](double s) { return safe(s, 1.0, near); });
  // Edging on at the creep speed is for people, who make way; never into a wall or a teammate.
  const double creep = std::min(1.0, config_.creep_speed / std::max(std::abs(v), 1e-12));
  if (full.scale < creep) {
    std::vector<int> firm;
    for (int i : near) {
      if (!bodies[i].yields) firm.push_back(i);
    }
    if (safe(creep, 1.0, firm)) full.scale = creep;
  }
  return full;
}

}  // namespace sage
