#include "world/roles.h"

#include <cctype>
#include <cmath>
#include <string>

namespace sage {
namespace {

// Geometry and sigmas are SPEC section 2. Speeds are this project's choice for the behaviour
// model: walking pace, a relaxed cyclist, a car at shared-space speed.
constexpr std::array<RoleTraits, kNumRoles> kTraits = {{
    {"PHA", 0.5, 0.5, 2.0, 1.0, 1.3, {0.95f, 0.55f, 0.15f, 1.0f}},
    {"HNAA", 1.8, 0.6, 2.6, 1.2, 3.0, {0.60f, 0.30f, 0.85f, 1.0f}},
    {"SSAA", 4.5, 1.8, 1.2, 0.7, 4.0, {0.85f, 0.15f, 0.15f, 1.0f}},
    {"robot", 0.6, 0.5, 0.0, 0.0, 1.0, {0.15f, 0.45f, 0.95f, 1.0f}},
}};

}  // namespace

const RoleTraits& TraitsOf(Role role) { return kTraits.at(static_cast<size_t>(role)); }

std::optional<Role> ParseRole(std::string_view name) {
  for (int i = 0; i < kNumRoles; ++i) {
    const std::string_view canonical = kTraits[i].name;
    if (canonical.size() != name.size()) continue;
    bool equal = true;
    for (size_t c = 0; c < name.size() && equal; ++c) {
      equal = std::tolower(static_cast<unsigned char>(name[c])) ==
              std::tolower(static_cast<unsigned char>(canonical[c]));
    }
    if (equal) return static_cast<Role>(i);
  }
  return std::nullopt;
}

double CircumscribedRadius(double length, double width) { return 0.5 * std::hypot(length, width); }

}  // namespace sage
