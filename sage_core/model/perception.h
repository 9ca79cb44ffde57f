// The team's perceived entity set O_N^0 (SPEC section 4, paper Sec. III-C1): a pair radius per
// entity that grows with its size and speed, capped by the sensing range, nearest first.
#pragma once

#include <vector>

#include "sage_core/model/model_config.h"
#include "sage_core/observation.h"

namespace sage {

// Speed over the last observed step (0 when either of the last two steps is invalid).
double EntitySpeed(const EntityObservation& entity);

// R_i of PerceptionConfig: 3.6 m for a walking pedestrian (or point agent), larger for bigger or
// faster entities, never above the sensing range.
double PairRadius(const EntityObservation& entity, const PerceptionConfig& config);

// Indices into observation.entities of the perceived entities: currently observed and within
// their pair radius of at least one robot, sorted by distance to the nearest robot (ties by
// index), at most config.max_entities.
std::vector<int> PerceivedEntities(const Observation& observation, const PerceptionConfig& config);

}  // namespace sage
