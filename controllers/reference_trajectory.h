// The reference pose trajectory of a plan: positions integrated from planned world-frame
// velocities, headings from their directions (SPEC section 3), sampled at any time.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "controllers/pose2.h"

namespace sage {

// When the heading of segment t (the direction of v^t) is reached. Both interpolate the heading
// linearly, so it is continuous, at the rate omega^t = wrap(theta^t - theta^{t-1}) / dt.
enum class HeadingTiming {
  // At the middle of segment t. A circular arc's chord is parallel to the arc's tangent at the
  // chord's midpoint, so on curves the reference heading then matches the direction of travel at
  // every instant. The first half-segment turns from theta^0 to theta^1 (twice the rate).
  kSegmentMidpoint,
  // At knot t, the end of segment t; the literal reading of SPEC section 3. On a curve the heading
  // lags the direction of travel by omega dt / 2 on average, which the tracker turns into a steady
  // cross-track offset of about (k_theta / k_y) omega dt / 2.
  kSegmentEnd,
};

struct ReferenceOptions {
  // Below this planned speed (m/s) the direction of v^t is noise (a diffusion sample of a robot
  // standing still points anywhere) and the SPEC's atan2(v_y, v_x + eps) would spin the robot on
  // the spot: the heading of such a segment is held from the previous segment (theta^0 for the
  // first).
  double heading_min_speed = 0.05;
  HeadingTiming heading_timing = HeadingTiming::kSegmentMidpoint;
};

struct ReferenceSample {
  Pose2 pose;
  // Feedforward speed: the planned velocity's component along the reference heading (m/s). It
  // equals |v^t| where the heading points along the segment and falls towards zero while the
  // heading swings through a sharp turn or a reversal (with kSegmentEnd timing, whose heading lags,
  // it can go negative).
  double v_ref = 0.0;
  double omega_ref = 0.0;  // rate of the reference heading (rad/s)
};

// Knots p^t = p^0 + dt sum_{tau<=t} v^tau at times t_start + t dt, t = 0..T, joined by straight
// segments traversed at v^t. Before t_start the start pose (p^0, theta^0) is held, from
// t_start + T dt the final pose (p^T, theta^T), both with zero velocity.
class ReferenceTrajectory {
 public:
  // Throws std::invalid_argument (one line naming the argument) if dt <= 0, an input is not finite
  // or heading_min_speed < 0. `velocities` may be empty: the start pose is held.
  ReferenceTrajectory(const Eigen::Vector2d& p0, double theta0,
                      std::vector<Eigen::Vector2d> velocities, double dt, double t_start,
                      const ReferenceOptions& options = {});

  ReferenceSample Sample(double t) const;  // throws if t is not finite

  double start_time() const { return t_start_; }
  double end_time() const { return t_start_ + dt_ * steps(); }
  double dt() const { return dt_; }
  int steps() const { return static_cast<int>(velocities_.size()); }
  const std::vector<Eigen::Vector2d>& velocities() const { return velocities_; }
  const std::vector<Eigen::Vector2d>& knots() const { return knots_; }  // p^0..p^T
  // theta^0 and the segment headings theta^1..theta^T after the hold rule, unwrapped (each differs
  // from the previous one by at most pi) so that they can be interpolated directly.
  const std::vector<double>& headings() const { return headings_; }

 private:
  std::vector<Eigen::Vector2d> velocities_;
  std::vector<Eigen::Vector2d> knots_;
  std::vector<double> headings_;
  std::vector<double> heading_times_;  // when headings_[i] is reached
  double dt_;
  double t_start_;
};

}  // namespace sage
