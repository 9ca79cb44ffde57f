// The embodied suite: every planner executed closed loop in MuJoCo on generated
// (controlled, SocialGym-style) scenes and SDD replays, one cell = one episode = one JSON result.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "controllers/collision_monitor.h"
#include "experiments/lib/shard_runner.h"
#include "harness/episode.h"
#include "sage_core/planner.h"
#include "sage_core/planners/planner_registry.h"
#include "sage_core/sim/crowd_behaviour.h"
#include "world/scenario.h"

namespace sage {

// Every problem with a suite file, as one line: "<file>: <field>: <what>".
class EmbodiedConfigError : public InputError {
 public:
  using InputError::InputError;
};

// The planner rows of the suite: PlannerNames() plus "sage_open_loop", the "sage" planner run
// with the open-loop episode option (its first plan executed without replanning, which separates
// planning from replanning).
inline constexpr char kSageOpenLoop[] = "sage_open_loop";
const std::vector<std::string>& EmbodiedPlannerNames();

// A planner row of the suite: the registry's planner and the episode option it runs with.
struct EmbodiedPlannerEntry {
  std::string planner;
  bool open_loop = false;
};
EmbodiedPlannerEntry ResolveEmbodiedPlanner(const std::string& row);
bool IsSagePlanner(const std::string& name);

struct EmbodiedSuiteConfig {
  std::string name;
  std::vector<std::string> planners;
  std::vector<std::string> scene_sets;  // "controlled", "socialgym", "sdd"
  std::vector<int> robots;              // N_r
  std::vector<int> seeds;               // episode index of the generated sets; window pick of SDD
  double duration = 20.0;               // s per generated episode
  int entities = 12;                    // N_e requested of the generator
  uint64_t generator_seed = 0;
  CrowdBehaviourMix crowd;     // generated sets: how their entities walk and perceive the robots
  double sdd_duration = 12.0;  // s per SDD replay
  int sdd_max_entities = 12;
  std::vector<std::string> sdd_files;  // relative to the data root; seed picks seed % size
  int samples = 20;                    // SAGE
  int stride = 10;
  double lambda = 0.05;
  std::string selection = "lowest_energy";  // SagePlannerConfig::selection
  double consistency_weight = 1.0;
  double progress_weight = 1.0;
  double safety_margin = 0.1;          // SagePlannerConfig::safety_margin, under "safe"
  std::string precision = "float32";   // SagePlannerConfig::precision: "float32" or "bf16"
  std::string frame = "world";         // SagePlannerConfig::frame: "world" or "goal"
  std::string arrival = "model";       // SagePlannerConfig::arrival: "model" or "through"
  double stall_progress_weight = 0.0;  // SagePlannerConfig::stall_progress_weight
  bool passage_give_way = false;       // SagePlannerConfig::passage_give_way
  double deadline = kStepDt;           // wall seconds before a plan counts as a miss
  // Every planner's robots behind the collision monitor (EpisodeConfig::collision_monitor).
  std::optional<CollisionMonitorConfig> collision_monitor;
};

// Throws EmbodiedConfigError. Unknown keys are refused (a typo must not silently mean default).
EmbodiedSuiteConfig ParseEmbodiedSuiteConfig(const std::string& json_text,
                                             const std::string& source);
EmbodiedSuiteConfig LoadEmbodiedSuiteConfig(const std::string& path);

// planner x scene set x N_r x seed, in that nesting order; key "<planner>.<set>.nr<N>.s<seed>".
// SAGE cells carry the checkpoint's SHA-256 in their config, so results from another checkpoint
// are refused at merge time instead of being mixed; it must be non-empty when the suite has a
// SAGE planner (throws EmbodiedConfigError).
std::vector<TableCell> EmbodiedCells(const EmbodiedSuiteConfig& config,
                                     const std::string& checkpoint_sha256);

// One cell of the suite, typed. Its JSON (EmbodiedCellJson) is the cell's TableCell::config,
// which keys the finished results; everything that reads a cell back goes through
// EmbodiedCellFromJson.
struct EmbodiedCell {
  std::string planner;    // a row of EmbodiedPlannerNames()
  std::string scene_set;  // "controlled", "socialgym" or "sdd"
  int n_robots = 1;
  int seed = 0;
  double deadline = kStepDt;
  double duration = 20.0;
  int entities = 12;            // generated sets: N_e requested of the generator
  uint64_t generator_seed = 0;  // generated sets
  CrowdBehaviourMix crowd;      // generated sets; written to the cell's JSON unless the default
  std::string sdd_file;         // sdd: relative to the data root
  int max_entities = 12;        // sdd
  int samples = 20;             // SAGE rows
  int stride = 10;
  double lambda = 0.05;
  // Written to the cell's JSON only when not the paper's "lowest_energy", so that the cells of
  // suites from before the option keep their keys' results (absent means lowest energy).
  std::string selection = "lowest_energy";
  double consistency_weight = 1.0;
  double progress_weight = 1.0;        // written only under "progress", for the same reason
  double safety_margin = 0.1;          // written only under "safe", for the same reason
  std::string precision = "float32";   // written only when "bf16", for the same reason
  std::string frame = "world";         // written only when "goal", for the same reason
  std::string arrival = "model";       // written only when "through", for the same reason
  double stall_progress_weight = 0.0;  // written only when > 0, for the same reason
  bool passage_give_way = false;       // written only when true, for the same reason
  std::optional<CollisionMonitorConfig> collision_monitor;  // written only when set
  std::string checkpoint_sha256;
};

nlohmann::json EmbodiedCellJson(const EmbodiedCell& cell);
// Throws EmbodiedConfigError "<source>: <field>: <what>".
EmbodiedCell EmbodiedCellFromJson(const nlohmann::json& json, const std::string& source);

// The scenario a cell runs (generator episode or SDD replay), its duration already set.
// Throws on generator or data errors (the caller records them as a failed cell).
Scenario EmbodiedCellScenario(const EmbodiedCell& cell, const std::string& data_root);

struct EmbodiedRunContext {
  std::string checkpoint;    // SAGE planners
  std::string data_root;     // holds sdd/
  std::string episodes_dir;  // each episode's logs in <episodes_dir>/<key>/
  // Builds the planner of a cell; defaults to MakePlanner. Tests inject failing planners.
  std::function<std::unique_ptr<Planner>(const std::string&, const PlannerOptions&)> make_planner;
};

// Runs one cell: builds the scene and planner, runs the episode, returns its metrics (see
// EpisodeResultJson). A scene that cannot be built or an episode that fails is a result with
// "status": "failed" and "failure"; a planner that cannot be built (bad checkpoint) throws.
nlohmann::json RunEmbodiedCell(const TableCell& cell, const EmbodiedRunContext& context);

// Per-robot metrics, the planner statistics and "episode": robot means that the aggregate
// reads. Every number is finite; not-applicable values (no entity in range, no robot reached
// its goal) are null.
nlohmann::json EpisodeResultJson(const EpisodeResult& result, const Scenario& scenario);

}  // namespace sage
