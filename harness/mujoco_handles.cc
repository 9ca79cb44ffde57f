#include "harness/mujoco_handles.h"

#include <array>

#include "harness/mujoco_messages.h"

namespace sage {

MjModelPtr LoadMjcf(const std::string& path) {
  RouteMujocoMessages();
  std::array<char, 1024> error{};
  MjModelPtr model(mj_loadXML(path.c_str(), nullptr, error.data(), error.size()));
  if (!model) throw HarnessError(path + ": MuJoCo cannot load the model: " + error.data());
  return model;
}

MjDataPtr MakeData(const mjModel& model) {
  RouteMujocoMessages();
  MjDataPtr data;
  try {
    data.reset(mj_makeData(&model));
  } catch (const MujocoError& e) {
    throw HarnessError(std::string("cannot allocate mjData: ") + e.what());
  }
  if (!data) throw HarnessError("MuJoCo: cannot allocate mjData");
  return data;
}

}  // namespace sage
