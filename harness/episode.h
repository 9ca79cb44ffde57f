// One closed-loop episode: the scenario's scene in MuJoCo, physics at 500 Hz, tracking control
// at 50 Hz, replanning every 0.4 s from observed histories, monitors, logs and an optional hook.
#pragma once

#include <cstdint>
#include <string>

#include "harness/episode_types.h"
#include "sage_core/planner.h"
#include "world/scenario.h"

namespace sage {

// Runs one episode and writes scene.xml, log.jsonl, events.jsonl and summary.json to out_dir
// (created if missing). Planner failures end the episode as failed (recorded, not thrown);
// bad scenarios or unwritable outputs throw HarnessError / ScenarioError.
EpisodeResult RunEpisode(const Scenario& scenario, Planner& planner, const EpisodeConfig& config,
                         const std::string& out_dir, EpisodeHook* hook = nullptr);

// The seed of plan number `index` of an episode: a SplitMix64 mix, so plans are independent.
uint64_t PlanSeed(uint64_t episode_seed, uint64_t index);

}  // namespace sage
