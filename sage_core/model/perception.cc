#include "sage_core/model/perception.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "world/interaction_radius.h"
#include "world/roles.h"

namespace sage {

double EntitySpeed(const EntityObservation& entity) {
  const int last = kObsSteps - 1;
  if (!entity.valid[last] || !entity.valid[last - 1]) return 0.0;
  return (entity.history[last] - entity.history[last - 1]).norm() / kStepDt;
}

double PairRadius(const EntityObservation& entity, const PerceptionConfig& config) {
  InteractionRadiusParams params;
  params.pha_radius = config.pha_radius;
  params.speed_horizon = config.speed_horizon;
  params.walking_speed = config.walking_speed;
  params.sensing_range = config.sensing_range;
  params.fixed_for_pha = false;  // how the shipped checkpoints were trained
  return InteractionRadius(params, entity.role,
                           CircumscribedRadius(entity.geometry.x(), entity.geometry.y()),
                           EntitySpeed(entity));
}

std::vector<int> PerceivedEntities(const Observation& observation, const PerceptionConfig& config) {
  std::vector<std::pair<double, int>> candidates;
  for (int i = 0; i < static_cast<int>(observation.entities.size()); ++i) {
    const EntityObservation& e = observation.entities[i];
    if (!e.valid[kObsSteps - 1]) continue;
    double nearest = std::numeric_limits<double>::infinity();
    for (const RobotObservation& robot : observation.robots) {
      nearest = std::min(nearest, (robot.position - e.position()).norm());
    }
    if (nearest <= PairRadius(e, config)) candidates.emplace_back(nearest, i);
  }
  std::sort(candidates.begin(), candidates.end());
  const size_t keep = std::min(candidates.size(), static_cast<size_t>(config.max_entities));
  std::vector<int> indices;
  indices.reserve(keep);
  for (size_t k = 0; k < keep; ++k) indices.push_back(candidates[k].second);
  return indices;
}

}  // namespace sage
