#include "sage_core/sim/scenario_windows.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <string>

#include "world/route.h"
#include "world/scenario_routes.h"

namespace sage {
namespace {

constexpr double kTimeTolerance = 1e-6;

// A trajectory sampled on the window grid t_k = k * kStepDt. Aligned trajectories are read by
// index (bit-exact recorded points); others are interpolated.
class GridSampler {
 public:
  explicit GridSampler(const TimedTrajectory& trajectory) : trajectory_(&trajectory) {
    const double offset = trajectory.t0 / kStepDt;
    aligned_ = std::abs(trajectory.dt - kStepDt) < 1e-9 &&
               std::abs(offset - std::round(offset)) < kTimeTolerance;
    first_ = static_cast<long>(std::llround(offset));
  }

  std::optional<Eigen::Vector2d> At(long k) const {
    const auto& points = trajectory_->points;
    if (points.empty()) return std::nullopt;
    if (aligned_) {
      const long i = k - first_;
      if (i < 0 || i >= static_cast<long>(points.size())) return std::nullopt;
      return points[static_cast<size_t>(i)];
    }
    const double t = k * kStepDt;
    if (t < trajectory_->t0 - kTimeTolerance || t > trajectory_->EndTime() + kTimeTolerance) {
      return std::nullopt;
    }
    return trajectory_->PositionAt(t);
  }

  // Index of the last grid step the trajectory covers.
  long LastStep() const {
    if (trajectory_->points.empty()) return -1;
    if (aligned_) return first_ + static_cast<long>(trajectory_->points.size()) - 1;
    return static_cast<long>(std::floor(trajectory_->EndTime() / kStepDt + kTimeTolerance));
  }

 private:
  const TimedTrajectory* trajectory_;
  bool aligned_ = false;
  long first_ = 0;
};

// Fills a history ending at step k0; invalid steps copy the earliest valid position.
template <typename Sampler>
bool FillHistory(const Sampler& sampler, long k0, History& history, HistoryMask& valid) {
  std::optional<Eigen::Vector2d> earliest;
  for (int i = 0; i < kObsSteps; ++i) {
    const auto p = sampler.At(k0 - (kObsSteps - 1) + i);
    valid[i] = p.has_value();
    if (p) {
      history[i] = *p;
      if (!earliest) earliest = *p;
    }
  }
  if (!earliest) return false;
  for (int i = 0; i < kObsSteps; ++i) {
    if (!valid[i]) history[i] = *earliest;
  }
  return true;
}

}  // namespace

std::vector<SceneWindow> ScenarioWindows(const Scenario& scenario,
                                         const ScenarioWindowOptions& options) {
  const std::string where = "scenario '" + scenario.name + "'";
  if (options.stride < 1) throw ScenarioError(where + ": window stride must be >= 1");
  if (options.first_step < 0 || options.first_step > kObsSteps - 1) {
    throw ScenarioError(where + ": window first step must be in [0, " +
                        std::to_string(kObsSteps - 1) + "]");
  }
  if (scenario.robots.empty()) return {};

  std::vector<GridSampler> robot_samplers;
  long last = std::numeric_limits<long>::max();
  for (size_t r = 0; r < scenario.robots.size(); ++r) {
    const RobotSpec& robot = scenario.robots[r];
    if (!robot.expert || robot.expert->points.empty()) {
      throw ScenarioError(where + ": robots[" + std::to_string(r) +
                          "].expert: missing; windows need the robots' recorded futures");
    }
    robot_samplers.emplace_back(*robot.expert);
    last = std::min(last, robot_samplers.back().LastStep());
  }
  std::vector<int> recorded;  // entities with a trajectory
  std::vector<GridSampler> entity_samplers;
  for (size_t e = 0; e < scenario.entities.size(); ++e) {
    if (!scenario.entities[e].trajectory) continue;
    recorded.push_back(static_cast<int>(e));
    entity_samplers.emplace_back(*scenario.entities[e].trajectory);
  }

  const Layout layout = MakeLayout(scenario.layout);
  const std::vector<Obstacle>& obstacles = layout.obstacles;
  // The local goals the harness's observer gives the planners, from the same routes and the
  // same function, so that a model is trained on the goals it will see.
  const std::vector<Route> routes = ScenarioRoutes(scenario, layout);
  std::vector<SceneWindow> windows;
  for (long k0 = options.first_step; k0 + kPredSteps <= last; k0 += options.stride) {
    SceneWindow w;
    w.source = "sim/" + scenario.name;
    w.frame = k0 * kStepDt;
    Observation& obs = w.observation;
    obs.time = k0 * kStepDt;
    obs.profile = scenario.profile;
    obs.obstacles = obstacles;

    bool robots_complete = true;
    for (size_t r = 0; r < scenario.robots.size() && robots_complete; ++r) {
      RobotObservation ro;
      ro.id = static_cast<int>(r);
      ro.goal = scenario.robots[r].goal;
      ro.geometry = options.robot_geometry;
      const GridSampler& s = robot_samplers[r];
      robots_complete = FillHistory(s, k0, ro.history, ro.valid) && ro.valid.back();
      if (!robots_complete) break;
      ro.position = ro.history.back();
      ro.local_goal = LocalGoal(routes[r], ro.position, LocalGoalLookahead(kRouteCruiseSpeed),
                                &layout, RouteClearance());
      if (ro.valid[kObsSteps - 2]) {
        ro.velocity = (ro.history[kObsSteps - 1] - ro.history[kObsSteps - 2]) / kStepDt;
        ro.heading = std::atan2(ro.velocity.y(), ro.velocity.x() + 1e-6);
      } else {
        ro.heading = scenario.robots[r].yaw;  // standing at its start, facing its start yaw
      }
      FuturePositions future;
      for (int t = 0; t < kPredSteps; ++t) {
        const auto p = s.At(k0 + 1 + t);
        if (!p) {
          robots_complete = false;
          break;
        }
        future[t] = *p;
      }
      obs.robots.push_back(ro);
      w.truth.robot_future.push_back(future);
      w.robot_track_ids.push_back(static_cast<int>(r));
    }
    if (!robots_complete) continue;

    // Entities observed now, nearest to any robot first (ties by index).
    std::vector<std::pair<double, size_t>> candidates;
    for (size_t i = 0; i < recorded.size(); ++i) {
      const auto p = entity_samplers[i].At(k0);
      if (!p) continue;
      double nearest = std::numeric_limits<double>::infinity();
      for (const RobotObservation& ro : obs.robots) {
        nearest = std::min(nearest, (*p - ro.position).norm());
      }
      candidates.emplace_back(nearest, i);
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    const size_t keep =
        std::min(candidates.size(), static_cast<size_t>(std::max(0, options.max_entities)));
    for (size_t c = 0; c < keep; ++c) {
      const size_t i = candidates[c].second;
      const EntitySpec& spec = scenario.entities[recorded[i]];
      EntityObservation eo;
      eo.id = recorded[i];
      eo.role = spec.role;
      eo.geometry = EntityGeometry(spec);
      FillHistory(entity_samplers[i], k0, eo.history, eo.valid);
      FuturePositions future;
      FutureMask mask;
      Eigen::Vector2d hold = eo.history.back();
      for (int t = 0; t < kPredSteps; ++t) {
        const auto p = entity_samplers[i].At(k0 + 1 + t);
        mask[t] = p.has_value();
        if (p) hold = *p;
        future[t] = hold;
      }
      obs.entities.push_back(eo);
      w.truth.entity_future.push_back(future);
      w.truth.entity_future_valid.push_back(mask);
    }
    windows.push_back(std::move(w));
  }
  return windows;
}

}  // namespace sage
