#include "controllers/diff_drive.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sage {
namespace {

void RequirePositive(double value, const char* field) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream what;
  what << "DiffDriveParams." << field << ": must be positive and finite (got " << value << ")";
  throw std::invalid_argument(what.str());
}

}  // namespace

void ValidateDiffDriveParams(const DiffDriveParams& params) {
  RequirePositive(params.wheel_radius, "wheel_radius");
  RequirePositive(params.track_width, "track_width");
  RequirePositive(params.wheel_max_speed, "wheel_max_speed");
}

WheelSpeeds WheelSpeedsFromBody(double v, double omega, const DiffDriveParams& params) {
  const double half_track_rate = 0.5 * omega * params.track_width;
  return {(v - half_track_rate) / params.wheel_radius, (v + half_track_rate) / params.wheel_radius};
}

BodyVelocity BodyFromWheelSpeeds(const WheelSpeeds& wheels, const DiffDriveParams& params) {
  return {0.5 * params.wheel_radius * (wheels.right + wheels.left),
          params.wheel_radius * (wheels.right - wheels.left) / params.track_width};
}

}  // namespace sage
