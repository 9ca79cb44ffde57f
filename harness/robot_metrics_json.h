// The one JSON form of a robot's episode metrics and of kinematic violation counts: summary.json
// and the embodied suite's cells both write it, so a metric has one name everywhere.
#pragma once

#include <nlohmann/json.hpp>

#include "harness/episode_metrics.h"

namespace sage {

// Raw values in the summary's nested schema ("contacts": {"entity", ...}, "tracking_error":
// {"mean", "max", "samples"}, ...); minima without any pair keep their 1e9 sentinel.
nlohmann::ordered_json RobotMetricsJson(const RobotMetrics& m);

nlohmann::ordered_json KinematicViolationsJson(const KinematicViolationCounts& c);

}  // namespace sage
