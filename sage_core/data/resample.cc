#include "sage_core/data/resample.h"

#include <cmath>
#include <cstddef>

namespace sage {

TrackSeries ResampleSeries(const TrackSeries& series, double target_step, double max_gap) {
  TrackSeries out;
  out.id = series.id;
  const std::size_t n = series.frames.size();
  std::size_t run_begin = 0;
  while (run_begin < n) {
    std::size_t run_end = run_begin;  // inclusive
    while (run_end + 1 < n && series.frames[run_end + 1] - series.frames[run_end] <= max_gap) {
      ++run_end;
    }
    const double first = series.frames[run_begin];
    const double last = series.frames[run_end];
    std::size_t j = run_begin;  // segment [j, j + 1] holds the grid frame
    for (double k = std::ceil(first / target_step); k * target_step <= last; k += 1.0) {
      const double frame = k * target_step;
      while (j < run_end && series.frames[j + 1] <= frame) ++j;
      Eigen::Vector2d position;
      if (series.frames[j] == frame || j == run_end) {
        position = series.positions[j];
      } else {
        const double t = (frame - series.frames[j]) / (series.frames[j + 1] - series.frames[j]);
        position = series.positions[j] + t * (series.positions[j + 1] - series.positions[j]);
      }
      out.frames.push_back(frame);
      out.positions.push_back(position);
      out.lines.push_back(0);
    }
    run_begin = run_end + 1;
  }
  return out;
}

}  // namespace sage
