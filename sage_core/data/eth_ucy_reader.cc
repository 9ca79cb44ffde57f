#include "sage_core/data/eth_ucy_reader.h"

#include "sage_core/data/text_table.h"

namespace sage {

std::vector<TrackPoint> ReadEthUcyRows(const std::string& path) {
  TextTable table(path, TextTable::Separator::kWhitespace);
  std::vector<TrackPoint> rows;
  while (table.Next()) {
    table.ExpectFields(4);
    TrackPoint p;
    p.frame = table.Number(0, "frame_id");
    p.track_id = table.Int(1, "ped_id");
    p.position = Eigen::Vector2d(table.Number(2, "x"), table.Number(3, "y"));
    p.line = table.line();
    rows.push_back(p);
  }
  return rows;
}

Recording LoadEthUcyRecording(const std::string& path, const std::string& source) {
  Recording recording;
  recording.source = source;
  recording.frames_per_step = kEthUcyFramesPerStep;
  for (const TrackSeries& series : GroupByTrack(path, ReadEthUcyRows(path))) {
    recording.tracks.push_back(SeriesToTrack(path, series, kEthUcyFramesPerStep));
  }
  return recording;
}

}  // namespace sage
