// Counts that describe a set of windows: windows, distinct source files, robots
// and entities per role, and how many entity history / future steps are padding
// (masked false).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "sage_core/data/window.h"
#include "world/roles.h"

namespace sage {

struct DatasetStats {
  std::size_t windows = 0;
  std::size_t sources = 0;  // distinct SceneWindow::source values
  std::size_t robots = 0;
  std::size_t entities = 0;
  std::array<std::size_t, kNumRoles> robots_by_role{};    // SceneWindow::robot_roles
  std::array<std::size_t, kNumRoles> entities_by_role{};  // EntityObservation::role
  std::size_t entity_history_steps = 0;                   // entities x 8
  std::size_t entity_history_valid = 0;                   // of which recorded
  std::size_t entity_future_steps = 0;                    // entities x 12
  std::size_t entity_future_valid = 0;                    // of which recorded
};

DatasetStats ComputeStats(const std::vector<SceneWindow>& windows);

}  // namespace sage
