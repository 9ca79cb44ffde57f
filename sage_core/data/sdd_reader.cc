#include "sage_core/data/sdd_reader.h"

#include <cmath>
#include <filesystem>
#include <regex>

#include "sage_core/data/data_error.h"
#include "sage_core/data/resample.h"
#include "sage_core/data/sdd_labels.h"
#include "sage_core/data/text_table.h"

namespace sage {

std::string_view SddProtocolName(SddProtocol protocol) {
  return protocol == SddProtocol::kRaw ? "raw" : "multiclass";
}

std::optional<SddProtocol> ParseSddProtocol(std::string_view name) {
  if (name == "raw") return SddProtocol::kRaw;
  if (name == "multiclass") return SddProtocol::kMulticlass;
  return std::nullopt;
}

std::string_view SddProtocolFolder(SddProtocol protocol) {
  return protocol == SddProtocol::kRaw ? "from_raw" : "from_multiclass_sgcn";
}

SddRows ReadSddRows(const std::string& path) {
  TextTable table(path, TextTable::Separator::kComma);
  if (!table.Next())
    throw DataError(path + ": empty file, expected the header frame,track_id,x,y,label");
  const std::vector<std::string_view> header = {"frame", "track_id", "x", "y", "label"};
  bool header_ok = table.size() == header.size();
  for (std::size_t i = 0; header_ok && i < header.size(); ++i) {
    header_ok = table.Field(i) == header[i];
  }
  if (!header_ok) table.Fail("header is not frame,track_id,x,y,label");

  SddRows rows;
  std::map<int, std::size_t> label_line;
  while (table.Next()) {
    table.ExpectFields(5);
    TrackPoint p;
    p.frame = table.Number(0, "frame");
    p.track_id = table.Int(1, "track_id");
    p.position = Eigen::Vector2d(table.Number(2, "x"), table.Number(3, "y"));
    p.line = table.line();
    const std::string label(table.Field(4));
    if (!RoleOfSddLabel(label)) table.Fail("unknown label '" + label + "'");
    const auto [it, inserted] = rows.labels.emplace(p.track_id, label);
    if (inserted) {
      label_line[p.track_id] = p.line;
    } else if (it->second != label) {
      table.Fail("track " + std::to_string(p.track_id) + " changes label from '" + it->second +
                 "' (line " + std::to_string(label_line[p.track_id]) + ") to '" + label + "'");
    }
    rows.points.push_back(p);
  }
  return rows;
}

SddVideo SddVideoOfFile(const std::string& path) {
  static const std::regex kPattern("(.+)_video([0-9]+)\\.csv");
  const std::string name = std::filesystem::path(path).filename().string();
  std::smatch match;
  if (!std::regex_match(name, match, kPattern)) {
    throw DataError(path + ": SDD file name is not <scene>_video<N>.csv");
  }
  return SddVideo{match[1].str(), std::stoi(match[2].str())};
}

Recording LoadSddRecording(const std::string& path, const std::string& source, SddProtocol protocol,
                           const SddBoxSizes& boxes) {
  const SddVideo video = SddVideoOfFile(path);
  const SddRows rows = ReadSddRows(path);
  Recording recording;
  recording.source = source;
  recording.frames_per_step = kSddFramesPerStep;
  for (TrackSeries series : GroupByTrack(path, rows.points)) {
    if (protocol == SddProtocol::kMulticlass) {
      for (std::size_t i = 0; i < series.frames.size(); ++i) {
        const double f = series.frames[i] / kSddMulticlassFrameStep;
        if (f != std::floor(f)) {
          ThrowRowError(path, series.lines[i], "frame is not a multiple of 10 (3 fps release)");
        }
      }
      series = ResampleSeries(series, kSddFramesPerStep, kSddMulticlassMaxGap);
      if (series.frames.empty()) continue;  // too short to reach a 12-frame grid point
    }
    for (Eigen::Vector2d& p : series.positions) p /= kSddPixelsPerUnit;
    AgentTrack track = SeriesToTrack(path, series, kSddFramesPerStep);
    track.label = rows.labels.at(series.id);
    track.role = RoleOfSddLabel(track.label);
    track.geometry = SddTrackGeometry(boxes, video.scene, video.video, series.id, track.label);
    if (!boxes.FindPx(video.scene, video.video, series.id)) ++recording.geometry_fallbacks;
    recording.tracks.push_back(std::move(track));
  }
  return recording;
}

}  // namespace sage
