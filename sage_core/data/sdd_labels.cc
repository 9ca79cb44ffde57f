#include "sage_core/data/sdd_labels.h"

namespace sage {
namespace {

struct LabelInfo {
  std::string_view label;
  Role role;
  double median_w_px;
  double median_h_px;
};

constexpr std::array<LabelInfo, 6> kLabelInfo = {{
    {"Pedestrian", Role::kPha, 36.0, 57.5},
    {"Biker", Role::kHnaa, 47.0, 74.0},
    {"Skater", Role::kHnaa, 44.0, 64.0},
    {"Cart", Role::kHnaa, 44.0, 75.0},
    {"Car", Role::kSsaa, 59.0, 112.0},
    {"Bus", Role::kSsaa, 134.0, 99.0},
}};

const LabelInfo* Find(std::string_view label) {
  for (const LabelInfo& info : kLabelInfo) {
    if (info.label == label) return &info;
  }
  return nullptr;
}

}  // namespace

std::optional<Role> RoleOfSddLabel(std::string_view label) {
  const LabelInfo* info = Find(label);
  if (info == nullptr) return std::nullopt;
  return info->role;
}

std::optional<Eigen::Vector2d> SddLabelMedianBoxPx(std::string_view label) {
  const LabelInfo* info = Find(label);
  if (info == nullptr) return std::nullopt;
  return Eigen::Vector2d(info->median_w_px, info->median_h_px);
}

}  // namespace sage
