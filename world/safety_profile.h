// Per-dataset safety thresholds of SPEC section 2 (d_safe, v_max, d_goal) and the shared
// kinematic limits, used by the guidance energy, the metrics and the harness monitors alike.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace sage {

struct SafetyProfile {
  std::string name = "sim";
  double d_safe = 0.30;          // clearance added to the circumscribed radii (m)
  double v_max = 3.0;            // speed limit (m/s)
  double d_goal = 0.5;           // waypoint tolerance (m)
  double v_lat_max = 0.15;       // body-frame lateral (slip) speed limit (m/s)
  double omega_max = 1.2;        // yaw-rate limit (rad/s)
  double personal_radius = 1.2;  // Hall's personal zone, for PIR (m)
  double w_r2r = 1.5;            // robot-robot weight of the collision energy
};

// "eth_ucy" (0.45, 2.5, 0.5), "sim" (0.30, 3.0, 0.5), "sdd" (0.35, 3.0, 0.6; w_r2r 1.0).
std::optional<SafetyProfile> ProfileByName(std::string_view name);

// Safety margin m_ab = d_safe + r_a + r_b with circumscribed radii (0 for point data).
inline double SafetyMargin(const SafetyProfile& p, double radius_a, double radius_b) {
  return p.d_safe + radius_a + radius_b;
}

}  // namespace sage
