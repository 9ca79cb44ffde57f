// SDD multi-robot replays as embodied scenarios: N_r recorded agents of a window become robots
// (start = the proxy's position at t0, goal = its position 12 steps later), the others replay.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "common/input_error.h"
#include "sage_core/data/agent_track.h"
#include "world/scenario.h"

namespace sage {

struct SddReplayOptions {
  int num_robots = 3;
  uint64_t seed = 0;           // picks the window among the candidates
  double duration = 12.0;      // s of scenario time (entities replay up to this)
  int max_entities = 12;       // nearest to any robot at t0 (SPEC section 2's SDD neighbours)
  double entity_range = 10.0;  // SAGE units: only agents within this of a robot at t0
  double min_travel = 1.0;     // a proxy must move at least this far over its 12 future steps
  int t0_stride = 10;          // steps between candidate windows
  double arena_margin = 3.0;   // free floor around every replayed point (the open layout's walls)
};

// No window of the recording has num_robots moving proxies recorded t0-7 .. t0+12.
class SddReplayError : public InputError {
 public:
  using InputError::InputError;
};

// Candidates: t0 = first possible + k * t0_stride; per t0 the groups of ChooseRobotGroups over
// the eligible proxies (scene_windows.h) that travel at least min_travel and start clear of
// each other and of every other agent. Candidate
// SplitMix64(seed) mod count is taken. Coordinates are shifted so that the arena (an open
// layout around every used point) is centred on the origin; scenario time 0 is t0. Entities
// are the other agents recorded at t0, each replayed along its unbroken run from t0 (it holds
// its last point after the run ends). Validated by a ParseScenario round trip.
Scenario SddReplayScenario(const Recording& recording, const SddReplayOptions& options);

}  // namespace sage
