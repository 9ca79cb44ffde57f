#include "sage_core/data/robot_groups.h"

#include <algorithm>
#include <numeric>
#include <set>

namespace sage {

std::vector<std::vector<int>> ChooseRobotGroups(const std::vector<Eigen::Vector2d>& positions,
                                                int group_size) {
  std::vector<std::vector<int>> groups;
  const int n = static_cast<int>(positions.size());
  if (group_size < 1 || n < group_size) return groups;
  std::set<std::vector<int>> seen;
  std::vector<int> order(n);
  for (int seed = 0; seed < n; ++seed) {
    std::iota(order.begin(), order.end(), 0);
    // The seed is at distance 0 and wins ties with any coincident agent by
    // coming first.
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      if (a == seed || b == seed) return a == seed && b != seed;
      const double da = (positions[a] - positions[seed]).squaredNorm();
      const double db = (positions[b] - positions[seed]).squaredNorm();
      return da < db;
    });
    std::vector<int> group(order.begin(), order.begin() + group_size);
    std::sort(group.begin(), group.end());
    if (seen.insert(group).second) groups.push_back(std::move(group));
  }
  return groups;
}

}  // namespace sage
