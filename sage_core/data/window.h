// A training/evaluation window: what the planner observes at t = 0 plus the
// recorded future of every robot (proxy) and entity, T_obs = 8 and T_pred = 12
// steps at 0.4 s.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "sage_core/observation.h"

namespace sage {

using FuturePositions = std::array<Eigen::Vector2d, kPredSteps>;  // p^1..p^12
using FutureMask = std::array<bool, kPredSteps>;

struct GroundTruth {
  std::vector<FuturePositions> robot_future;    // one per Observation::robots entry
  std::vector<FuturePositions> entity_future;   // one per Observation::entities entry
  std::vector<FutureMask> entity_future_valid;  // false where the entity was not recorded
};

struct SceneWindow {
  Observation observation;
  GroundTruth truth;
  std::string source;                // e.g. "eth_ucy/zara1/test/crowds_zara01.txt"
  double frame = 0.0;                // source frame (or time) of t = 0
  std::vector<int> robot_track_ids;  // source track ids of the robot proxies
  std::vector<Role> robot_roles;     // recorded role of each robot proxy's agent
                                     // (its SDD label or ETH/UCY pseudo-role), for
                                     // statistics and role-wise metrics
};

}  // namespace sage
