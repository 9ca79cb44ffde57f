#include "world/safety_profile.h"

namespace sage {

std::optional<SafetyProfile> ProfileByName(std::string_view name) {
  SafetyProfile p;
  p.name = std::string(name);
  if (name == "eth_ucy") {
    p.d_safe = 0.45;
    p.v_max = 2.5;
    p.d_goal = 0.5;
    p.w_r2r = 1.0;
  } else if (name == "sim") {
    p.d_safe = 0.30;
    p.v_max = 3.0;
    p.d_goal = 0.5;
    p.w_r2r = 1.5;
  } else if (name == "sdd") {
    p.d_safe = 0.35;
    p.v_max = 3.0;
    p.d_goal = 0.6;
    p.w_r2r = 1.0;
  } else {
    return std::nullopt;
  }
  return p;
}

}  // namespace sage
