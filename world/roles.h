// Agent roles of SAGE (SPEC section 2): pedestrians, cyclists/skaters, vehicles and robots, with
// their default footprint, social-ellipse sigmas, behaviour speed and rendering colour.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace sage {

enum class Role : int { kPha = 0, kHnaa = 1, kSsaa = 2, kRobot = 3 };
inline constexpr int kNumRoles = 4;

struct RoleTraits {
  std::string_view name;  // "PHA", "HNAA", "SSAA", "robot": the spelling of scenario files
  double length;          // default footprint along the heading (m)
  double width;           // default footprint across the heading (m)
  double sigma_lon;       // forward social ellipse, longitudinal semi-axis (m); 0 for robots
  double sigma_lat;       // lateral semi-axis (m); 0 for robots
  double nominal_speed;   // preferred speed of the social-force behaviour (m/s)
  std::array<float, 4> rgba;
};

const RoleTraits& TraitsOf(Role role);

// Accepts the canonical names case-insensitively; nullopt for anything else.
std::optional<Role> ParseRole(std::string_view name);

inline int RoleId(Role role) { return static_cast<int>(role); }

// Radius of the circle that circumscribes a length x width footprint (SPEC section 2 margins).
double CircumscribedRadius(double length, double width);

}  // namespace sage
