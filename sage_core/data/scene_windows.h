// Cuts a recording into SceneWindows (T_obs = 8, T_pred = 12 at 0.4 s):
// recorded agents act as robot proxies, the agents around them at t = 0 are the
// perceived entities with their futures.
#pragma once

#include <vector>

#include "sage_core/data/agent_track.h"
#include "sage_core/data/pseudo_roles.h"
#include "sage_core/data/window.h"
#include "world/safety_profile.h"

namespace sage {

// Steps a robot proxy must have recorded: t0 - 7 .. t0 + 12.
inline constexpr int kWindowSteps = kObsSteps + kPredSteps;

struct WindowOptions {
  SafetyProfile profile;             // Observation::profile of every window
  int num_robots = 1;                // N_r: 1, or a multi-robot proxy window (ChooseRobotGroups)
  int max_entities = 8;              // nearest agents kept (8 ETH/UCY, 12 SDD); 0 keeps none
  double entity_range = 0.0;         // > 0: only agents within this distance of some robot at t0
  int stride = 1;                    // t0 = first possible t0 + k * stride
  SpeedThresholds speed_thresholds;  // roles of tracks without one
                                     // (speed_threshold strategy)
};

// Indices into recording.tracks of the agents with all of t0 - 7 .. t0 + 12
// recorded, ascending id.
std::vector<int> EligibleRobots(const Recording& recording, int t0);

// The window at t0 with the given tracks as robots (each must be eligible), in
// the given order. Robot: p^0, velocity (p^0 - p^-1) / dt, heading atan2 of
// that displacement (0 when it is below 1e-9), goal p^12, own geometry and
// history; truth.robot_future = p^1..p^12. Entities: every other agent recorded
// at t0 (and within entity_range), nearest to any robot first (ties by id), at
// most max_entities. History steps before the agent's latest unbroken run of
// recorded steps are masked false and hold a copy of the earliest position of
// that run; a future step not recorded is masked false and holds the last
// position before it. Roles: the track's role, or RoleFromMeanSpeed of the
// observed history when it has none.
SceneWindow AssembleWindow(const Recording& recording, int t0, const std::vector<int>& robots,
                           const WindowOptions& options);

// Every window of the recording: t0 ascending; per t0 one window per eligible
// agent (ascending id) when num_robots == 1, else one per group of
// ChooseRobotGroups over the eligible agents.
std::vector<SceneWindow> BuildWindows(const Recording& recording, const WindowOptions& options);

}  // namespace sage
