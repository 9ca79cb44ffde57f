// Wall-clock accounting of an episode's plans: every call's latency, its split into encoder,
// denoiser and guidance, and the plans that missed the replanning deadline.
#pragma once

#include <vector>

#include "harness/episode_types.h"
#include "sage_core/plan.h"

namespace sage {

class PlannerLatency {
 public:
  explicit PlannerLatency(double deadline_seconds) : deadline_ms_(1e3 * deadline_seconds) {}

  // One plan: its measured wall time and the planner's own split.
  void Add(double ms, const PlanTiming& split);
  size_t calls() const { return latencies_ms_.size(); }
  // Mean, median, p95 and maximum, deadline misses and the mean split; zeros before any call.
  PlannerStats Stats() const;

 private:
  double deadline_ms_;
  std::vector<double> latencies_ms_;
  PlanTiming split_sum_;  // total_ms sums the measured times
  int deadline_misses_ = 0;
};

}  // namespace sage
