// Reader of the SDD CSVs (`frame,track_id,x,y,label`, pixels, 30 fps frame
// indices) under one of two protocols: `raw` (2.5 fps, frames multiples of 12)
// or `multiclass` (3 fps, resampled).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sage_core/data/agent_track.h"
#include "sage_core/data/sdd_box_sizes.h"
#include "sage_core/data/track_series.h"

namespace sage {

inline constexpr double kSddFramesPerStep = 12.0;        // 0.4 s at 30 fps
inline constexpr double kSddMulticlassFrameStep = 10.0;  // the 3 fps release
// Consecutive multiclass samples further apart than this are a gap (never
// interpolated across).
inline constexpr double kSddMulticlassMaxGap = 10.0;

enum class SddProtocol {
  kRaw,         // data/sdd/from_raw: the exact protocol (non-lost rows, 2.5 fps)
  kMulticlass,  // data/sdd/from_multiclass_sgcn: all videos, 3 fps resampled
                // to 2.5 fps
};
std::string_view SddProtocolName(SddProtocol protocol);  // "raw", "multiclass"
std::optional<SddProtocol> ParseSddProtocol(std::string_view name);
std::string_view SddProtocolFolder(SddProtocol protocol);  // "from_raw", "from_multiclass_sgcn"

struct SddRows {
  std::vector<TrackPoint> points;     // pixels, as in the file
  std::map<int, std::string> labels;  // per track id
};

// Checks the header, 5 columns per row, finite numbers, a known label and one
// label per track; throws DataError `<file>:<line>: <what>`.
SddRows ReadSddRows(const std::string& path);

// Which video a CSV holds, for the box-size lookup: "gates_video2.csv" ->
// ("gates", 2).
struct SddVideo {
  std::string scene;
  int video = 0;
};
// Throws DataError for a file name not of the form <scene>_video<N>.csv.
SddVideo SddVideoOfFile(const std::string& path);

// The file as a recording in SAGE units (pixels / 50) on the 12-frame grid,
// roles from labels, geometry from `boxes` (or label medians). Raw: frames must
// be multiples of 12. Multiclass: frames must be multiples of 10 and are
// resampled (ResampleSeries, max gap 10 frames).
Recording LoadSddRecording(const std::string& path, const std::string& source, SddProtocol protocol,
                           const SddBoxSizes& boxes);

}  // namespace sage
