// MuJoCo's errors and warnings through the project instead of exit() and MUJOCO_LOG.TXT: errors
// become sage::MujocoError exceptions, warnings are read per mjData and reported by the episode.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sage {

// A MuJoCo error (mju_error: an allocation or stack overflow, an invalid call). The mjData it
// happened in is not usable afterwards.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Installs the process's MuJoCo message handlers (once; safe to call from any thread and
// often): mju_user_error throws MujocoError("MuJoCo: <message>"), mju_user_warning prints
// "MuJoCo warning: <message>" to stderr. MuJoCo's handlers are process-wide function pointers,
// so this is the one place that sets them; every owner of an mjModel calls it first.
void RouteMujocoMessages();

// "CONTACTFULL", "BADQACC", ... for mjtWarning values; "UNKNOWN" otherwise.
std::string_view PhysicsWarningName(int warning);

struct PhysicsWarning {
  int warning = 0;     // mjtWarning
  std::string name;    // PhysicsWarningName(warning)
  int count = 0;       // occurrences so far in this mjData
  int info = 0;        // MuJoCo's extra information of the last occurrence
  bool fatal = false;  // MuJoCo reset the state (BADQACC) or the state is otherwise unusable
};

// Which of mjData::warning rose since the last Poll. BADQACC is fatal: MuJoCo found a
// non-finite or huge acceleration and reset the state, so an episode that went on would report
// a robot teleported back to its start.
class PhysicsWarningMonitor {
 public:
  std::vector<PhysicsWarning> Poll(const mjData& data);

 private:
  std::array<int, mjNWARNING> seen_{};
};

}  // namespace sage
