// A metric as a numerator and a denominator, so that scenes are pooled exactly (fractions over
// pair-times, per-agent means over agents, per-scene values over scenes) rather than averaged.
#pragma once

#include <limits>

namespace sage {

struct Pooled {
  double sum = 0.0;    // numerator: sum of the pooled values (or of the 0/1 events)
  double count = 0.0;  // denominator: how many values (pair-times, agents, scenes, ...)

  void Add(double value, double n = 1.0) {
    sum += value;
    count += n;
  }
  void Merge(const Pooled& other) { Add(other.sum, other.count); }
  bool defined() const { return count > 0.0; }
  // sum / count; NaN when nothing was pooled (the metric is undefined, e.g. no robot pairs).
  double Value() const {
    return count > 0.0 ? sum / count : std::numeric_limits<double>::quiet_NaN();
  }
};

}  // namespace sage
