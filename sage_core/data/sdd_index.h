// data/sdd/index.csv: one row per SDD CSV with its scene, video, protocol
// folder and the video's split in the Multiclass-SGCN release, which is the
// split used for both protocols here.
#pragma once

#include <string>
#include <vector>

namespace sage {

struct SddIndexEntry {
  std::string file;  // relative to data/sdd, e.g. "from_raw/gates_video2.csv"
  std::string scene;
  int video = 0;
  std::string source;  // "raw" or "multiclass_sgcn"
  std::string split;   // "train", "val" or "test"
};

// Columns by header name (file, scene, video, source, multiclass_sgcn_split).
// Throws DataError.
std::vector<SddIndexEntry> ReadSddIndex(const std::string& path);

}  // namespace sage
