// SDD agent footprints from data/sdd/from_raw/track_box_sizes.csv (median image
// box per track) with the per-label medians as fallback, converted to SAGE
// units (pixels / 50).
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>

namespace sage {

inline constexpr double kSddPixelsPerUnit = 50.0;  // SPEC section 2: SDD pixels / 50

// (length, width) in SAGE units of an axis-aligned box of (w, h) pixels: (max,
// min) / 50. The boxes are not oriented, so the longer side is taken as the
// length.
Eigen::Vector2d GeometryFromBoxPx(const Eigen::Vector2d& width_height_px);

class SddBoxSizes {
 public:
  SddBoxSizes() = default;
  // Columns by header name: scene, video, track_id, median_w_px, median_h_px.
  // Throws DataError.
  static SddBoxSizes Load(const std::string& path);

  // Median (w, h) in pixels of a track, if the file lists it.
  std::optional<Eigen::Vector2d> FindPx(const std::string& scene, int video, int track_id) const;
  std::size_t size() const { return sizes_.size(); }

 private:
  std::map<std::tuple<std::string, int, int>, Eigen::Vector2d> sizes_;
};

// Geometry of one SDD track: its own median box when listed, else its label's
// median box. Throws DataError for an unknown label.
Eigen::Vector2d SddTrackGeometry(const SddBoxSizes& boxes, const std::string& scene, int video,
                                 int track_id, std::string_view label);

}  // namespace sage
