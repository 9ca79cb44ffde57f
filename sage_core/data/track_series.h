// Rows of a trajectory file grouped into per-agent time series (frame,
// position), before they are put on the 0.4 s step grid. Duplicate (frame, id)
// rows and off-grid frames are errors here.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "sage_core/data/agent_track.h"

namespace sage {

// One data row: source frame, agent id, position (dataset units), and its line
// in the file.
struct TrackPoint {
  double frame = 0.0;
  int track_id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  std::size_t line = 0;
};

struct TrackSeries {
  int id = 0;
  std::vector<double> frames;  // strictly increasing
  std::vector<Eigen::Vector2d> positions;
  std::vector<std::size_t> lines;  // source line of each sample (0 for resampled ones)
};

// Groups rows by agent id (ascending ids, frames ascending). A second row with
// the same (frame, id) throws DataError `<file>:<line>: duplicate row ...`.
std::vector<TrackSeries> GroupByTrack(const std::string& file, std::vector<TrackPoint> points);

// Puts a series on the step grid (step = frame / frames_per_step). A frame that
// is not a multiple of frames_per_step throws DataError `<file>:<line>: frame
// ... is not a multiple of ...`.
AgentTrack SeriesToTrack(const std::string& file, const TrackSeries& series,
                         double frames_per_step);

}  // namespace sage
