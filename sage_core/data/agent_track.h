// The recorded agents of one file on the common 0.4 s step grid: per agent its
// positions by step index (with gaps), its role and its footprint. Everything
// downstream of the loaders reads this.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "world/roles.h"

namespace sage {

struct AgentTrack {
  int id = 0;
  std::string label;         // SDD label ("Biker", ...); empty for ETH/UCY
  std::optional<Role> role;  // unset: assigned per window from the observed history speed
  Eigen::Vector2d geometry = Eigen::Vector2d::Zero();  // (length, width); zero = point agent
  int first_step = 0;                                  // step index of positions[0]
  std::vector<Eigen::Vector2d> positions;  // steps first_step .. last_step(); gaps hold zeros
  std::vector<bool> present;               // whether the step was recorded
  std::vector<int> run_length;             // recorded steps in a row ending at each step

  int last_step() const { return first_step + static_cast<int>(positions.size()) - 1; }
  bool Has(int step) const;
  const Eigen::Vector2d& At(int step) const;  // only where Has(step)
  // How many consecutive steps up to and including `step` are recorded (0 if
  // not recorded).
  int RunEndingAt(int step) const;
  std::size_t NumSamples() const;
};

// Builds a track from samples at strictly increasing step indices.
AgentTrack MakeAgentTrack(int id, const std::vector<int>& steps,
                          const std::vector<Eigen::Vector2d>& positions);

struct Recording {
  std::string source;              // path relative to the data root, e.g.
                                   // "eth_ucy/eth/test/biwi_eth.txt"
  double frames_per_step = 10.0;   // source frames per 0.4 s step (10 ETH/UCY, 12 SDD)
  std::vector<AgentTrack> tracks;  // sorted by id
  // Tracks whose footprint is not their own but a fallback (SDD tracks missing from the box-size
  // file get their label's median box), for the readers' one warning with counts.
  int geometry_fallbacks = 0;

  int FirstStep() const;  // smallest recorded step (0 for an empty recording)
  int LastStep() const;
  std::size_t NumSamples() const;
};

}  // namespace sage
