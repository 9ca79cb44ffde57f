// Reader of the preprocessed ETH/UCY files (Trajectron++ / Social-GAN release):
// whitespace- separated `frame ped_id x y`, metres, frame ids in steps of 10 (=
// 0.4 s), no header.
#pragma once

#include <string>
#include <vector>

#include "sage_core/data/agent_track.h"
#include "sage_core/data/track_series.h"

namespace sage {

inline constexpr double kEthUcyFramesPerStep = 10.0;

// Every row of the file; every column is parsed as a number ("780" and "780.0"
// alike), ids must be integral. Throws DataError `<file>:<line>: <what>` for a
// malformed row.
std::vector<TrackPoint> ReadEthUcyRows(const std::string& path);

// The file as a recording: point agents (geometry zero), no roles (pseudo-roles
// come later), frames on the 10-frame grid. `source` is the name recorded in
// the windows.
Recording LoadEthUcyRecording(const std::string& path, const std::string& source);

}  // namespace sage
