// RAII owners of MuJoCo's model and data: one const model shared by an episode's components,
// one data per episode, both freed exactly once.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "common/input_error.h"

namespace sage {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

class HarnessError : public InputError {
 public:
  using InputError::InputError;
};

// Compiles an MJCF file; throws HarnessError "<path>: <MuJoCo's message>" on failure.
MjModelPtr LoadMjcf(const std::string& path);
MjDataPtr MakeData(const mjModel& model);

}  // namespace sage
