// How the simulated entities of a generated scene behave in an embodied evaluation: whether they
// walk their routes once or loop, and which share of them ignores the robots or is distracted.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "world/scenario.h"

namespace sage {

// kLoop: every entity cycles through its waypoints for the whole episode (the generator's
// default, made for 8 s training windows). kOnce: it walks its waypoints once and stands at the
// last, as the humans of CrowdNav stop at their goals, so that a passage the crowd goes through
// clears within a robot's time limit.
enum class EntityRouteMode { kLoop, kOnce };
std::string_view EntityRouteModeName(EntityRouteMode mode);
std::optional<EntityRouteMode> ParseEntityRouteMode(std::string_view name);

// The benchmark's cases of entity behaviour (CrowdNav's invisible robot, HuNavSim's distracted
// and hurried pedestrians) as shares of the simulated entities. The shares are disjoint: an
// entity is at most one of invisible, distracted or hurried; their sum is at most 1.
struct CrowdBehaviourMix {
  EntityRouteMode routes = EntityRouteMode::kLoop;
  double invisible_share = 0.0;   // robot_awareness = invisible
  double distracted_share = 0.0;  // attention = distracted
  double hurried_share = 0.0;     // attention = hurried

  bool IsDefault() const {
    return routes == EntityRouteMode::kLoop && invisible_share == 0.0 && distracted_share == 0.0 &&
           hurried_share == 0.0;
  }
  // Throws std::invalid_argument("<field>: <what>") for a NaN or out-of-range share.
  void Validate() const;
};

// Applies the mix to the scenario's simulated entities (replayed ones are left alone): the route
// mode to each, and round(share x count) entities of each case, drawn by a permutation seeded by
// `seed` (SplitMix64, the same on every platform), so an episode's mix is reproducible.
void ApplyCrowdBehaviourMix(const CrowdBehaviourMix& mix, uint64_t seed, Scenario& scenario);

}  // namespace sage
