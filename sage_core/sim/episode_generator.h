// Controlled-simulation episodes (paper Sec. V and Appendix A): robots with conflicting
// waypoints among role-mixed entities in the nine layouts, simulated with the role-aware social
// force and recorded at 0.4 s as sage::Scenario (entities' trajectories, robots' expert futures).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sage_core/sim/social_force.h"
#include "sage_core/sim/unicycle_expert.h"
#include "world/layout.h"
#include "world/scenario.h"

namespace sage {

// "controlled": open, crossing, corridor, bottleneck, intersection (the paper's controlled
// simulation); "socialgym": doorway, hallway, intersection, roundabout, open-crowd.
enum class EpisodeSet { kControlled, kSocialGym };
std::string_view EpisodeSetName(EpisodeSet set);
std::optional<EpisodeSet> ParseEpisodeSet(std::string_view name);
const std::vector<LayoutType>& EpisodeSetLayouts(EpisodeSet set);

// Train and test draw from disjoint seed streams.
enum class EpisodeSplit { kTrain, kTest };
std::string_view EpisodeSplitName(EpisodeSplit split);
std::optional<EpisodeSplit> ParseEpisodeSplit(std::string_view name);
int DefaultEpisodeCount(EpisodeSplit split);  // 8192 train, 1024 test

struct EpisodeGeneratorConfig {
  EpisodeSet set = EpisodeSet::kControlled;
  EpisodeSplit split = EpisodeSplit::kTrain;
  uint64_t seed = 0;
  int min_robots = 3;  // N_r drawn uniformly from [min_robots, max_robots] per episode
  int max_robots = 3;
  int entities = 50;  // N_e requested; fewer where the layout's density cap binds
  std::array<double, 3> role_mix = {0.7, 0.2, 0.1};  // PHA, HNAA, SSAA (normalised)
  int steps = 20;       // recorded points at 0.4 s (T_obs + T_pred = 20)
  double sim_dt = 0.1;  // internal integration step (s); must divide 0.4 s
  // At most this many entities per square metre of free floor (the 20 m x 3 m hallway holds
  // 36 entities at 0.6, a dense but moving crowd).
  double max_density = 0.6;
  // Positions (starts, waypoints, goals and recorded points) are rounded to this grid (m), which
  // keeps the files small; 0.1 mm is far below every metric threshold. 0 keeps full precision.
  double position_resolution = 1e-4;
  double spawn_gap = 0.3;        // free space around robots at t = 0 (m), the sim d_safe
  double entity_gap = 0.1;       // free space between two entities at t = 0 (m)
  double robot_speed_min = 0.9;  // robots' cruise speed drawn from this range (m/s)
  double robot_speed_max = 1.3;
  // Robots rotate the interaction forces they feel by this angle (rad, counter-clockwise), so
  // that head-on encounters resolve by passing on the right instead of stalling face to face.
  double pass_right_bias = 0.3;
  SocialForceParams forces;
  UnicycleExpertParams expert;
};

// The scenario as one line of compact JSON (the JSON-lines episode files): the same document as
// ScenarioToJson, so ParseScenario reads it back to the identical Scenario.
std::string EpisodeJsonLine(const Scenario& scenario);

// Throws std::invalid_argument naming the field when the configuration cannot be used.
void ValidateEpisodeGeneratorConfig(const EpisodeGeneratorConfig& config);

class EpisodeGenerator {
 public:
  explicit EpisodeGenerator(EpisodeGeneratorConfig config);

  // Episode `index` of the configured set and split: deterministic in (seed, split, index),
  // independent of every other episode. Layouts cycle through the set (index mod 5).
  Scenario Generate(uint64_t index) const;
  LayoutType LayoutOf(uint64_t index) const;
  // The 64-bit seed of episode `index` (stored as Scenario::seed).
  uint64_t EpisodeSeed(uint64_t index) const;

  const EpisodeGeneratorConfig& config() const { return config_; }

 private:
  EpisodeGeneratorConfig config_;
  std::vector<Layout> layouts_;    // one per layout of the set
  std::vector<double> free_area_;  // walkable area of each (m^2)
};

}  // namespace sage
