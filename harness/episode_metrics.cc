#include "harness/episode_metrics.h"

#include <algorithm>
#include <cmath>

#include "harness/violation_monitor.h"
#include "world/interaction_radius.h"
#include "world/social_ellipse.h"

namespace sage {

std::string_view EpisodeOutcomeName(EpisodeOutcome outcome) {
  switch (outcome) {
    case EpisodeOutcome::kSuccess:
      return "success";
    case EpisodeOutcome::kCollision:
      return "collision";
    case EpisodeOutcome::kTimeout:
      return "timeout";
  }
  return "timeout";
}

EpisodeMetrics::EpisodeMetrics(const SafetyProfile& profile, const Layout& layout,
                               double robot_radius, double tick_dt,
                               const std::vector<double>& route_lengths,
                               const std::vector<double>& time_limits)
    : profile_(profile), layout_(layout), robot_radius_(robot_radius), tick_dt_(tick_dt) {
  robots_.resize(route_lengths.size());
  for (size_t j = 0; j < route_lengths.size(); ++j) {
    robots_[j].m.shortest_path = route_lengths[j];
    robots_[j].m.time_limit = time_limits.at(j);
  }
}

void EpisodeMetrics::Done(int robot, double t, DoneReason reason) {
  RobotMetrics& m = robots_.at(robot).m;
  if (m.done_reason != DoneReason::kNotDone) return;
  m.done_reason = reason;
  m.done_time = t;
}

void EpisodeMetrics::Tick(const TickSnapshot& tick) {
  const std::vector<EntityState>& entities = *tick.entities;
  for (size_t j = 0; j < tick.robots.size(); ++j) {
    const RobotTickState& r = tick.robots[j];
    Accumulator& a = robots_[j];
    RobotMetrics& m = a.m;
    // A robot's episode ends when it is done: it then stands as an obstacle for the others.
    if (m.done_reason != DoneReason::kNotDone && tick.time > m.done_time) continue;
    const Eigen::Vector2d& p = r.pose.position;
    a.trail.emplace_back(tick.time, p);
    const double speed = r.velocity.norm();
    ++a.ticks;
    a.speed_sum += speed;
    m.max_speed = std::max(m.max_speed, speed);
    if (a.has_last) {
      m.path_length += (p - a.last_position).norm();
      const Eigen::Vector2d accel = (r.velocity - a.last_velocity) / tick_dt_;
      a.accel_sum += accel.norm();
      m.max_acceleration = std::max(m.max_acceleration, accel.norm());
      ++a.accel_ticks;
      if (a.has_accel) {
        a.jerk_sq_sum += ((accel - a.last_accel) / tick_dt_).squaredNorm();
        ++a.jerk_ticks;
      }
      a.last_accel = accel;
      a.has_accel = true;
    }
    a.last_position = p;
    a.last_velocity = r.velocity;
    a.has_last = true;
    if (!m.reached && r.reached) {
      m.reached = true;
      m.time_to_goal = tick.time;
    }
    if (!r.reached && speed < kStallSpeed) m.stalled_time += tick_dt_;
    if (r.speed_scale < 1.0) m.monitor_slowed_time += tick_dt_;
    if (r.speed_scale < 1.0 && r.slowed_for_wall) m.monitor_wall_time += tick_dt_;
    m.final_goal_distance = r.goal_distance;
    a.speed_viol += speed > profile_.v_max;
    a.lateral_viol += std::abs(r.lateral) > profile_.v_lat_max;
    a.yaw_viol += std::abs(r.yaw_rate) > profile_.omega_max;
    m.max_lateral_slip = std::max(m.max_lateral_slip, std::abs(r.lateral));
    m.max_yaw_rate = std::max(m.max_yaw_rate, std::abs(r.yaw_rate));

    bool breach = false;
    double nearest = 1e9;
    const double c = std::cos(r.pose.yaw), s = std::sin(r.pose.yaw);
    for (const EntityState& e : entities) {
      const Eigen::Vector2d d = e.position - p;
      const double dist = d.norm();
      nearest = std::min(nearest, dist);
      m.min_entity_distance = std::min(m.min_entity_distance, dist);
      m.min_entity_clearance = std::min(m.min_entity_clearance, dist - robot_radius_ - e.radius);
      breach |= dist < SafetyMargin(profile_, robot_radius_, e.radius);
      if (dist > InteractionRadius({}, e.role, e.radius, e.velocity.norm())) continue;
      ++m.interaction_pair_ticks;
      a.pir_ticks += dist < profile_.personal_radius;
      a.svr_ticks += InsideSocialEllipse(TraitsOf(e.role), ToHeadingFrame(d.x(), d.y(), c, s));
    }
    for (size_t i = 0; i < tick.robots.size(); ++i) {
      if (i == j) continue;
      const double dist = (tick.robots[i].pose.position - p).norm();
      m.min_robot_distance = std::min(m.min_robot_distance, dist);
      breach |= dist < SafetyMargin(profile_, robot_radius_, robot_radius_);
    }
    a.breach_ticks += breach;
    if (nearest < kIntimateZone) {
      ++a.zone_ticks[0];
    } else if (nearest < kPersonalZone) {
      ++a.zone_ticks[1];
    } else if (nearest < kSocialZone) {
      ++a.zone_ticks[2];
    }
    m.min_wall_clearance = std::min(m.min_wall_clearance, layout_.Clearance(p) - robot_radius_);
  }
}

void EpisodeMetrics::Event(const ViolationEvent& event) {
  Accumulator& a = robots_.at(event.robot);
  RobotMetrics& m = a.m;
  if (IsContact(event.kind)) a.contacts.push_back({event.kind, event.start, event.at_fault});
  switch (event.kind) {
    case ViolationKind::kContactEntity:
      ++m.contacts_entity;
      if (event.other_role != Role::kRobot) ++m.contacts_entity_by_role[RoleId(event.other_role)];
      break;
    case ViolationKind::kContactRobot:
      ++m.contacts_robot;
      break;
    case ViolationKind::kContactWall:
      ++m.contacts_wall;
      break;
    default:
      break;
  }
}

void EpisodeMetrics::PlanIssued(int robot, double t, const Eigen::Vector2d& p0, double theta0,
                                const VelocitySequence& velocities) {
  Accumulator& a = robots_.at(robot);
  a.plan_t0 = t;
  a.plan_positions = IntegratePositions(p0, velocities);
  a.next_step = 0;
  const std::vector<Eigen::Vector2d> v(velocities.begin(), velocities.end());
  const KinematicViolationCounts counts =
      CountKinematicViolations(ComputeVelocityKinematics(v, theta0, kStepDt),
                               {profile_.v_max, profile_.v_lat_max, profile_.omega_max});
  a.m.planned_steps += counts.steps;
  a.plan_speed += counts.speed;
  a.plan_lateral += counts.lateral;
  a.plan_yaw += counts.yaw_rate;
}

void EpisodeMetrics::Track(int robot, double t, const Eigen::Vector2d& position) {
  Accumulator& a = robots_.at(robot);
  // Compare at each plan step time that has come (within half a control tick).
  while (a.next_step < kPredSteps &&
         t + 0.5 * tick_dt_ >= a.plan_t0 + kStepDt * (a.next_step + 1)) {
    const double error = (position - a.plan_positions[a.next_step]).norm();
    a.tracking_sum += error;
    a.m.max_tracking_error = std::max(a.m.max_tracking_error, error);
    ++a.m.tracking_samples;
    ++a.next_step;
  }
}

std::vector<RobotMetrics> EpisodeMetrics::Finish(double duration) const {
  std::vector<RobotMetrics> out;
  for (const Accumulator& a : robots_) {
    RobotMetrics m = a.m;
    const double end = m.done_reason != DoneReason::kNotDone ? m.done_time : duration;
    for (const Accumulator::Contact& c : a.contacts) {
      if (!c.at_fault) {
        ++m.hit_by;
        continue;
      }
      if (c.start > end + 1e-9) continue;  // after it was done: logged, not held against it
      if (m.first_at_fault_time < 0 || c.start < m.first_at_fault_time) {
        m.first_at_fault_time = c.start;
      }
      m.at_fault_entity += c.kind == ViolationKind::kContactEntity;
      m.at_fault_robot += c.kind == ViolationKind::kContactRobot;
      m.at_fault_wall += c.kind == ViolationKind::kContactWall;
    }
    const bool in_time = m.reached && m.time_to_goal <= m.time_limit + 1e-9;
    if (m.at_fault() > 0) {
      m.outcome = EpisodeOutcome::kCollision;
    } else if (in_time) {
      m.outcome = EpisodeOutcome::kSuccess;
    } else {
      m.outcome = EpisodeOutcome::kTimeout;
      // Stuck: hardly moved over the last part of its time.
      const double window = std::min(kStuckWindow, m.time_limit / 3.0);
      if (!a.trail.empty() && a.trail.back().first - a.trail.front().first >= window) {
        const Eigen::Vector2d& last = a.trail.back().second;
        double moved = 0.0;
        for (auto it = a.trail.rbegin(); it != a.trail.rend(); ++it) {
          if (a.trail.back().first - it->first > window) break;
          moved = std::max(moved, (it->second - last).norm());
        }
        m.stuck = moved < kStuckDistance;
      }
    }
    const double ticks = std::max<long>(a.ticks, 1);
    m.mean_speed = a.speed_sum / ticks;
    m.mean_acceleration = a.accel_ticks ? a.accel_sum / a.accel_ticks : 0.0;
    m.rms_jerk = a.jerk_ticks ? std::sqrt(a.jerk_sq_sum / a.jerk_ticks) : 0.0;
    m.speed_violation_rate = a.speed_viol / ticks;
    m.lateral_violation_rate = a.lateral_viol / ticks;
    m.yaw_rate_violation_rate = a.yaw_viol / ticks;
    m.margin_breach_rate = a.breach_ticks / ticks;
    if (m.interaction_pair_ticks > 0) {
      m.svr = static_cast<double>(a.svr_ticks) / m.interaction_pair_ticks;
      m.pir = static_cast<double>(a.pir_ticks) / m.interaction_pair_ticks;
    }
    for (int z = 0; z < 3; ++z) m.zone_share[z] = a.zone_ticks[z] / ticks;
    m.mean_tracking_error = m.tracking_samples ? a.tracking_sum / m.tracking_samples : 0.0;
    if (m.planned_steps > 0) {
      m.plan_speed_violation_rate = static_cast<double>(a.plan_speed) / m.planned_steps;
      m.plan_lateral_violation_rate = static_cast<double>(a.plan_lateral) / m.planned_steps;
      m.plan_yaw_rate_violation_rate = static_cast<double>(a.plan_yaw) / m.planned_steps;
    }
    m.spl = m.success() && m.shortest_path > 0
                ? m.shortest_path / std::max(m.path_length, m.shortest_path)
                : (m.success() ? 1.0 : 0.0);
    out.push_back(m);
  }
  return out;
}

}  // namespace sage
