#include "sage_core/data/track_series.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/number_format.h"
#include "sage_core/data/data_error.h"

namespace sage {
namespace {}  // namespace

std::vector<TrackSeries> GroupByTrack(const std::string& file, std::vector<TrackPoint> points) {
  std::stable_sort(points.begin(), points.end(), [](const TrackPoint& a, const TrackPoint& b) {
    if (a.track_id != b.track_id) return a.track_id < b.track_id;
    if (a.frame != b.frame) return a.frame < b.frame;
    return a.line < b.line;
  });
  std::vector<TrackSeries> series;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const TrackPoint& p = points[i];
    if (series.empty() || series.back().id != p.track_id) {
      series.emplace_back();
      series.back().id = p.track_id;
    } else if (series.back().frames.back() == p.frame) {
      ThrowRowError(file, p.line,
                    "duplicate row for frame " + FormatNumber(p.frame) + " and id " +
                        std::to_string(p.track_id) + " (first at line " +
                        std::to_string(series.back().lines.back()) + ")");
    }
    series.back().frames.push_back(p.frame);
    series.back().positions.push_back(p.position);
    series.back().lines.push_back(p.line);
  }
  return series;
}

AgentTrack SeriesToTrack(const std::string& file, const TrackSeries& series,
                         double frames_per_step) {
  std::vector<int> steps;
  steps.reserve(series.frames.size());
  for (std::size_t i = 0; i < series.frames.size(); ++i) {
    const double step = series.frames[i] / frames_per_step;
    const double rounded = std::round(step);
    if (std::fabs(step - rounded) > 1e-9) {
      ThrowRowError(file, i < series.lines.size() ? series.lines[i] : 0,
                    "frame " + FormatNumber(series.frames[i]) + " is not a multiple of " +
                        FormatNumber(frames_per_step));
    }
    steps.push_back(static_cast<int>(rounded));
  }
  return MakeAgentTrack(series.id, steps, series.positions);
}

}  // namespace sage
