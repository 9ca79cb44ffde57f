#include "harness/planner_latency.h"

#include <algorithm>

namespace sage {

void PlannerLatency::Add(double ms, const PlanTiming& split) {
  latencies_ms_.push_back(ms);
  if (ms > deadline_ms_) ++deadline_misses_;
  split_sum_.encoder_ms += split.encoder_ms;
  split_sum_.denoiser_ms += split.denoiser_ms;
  split_sum_.guidance_ms += split.guidance_ms;
  split_sum_.total_ms += ms;
}

PlannerStats PlannerLatency::Stats() const {
  PlannerStats ps;
  ps.calls = static_cast<int>(latencies_ms_.size());
  if (ps.calls == 0) return ps;
  std::vector<double> sorted = latencies_ms_;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0.0;
  for (double x : sorted) sum += x;
  ps.mean_ms = sum / ps.calls;
  ps.p50_ms = sorted[sorted.size() / 2];
  ps.p95_ms = sorted[std::min(sorted.size() - 1, static_cast<size_t>(0.95 * sorted.size()))];
  ps.max_ms = sorted.back();
  ps.deadline_misses = deadline_misses_;
  ps.mean_split.encoder_ms = split_sum_.encoder_ms / ps.calls;
  ps.mean_split.denoiser_ms = split_sum_.denoiser_ms / ps.calls;
  ps.mean_split.guidance_ms = split_sum_.guidance_ms / ps.calls;
  ps.mean_split.total_ms = split_sum_.total_ms / ps.calls;
  return ps;
}

}  // namespace sage
