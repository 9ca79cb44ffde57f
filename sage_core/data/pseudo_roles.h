// Pseudo-roles for unlabelled (ETH/UCY) agents from their speed: a fixed speed
// threshold on the observed history (default), per-recording speed quantiles,
// or every agent a pedestrian.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "sage_core/data/agent_track.h"
#include "sage_core/observation.h"

namespace sage {

enum class PseudoRoleStrategy {
  kSpeedThreshold,  // per window: mean speed over the agent's observed 8-step
                    // history
  kSpeedQuantile,   // per recording: mean speed over the whole track against the
                    // quantiles
  kAllPha,          // every agent PHA
};
std::string_view PseudoRoleStrategyName(PseudoRoleStrategy strategy);
std::optional<PseudoRoleStrategy> ParsePseudoRoleStrategy(std::string_view name);

// speed_threshold: PHA below 2.0 m/s, HNAA from 2.0 to 4.0 m/s inclusive, SSAA
// above 4.0 m/s. Walking is ~1.3 m/s and running rarely passes 2 m/s over 2.8
// s; bikes/skaters ride at 2-4 m/s.
struct SpeedThresholds {
  double hnaa_from = 2.0;   // m/s
  double ssaa_above = 4.0;  // m/s
};
Role RoleFromMeanSpeed(double mean_speed, const SpeedThresholds& thresholds);

// speed_quantile: a track whose mean speed is strictly above the 90th
// percentile of its recording's track mean speeds is HNAA, strictly above the
// 98th percentile SSAA, else PHA.
struct SpeedQuantiles {
  double hnaa_above = 0.90;
  double ssaa_above = 0.98;
};

// The q-quantile (0 <= q <= 1) with linear interpolation between order
// statistics (numpy's default): sorted x, position q (n - 1). Throws
// std::invalid_argument when empty.
double Percentile(std::vector<double> values, double q);

// One role per speed; nullopt speeds (tracks with no two consecutive samples)
// are PHA and take no part in the percentiles.
std::vector<Role> RolesFromSpeedQuantiles(const std::vector<std::optional<double>>& speeds,
                                          const SpeedQuantiles& quantiles);

// Mean of |p_k - p_{k-1}| / dt over consecutive valid history steps; 0 if there
// is no such pair.
double MeanObservedSpeed(const History& history, const HistoryMask& valid, double dt = kStepDt);

// Mean step speed over the whole track (consecutive recorded steps only);
// nullopt if none.
std::optional<double> MeanTrackSpeed(const AgentTrack& track, double dt = kStepDt);

// speed_quantile and all_pha set every track's role; speed_threshold leaves
// roles unset, which makes the window builder apply RoleFromMeanSpeed to each
// observed history.
void AssignPseudoRoles(Recording& recording, PseudoRoleStrategy strategy,
                       const SpeedQuantiles& quantiles = {});

}  // namespace sage
