#include "sage_core/data/dataset_stats.h"

#include <set>
#include <string>

namespace sage {

DatasetStats ComputeStats(const std::vector<SceneWindow>& windows) {
  DatasetStats stats;
  std::set<std::string> sources;
  for (const SceneWindow& w : windows) {
    ++stats.windows;
    sources.insert(w.source);
    stats.robots += w.observation.robots.size();
    for (Role role : w.robot_roles) ++stats.robots_by_role[RoleId(role)];
    for (const EntityObservation& e : w.observation.entities) {
      ++stats.entities;
      ++stats.entities_by_role[RoleId(e.role)];
      stats.entity_history_steps += kObsSteps;
      for (bool v : e.valid) stats.entity_history_valid += v;
    }
    for (const FutureMask& mask : w.truth.entity_future_valid) {
      stats.entity_future_steps += kPredSteps;
      for (bool v : mask) stats.entity_future_valid += v;
    }
  }
  stats.sources = sources.size();
  return stats;
}

}  // namespace sage
