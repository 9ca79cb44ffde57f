#include "controllers/reference_trajectory.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "controllers/velocity_kinematics.h"

namespace sage {
namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("ReferenceTrajectory: " + what);
}

}  // namespace

ReferenceTrajectory::ReferenceTrajectory(const Eigen::Vector2d& p0, double theta0,
                                         std::vector<Eigen::Vector2d> velocities, double dt,
                                         double t_start, const ReferenceOptions& options)
    : velocities_(std::move(velocities)), dt_(dt), t_start_(t_start) {
  Require(std::isfinite(dt) && dt > 0.0, "dt must be positive and finite");
  Require(std::isfinite(t_start), "t_start is not finite");
  Require(p0.allFinite(), "p0 is not finite");
  Require(std::isfinite(theta0), "theta0 is not finite");
  Require(std::isfinite(options.heading_min_speed) && options.heading_min_speed >= 0.0,
          "heading_min_speed must be non-negative and finite");
  const size_t n = velocities_.size();
  knots_.reserve(n + 1);
  headings_.reserve(n + 1);
  heading_times_.reserve(n + 1);
  knots_.push_back(p0);
  headings_.push_back(theta0);
  heading_times_.push_back(t_start);
  const double offset = options.heading_timing == HeadingTiming::kSegmentMidpoint ? 0.5 : 0.0;
  for (size_t t = 0; t < n; ++t) {
    const Eigen::Vector2d& v = velocities_[t];
    if (!v.allFinite()) {
      std::ostringstream what;
      what << "velocities[" << t << "] is not finite";
      Require(false, what.str());
    }
    knots_.push_back(knots_.back() + dt * v);
    // Held while the direction is noise. SPEC's atan2(v_y, v_x + eps) only
    // guards v = 0, which the hold rule already excludes, so the exact
    // direction is used.
    double heading = headings_.back();
    if (v.norm() >= options.heading_min_speed && v.norm() > 0.0) {
      heading += WrapAngle(std::atan2(v.y(), v.x()) - headings_.back());
    }
    headings_.push_back(heading);
    heading_times_.push_back(t_start + (static_cast<double>(t + 1) - offset) * dt);
  }
}

ReferenceSample ReferenceTrajectory::Sample(double t) const {
  Require(std::isfinite(t), "sample time is not finite");
  ReferenceSample s;
  if (t < t_start_ || velocities_.empty()) {
    s.pose = {knots_.front(), WrapAngle(headings_.front())};
    return s;
  }
  if (t >= end_time()) {
    s.pose = {knots_.back(), WrapAngle(headings_.back())};
    return s;
  }
  // Segment k (0-based) runs from knot k to knot k + 1 at velocities_[k].
  const size_t k =
      std::min(static_cast<size_t>(std::floor((t - t_start_) / dt_)), velocities_.size() - 1);
  const double into_segment = t - (t_start_ + static_cast<double>(k) * dt_);
  s.pose.position = knots_[k] + into_segment * velocities_[k];

  // Heading: linear between the two heading nodes around t, held after the last
  // one.
  const auto next = std::upper_bound(heading_times_.begin(), heading_times_.end(), t);
  double heading = headings_.back();
  if (next != heading_times_.end()) {
    const size_t i = static_cast<size_t>(next - heading_times_.begin());
    const double span = heading_times_[i] - heading_times_[i - 1];
    s.omega_ref = (headings_[i] - headings_[i - 1]) / span;
    heading = headings_[i - 1] + s.omega_ref * (t - heading_times_[i - 1]);
  }
  s.pose.yaw = WrapAngle(heading);
  s.v_ref = velocities_[k].dot(Eigen::Vector2d(std::cos(heading), std::sin(heading)));
  return s;
}

}  // namespace sage
