// Which recorded agents act as the robots of a multi-robot proxy window:
// deterministic groups of N_r agents that are close together at t = 0.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace sage {

// `positions` are the candidates' positions at t = 0, in ascending track-id
// order. Every candidate in turn seeds a group: itself and its group_size - 1
// nearest other candidates (ties by lower index). A group equal as a set to an
// earlier one is skipped. Each group is returned as ascending indices, in the
// order of their seeds. Nothing if there are fewer than group_size candidates
// (or group_size < 1).
std::vector<std::vector<int>> ChooseRobotGroups(const std::vector<Eigen::Vector2d>& positions,
                                                int group_size);

}  // namespace sage
