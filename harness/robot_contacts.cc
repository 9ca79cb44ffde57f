#include "harness/robot_contacts.h"

#include <algorithm>

namespace sage {

void RobotContacts::Collect(const mjData& data, const SceneIndex& index) {
  for (int i = 0; i < data.ncon; ++i) {
    const mjContact& c = data.contact[i];
    const GeomClass& a = index.geoms[c.geom1];
    const GeomClass& b = index.geoms[c.geom2];
    auto add = [&](const GeomClass& robot, const GeomClass& other) {
      if (robot.owner != GeomOwner::kRobot) return;
      if (other.owner != GeomOwner::kEntity && other.owner != GeomOwner::kRobot &&
          other.owner != GeomOwner::kWall) {
        return;
      }
      if (other.owner == GeomOwner::kRobot && other.index == robot.index) return;
      auto key = std::make_tuple(robot.index, static_cast<int>(other.owner), other.index);
      double& depth = deepest_[key];
      depth = std::max(depth, -c.dist);
    };
    add(a, b);
    add(b, a);
  }
}

std::vector<ContactHit> RobotContacts::Drain() {
  std::vector<ContactHit> hits;
  for (const auto& [key, depth] : deepest_) {
    hits.push_back(
        {std::get<0>(key), static_cast<GeomOwner>(std::get<1>(key)), std::get<2>(key), depth});
  }
  deepest_.clear();
  return hits;
}

}  // namespace sage
