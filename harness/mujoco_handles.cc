#include "harness/mujoco_handles.h"

#include <array>

namespace sage {

MjModelPtr LoadMjcf(const std::string& path) {
  std::array<char, 1024> error{};
  MjModelPtr model(mj_loadXML(path.c_str(), nullptr, error.data(), error.size()));
  if (!model) throw HarnessError(path + ": MuJoCo cannot load the model: " + error.data());
  return model;
}

MjDataPtr MakeData(const mjModel& model) {
  MjDataPtr data(mj_makeData(&model));
  if (!data) throw HarnessError("MuJoCo: cannot allocate mjData");
  return data;
}

}  // namespace sage
