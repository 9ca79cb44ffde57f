#include "sage_core/data/pseudo_roles.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sage {

std::string_view PseudoRoleStrategyName(PseudoRoleStrategy strategy) {
  switch (strategy) {
    case PseudoRoleStrategy::kSpeedThreshold:
      return "speed_threshold";
    case PseudoRoleStrategy::kSpeedQuantile:
      return "speed_quantile";
    case PseudoRoleStrategy::kAllPha:
      return "all_pha";
  }
  return "speed_threshold";
}

std::optional<PseudoRoleStrategy> ParsePseudoRoleStrategy(std::string_view name) {
  for (PseudoRoleStrategy s : {PseudoRoleStrategy::kSpeedThreshold,
                               PseudoRoleStrategy::kSpeedQuantile, PseudoRoleStrategy::kAllPha}) {
    if (PseudoRoleStrategyName(s) == name) return s;
  }
  return std::nullopt;
}

Role RoleFromMeanSpeed(double mean_speed, const SpeedThresholds& thresholds) {
  if (mean_speed < thresholds.hnaa_from) return Role::kPha;
  if (mean_speed <= thresholds.ssaa_above) return Role::kHnaa;
  return Role::kSsaa;
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("Percentile of no values");
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[above] - values[below]);
}

std::vector<Role> RolesFromSpeedQuantiles(const std::vector<std::optional<double>>& speeds,
                                          const SpeedQuantiles& quantiles) {
  std::vector<double> known;
  for (const auto& s : speeds) {
    if (s) known.push_back(*s);
  }
  std::vector<Role> roles(speeds.size(), Role::kPha);
  if (known.empty()) return roles;
  const double hnaa_cut = Percentile(known, quantiles.hnaa_above);
  const double ssaa_cut = Percentile(known, quantiles.ssaa_above);
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    if (!speeds[i]) continue;
    if (*speeds[i] > ssaa_cut) {
      roles[i] = Role::kSsaa;
    } else if (*speeds[i] > hnaa_cut) {
      roles[i] = Role::kHnaa;
    }
  }
  return roles;
}

double MeanObservedSpeed(const History& history, const HistoryMask& valid, double dt) {
  double sum = 0.0;
  int pairs = 0;
  for (int k = 1; k < kObsSteps; ++k) {
    if (valid[k] && valid[k - 1]) {
      sum += (history[k] - history[k - 1]).norm() / dt;
      ++pairs;
    }
  }
  return pairs > 0 ? sum / pairs : 0.0;
}

std::optional<double> MeanTrackSpeed(const AgentTrack& track, double dt) {
  double sum = 0.0;
  int pairs = 0;
  for (std::size_t k = 1; k < track.present.size(); ++k) {
    if (track.present[k] && track.present[k - 1]) {
      sum += (track.positions[k] - track.positions[k - 1]).norm() / dt;
      ++pairs;
    }
  }
  if (pairs == 0) return std::nullopt;
  return sum / pairs;
}

void AssignPseudoRoles(Recording& recording, PseudoRoleStrategy strategy,
                       const SpeedQuantiles& quantiles) {
  switch (strategy) {
    case PseudoRoleStrategy::kSpeedThreshold:
      for (AgentTrack& t : recording.tracks) t.role.reset();
      return;
    case PseudoRoleStrategy::kAllPha:
      for (AgentTrack& t : recording.tracks) t.role = Role::kPha;
      return;
    case PseudoRoleStrategy::kSpeedQuantile: {
      std::vector<std::optional<double>> speeds;
      for (const AgentTrack& t : recording.tracks) speeds.push_back(MeanTrackSpeed(t));
      const std::vector<Role> roles = RolesFromSpeedQuantiles(speeds, quantiles);
      for (std::size_t i = 0; i < roles.size(); ++i) recording.tracks[i].role = roles[i];
      return;
    }
  }
}

}  // namespace sage
