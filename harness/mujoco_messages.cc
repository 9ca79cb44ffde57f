#include "harness/mujoco_messages.h"

#include <cstdio>
#include <mutex>

namespace sage {
namespace {

void ThrowMujocoError(const char* message) { throw MujocoError(std::string("MuJoCo: ") + message); }

void PrintMujocoWarning(const char* message) {
  std::fprintf(stderr, "MuJoCo warning: %s\n", message);
}

}  // namespace

void RouteMujocoMessages() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowMujocoError;
    mju_user_warning = PrintMujocoWarning;
  });
}

std::string_view PhysicsWarningName(int warning) {
  switch (warning) {
    case mjWARN_INERTIA:
      return "INERTIA";
    case mjWARN_CONTACTFULL:
      return "CONTACTFULL";
    case mjWARN_CNSTRFULL:
      return "CNSTRFULL";
    case mjWARN_VGEOMFULL:
      return "VGEOMFULL";
    case mjWARN_BADQPOS:
      return "BADQPOS";
    case mjWARN_BADQVEL:
      return "BADQVEL";
    case mjWARN_BADQACC:
      return "BADQACC";
    case mjWARN_BADCTRL:
      return "BADCTRL";
    default:
      return "UNKNOWN";
  }
}

std::vector<PhysicsWarning> PhysicsWarningMonitor::Poll(const mjData& data) {
  std::vector<PhysicsWarning> risen;
  for (int w = 0; w < mjNWARNING; ++w) {
    const int count = data.warning[w].number;
    if (count <= seen_[w]) continue;
    seen_[w] = count;
    PhysicsWarning warning;
    warning.warning = w;
    warning.name = std::string(PhysicsWarningName(w));
    warning.count = count;
    warning.info = data.warning[w].lastinfo;
    // MuJoCo resets the state on a bad position, velocity or acceleration.
    warning.fatal = w == mjWARN_BADQPOS || w == mjWARN_BADQVEL || w == mjWARN_BADQACC;
    risen.push_back(std::move(warning));
  }
  return risen;
}

}  // namespace sage
