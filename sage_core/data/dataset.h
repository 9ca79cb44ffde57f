// Assembles a dataset from the files under the data root: lists the source
// files of a spec, loads them as recordings (roles, geometry, resampling) and
// cuts them into SceneWindows.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "sage_core/data/agent_track.h"
#include "sage_core/data/dataset_spec.h"
#include "sage_core/data/window.h"

namespace sage {

struct DatasetFiles {
  std::vector<std::string> recordings;  // relative to the data root, sorted
  std::vector<std::string> auxiliary;   // other files the windows depend on (SDD index, boxes)
};

// ETH/UCY: every *.txt in eth_ucy/<scene>/<split>/. SDD: the rows of
// sdd/index.csv with the protocol's source and the split, plus sdd/index.csv
// and sdd/from_raw/track_box_sizes.csv. Throws DataError naming a missing
// folder or file.
DatasetFiles ListDatasetFiles(const DatasetSpec& spec, const std::string& data_root);

// Each recording file loaded (and given pseudo-roles for ETH/UCY), in
// ListDatasetFiles order.
std::vector<Recording> LoadRecordings(const DatasetSpec& spec, const std::string& data_root);

// All windows of the spec, recording after recording (BuildWindows order within
// each). When SDD tracks are missing from the box-size file, one line to `warnings` (if given)
// counts them: they get their label's median box.
std::vector<SceneWindow> BuildDataset(const DatasetSpec& spec, const std::string& data_root,
                                      std::ostream* warnings = nullptr);

// "warning: N of M SDD tracks (in K of F files) are not in <box file>: ..." for the recordings
// with geometry fallbacks; empty when there are none.
std::string GeometryFallbackWarning(const std::vector<Recording>& recordings);

}  // namespace sage
