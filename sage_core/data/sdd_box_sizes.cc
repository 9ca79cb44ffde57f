#include "sage_core/data/sdd_box_sizes.h"

#include <algorithm>
#include <vector>

#include "sage_core/data/data_error.h"
#include "sage_core/data/sdd_labels.h"
#include "sage_core/data/text_table.h"

namespace sage {

Eigen::Vector2d GeometryFromBoxPx(const Eigen::Vector2d& wh) {
  return Eigen::Vector2d(std::max(wh.x(), wh.y()), std::min(wh.x(), wh.y())) / kSddPixelsPerUnit;
}

SddBoxSizes SddBoxSizes::Load(const std::string& path) {
  TextTable table(path, TextTable::Separator::kComma);
  if (!table.Next()) throw DataError(path + ": empty file, expected a header row");
  const std::vector<std::size_t> col =
      table.HeaderColumns({"scene", "video", "track_id", "median_w_px", "median_h_px"});
  const std::size_t header_fields = table.size();
  SddBoxSizes boxes;
  while (table.Next()) {
    table.ExpectFields(header_fields);
    const std::string scene(table.Field(col[0]));
    const int video = table.Int(col[1], "video");
    const int track = table.Int(col[2], "track_id");
    const Eigen::Vector2d wh(table.Number(col[3], "median_w_px"),
                             table.Number(col[4], "median_h_px"));
    if (wh.x() <= 0.0 || wh.y() <= 0.0) table.Fail("box size must be positive");
    if (!boxes.sizes_.emplace(std::make_tuple(scene, video, track), wh).second) {
      table.Fail("duplicate track " + scene + "/" + std::to_string(video) + "/" +
                 std::to_string(track));
    }
  }
  return boxes;
}

std::optional<Eigen::Vector2d> SddBoxSizes::FindPx(const std::string& scene, int video,
                                                   int track_id) const {
  const auto it = sizes_.find(std::make_tuple(scene, video, track_id));
  if (it == sizes_.end()) return std::nullopt;
  return it->second;
}

Eigen::Vector2d SddTrackGeometry(const SddBoxSizes& boxes, const std::string& scene, int video,
                                 int track_id, std::string_view label) {
  if (const auto own = boxes.FindPx(scene, video, track_id)) return GeometryFromBoxPx(*own);
  const auto median = SddLabelMedianBoxPx(label);
  if (!median) throw DataError("unknown SDD label '" + std::string(label) + "'");
  return GeometryFromBoxPx(*median);
}

}  // namespace sage
