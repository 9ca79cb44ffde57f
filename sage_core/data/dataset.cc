#include "sage_core/data/dataset.h"

#include <algorithm>
#include <filesystem>

#include "sage_core/data/data_error.h"
#include "sage_core/data/eth_ucy_reader.h"
#include "sage_core/data/pseudo_roles.h"
#include "sage_core/data/sdd_box_sizes.h"
#include "sage_core/data/sdd_index.h"
#include "sage_core/data/sdd_reader.h"

namespace sage {
namespace {

namespace fs = std::filesystem;

const char* kSddIndex = "sdd/index.csv";
const char* kSddBoxSizes = "sdd/from_raw/track_box_sizes.csv";

std::string Join(const std::string& root, const std::string& relative) {
  return (fs::path(root) / relative).string();
}

std::string_view IndexSourceOf(SddProtocol protocol) {
  return protocol == SddProtocol::kRaw ? "raw" : "multiclass_sgcn";
}

}  // namespace

DatasetFiles ListDatasetFiles(const DatasetSpec& spec, const std::string& data_root) {
  ValidateSpec(spec);
  DatasetFiles files;
  if (spec.family == DatasetFamily::kEthUcy) {
    const std::string folder = "eth_ucy/" + spec.scene + "/" + spec.split;
    const fs::path dir = fs::path(data_root) / folder;
    std::error_code error;
    if (!fs::is_directory(dir, error)) {
      throw DataError(dir.string() + ": no such directory (ETH/UCY scene '" + spec.scene + "')");
    }
    for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
      if (entry.is_regular_file() && entry.path().extension() == ".txt") {
        files.recordings.push_back(folder + "/" + entry.path().filename().string());
      }
    }
    if (files.recordings.empty()) throw DataError(dir.string() + ": no .txt files");
    std::sort(files.recordings.begin(), files.recordings.end());
    return files;
  }

  const std::string index_path = Join(data_root, kSddIndex);
  const std::string folder(SddProtocolFolder(spec.protocol));
  for (const SddIndexEntry& entry : ReadSddIndex(index_path)) {
    if (entry.source != IndexSourceOf(spec.protocol) || entry.split != spec.split) continue;
    if (entry.file.rfind(folder + "/", 0) != 0) {
      throw DataError(index_path + ": file " + entry.file + " of source " + entry.source +
                      " is not under " + folder + "/");
    }
    files.recordings.push_back("sdd/" + entry.file);
  }
  if (files.recordings.empty()) {
    throw DataError(index_path + ": no " + std::string(IndexSourceOf(spec.protocol)) +
                    " files in split " + spec.split);
  }
  std::sort(files.recordings.begin(), files.recordings.end());
  files.auxiliary = {kSddIndex, kSddBoxSizes};
  return files;
}

std::vector<Recording> LoadRecordings(const DatasetSpec& spec, const std::string& data_root) {
  const DatasetFiles files = ListDatasetFiles(spec, data_root);
  std::vector<Recording> recordings;
  if (spec.family == DatasetFamily::kEthUcy) {
    for (const std::string& file : files.recordings) {
      recordings.push_back(LoadEthUcyRecording(Join(data_root, file), file));
      AssignPseudoRoles(recordings.back(), spec.roles);
    }
    return recordings;
  }
  const SddBoxSizes boxes = SddBoxSizes::Load(Join(data_root, kSddBoxSizes));
  for (const std::string& file : files.recordings) {
    recordings.push_back(LoadSddRecording(Join(data_root, file), file, spec.protocol, boxes));
  }
  return recordings;
}

std::string GeometryFallbackWarning(const std::vector<Recording>& recordings) {
  size_t tracks = 0, fallbacks = 0, files = 0;
  for (const Recording& recording : recordings) {
    tracks += recording.tracks.size();
    fallbacks += static_cast<size_t>(recording.geometry_fallbacks);
    files += recording.geometry_fallbacks > 0 ? 1 : 0;
  }
  if (fallbacks == 0) return "";
  return "warning: " + std::to_string(fallbacks) + " of " + std::to_string(tracks) +
         " SDD tracks (in " + std::to_string(files) + " of " + std::to_string(recordings.size()) +
         " files) are not in " + kSddBoxSizes + ": they get their label's median box";
}

std::vector<SceneWindow> BuildDataset(const DatasetSpec& spec, const std::string& data_root,
                                      std::ostream* warnings) {
  const WindowOptions options = WindowOptionsFor(spec);
  std::vector<SceneWindow> windows;
  const std::vector<Recording> recordings = LoadRecordings(spec, data_root);
  if (const std::string warning = GeometryFallbackWarning(recordings);
      !warning.empty() && warnings != nullptr) {
    *warnings << warning << std::endl;
  }
  for (const Recording& recording : recordings) {
    std::vector<SceneWindow> part = BuildWindows(recording, options);
    windows.insert(windows.end(), std::make_move_iterator(part.begin()),
                   std::make_move_iterator(part.end()));
  }
  return windows;
}

}  // namespace sage
