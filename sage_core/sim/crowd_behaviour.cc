#include "sage_core/sim/crowd_behaviour.h"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/split_mix64.h"

namespace sage {

std::string_view EntityRouteModeName(EntityRouteMode mode) {
  return mode == EntityRouteMode::kOnce ? "once" : "loop";
}

std::optional<EntityRouteMode> ParseEntityRouteMode(std::string_view name) {
  if (name == "loop") return EntityRouteMode::kLoop;
  if (name == "once") return EntityRouteMode::kOnce;
  return std::nullopt;
}

void CrowdBehaviourMix::Validate() const {
  const std::pair<const char*, double> shares[] = {{"invisible_share", invisible_share},
                                                   {"distracted_share", distracted_share},
                                                   {"hurried_share", hurried_share}};
  for (const auto& [field, share] : shares) {
    if (!std::isfinite(share) || share < 0.0 || share > 1.0) {
      throw std::invalid_argument(std::string(field) + ": must be in [0, 1]");
    }
  }
  if (invisible_share + distracted_share + hurried_share > 1.0 + 1e-12) {
    throw std::invalid_argument("invisible_share: the three shares must sum to at most 1");
  }
}

void ApplyCrowdBehaviourMix(const CrowdBehaviourMix& mix, uint64_t seed, Scenario& scenario) {
  mix.Validate();
  std::vector<SocialForceBehaviour*> simulated;
  for (EntitySpec& entity : scenario.entities) {
    if (entity.behaviour) simulated.push_back(&*entity.behaviour);
  }
  if (mix.routes == EntityRouteMode::kOnce) {
    for (SocialForceBehaviour* b : simulated) {
      b->loop = false;
      // The generator's passage routes are round trips (through the gap, into the other room,
      // back): walked once, the outbound half, up to the waypoint farthest from the start.
      size_t farthest = 0;
      for (size_t i = 1; i < b->waypoints.size(); ++i) {
        if ((b->waypoints[i] - b->start).norm() > (b->waypoints[farthest] - b->start).norm()) {
          farthest = i;
        }
      }
      if (!b->waypoints.empty()) b->waypoints.resize(farthest + 1);
    }
  }

  // Fisher-Yates on SplitMix64 draws: std::shuffle's result depends on the standard library.
  std::vector<size_t> order(simulated.size());
  std::iota(order.begin(), order.end(), size_t{0});
  uint64_t state = seed;
  for (size_t i = order.size(); i > 1; --i) {
    state = SplitMix64(state);
    std::swap(order[i - 1], order[state % i]);
  }
  const auto count = [&](double share) {
    return static_cast<size_t>(std::lround(share * static_cast<double>(simulated.size())));
  };
  size_t next = 0;
  const auto assign = [&](size_t n, auto&& set) {
    for (size_t k = 0; k < n && next < order.size(); ++k, ++next) set(*simulated[order[next]]);
  };
  assign(count(mix.invisible_share),
         [](SocialForceBehaviour& b) { b.robot_awareness = RobotAwareness::kInvisible; });
  assign(count(mix.distracted_share),
         [](SocialForceBehaviour& b) { b.attention = Attention::kDistracted; });
  assign(count(mix.hurried_share),
         [](SocialForceBehaviour& b) { b.attention = Attention::kHurried; });
}

}  // namespace sage
