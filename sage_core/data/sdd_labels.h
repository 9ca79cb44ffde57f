// SDD agent classes: the six labels, their SAGE roles (SPEC section 2:
// Pedestrian -> PHA, Biker/Skater/Cart -> HNAA, Car/Bus -> SSAA) and their
// median box sizes (data/README.md 2.4).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string_view>

#include "world/roles.h"

namespace sage {

inline constexpr std::array<std::string_view, 6> kSddLabels = {"Pedestrian", "Biker", "Skater",
                                                               "Cart",       "Car",   "Bus"};

// nullopt for anything but the six labels (exact spelling, as written in the
// CSVs).
std::optional<Role> RoleOfSddLabel(std::string_view label);

// Median box width and height over the from_raw tracks of the label, in pixels
// (README 2.4); nullopt for an unknown label.
std::optional<Eigen::Vector2d> SddLabelMedianBoxPx(std::string_view label);

}  // namespace sage
