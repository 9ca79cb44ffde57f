#include "sage_core/sim/sdd_replay_scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <utility>
#include <vector>

#include "common/split_mix64.h"
#include "sage_core/data/robot_groups.h"
#include "sage_core/data/scene_windows.h"

namespace sage {
namespace {

struct Candidate {
  int t0 = 0;
  std::vector<int> robots;  // indices into recording.tracks
};

// Robots may not start overlapping one another or any replayed agent: ParseScenario refuses the
// first, and the second would be a contact before the planner has acted.
bool StartsClear(const Recording& recording, const Candidate& c) {
  const double robot_radius =
      CircumscribedRadius(TraitsOf(Role::kRobot).length, TraitsOf(Role::kRobot).width);
  for (size_t a = 0; a < c.robots.size(); ++a) {
    const Eigen::Vector2d p = recording.tracks[c.robots[a]].At(c.t0);
    for (size_t b = 0; b < a; ++b) {
      if ((recording.tracks[c.robots[b]].At(c.t0) - p).norm() < 2.0 * robot_radius + 0.2) {
        return false;
      }
    }
    for (int i = 0; i < static_cast<int>(recording.tracks.size()); ++i) {
      const AgentTrack& other = recording.tracks[i];
      if (!other.Has(c.t0) || std::find(c.robots.begin(), c.robots.end(), i) != c.robots.end()) {
        continue;
      }
      EntitySpec e;
      e.role = other.role.value_or(Role::kPha);
      if (other.geometry.minCoeff() > 0.0) e.geometry = other.geometry;
      const Eigen::Vector2d g = EntityGeometry(e);
      if ((other.At(c.t0) - p).norm() < robot_radius + CircumscribedRadius(g.x(), g.y())) {
        return false;
      }
    }
  }
  return true;
}

std::vector<Candidate> Candidates(const Recording& recording, const SddReplayOptions& options) {
  std::vector<Candidate> out;
  const int first = recording.FirstStep() + kObsSteps - 1;
  for (int t0 = first; t0 + kPredSteps <= recording.LastStep(); t0 += options.t0_stride) {
    std::vector<int> moving;
    std::vector<Eigen::Vector2d> positions;
    for (int r : EligibleRobots(recording, t0)) {
      const AgentTrack& track = recording.tracks[r];
      if ((track.At(t0 + kPredSteps) - track.At(t0)).norm() < options.min_travel) continue;
      moving.push_back(r);
      positions.push_back(track.At(t0));
    }
    for (const std::vector<int>& group : ChooseRobotGroups(positions, options.num_robots)) {
      Candidate c{t0, {}};
      for (int g : group) c.robots.push_back(moving[g]);
      if (StartsClear(recording, c)) out.push_back(std::move(c));
    }
  }
  return out;
}

}  // namespace

Scenario SddReplayScenario(const Recording& recording, const SddReplayOptions& options) {
  if (options.num_robots < 1 || options.duration <= 0.0 || options.max_entities < 0 ||
      options.t0_stride < 1 || !std::isfinite(options.duration)) {
    throw std::invalid_argument("SddReplayScenario: invalid options");
  }
  const std::vector<Candidate> candidates = Candidates(recording, options);
  if (candidates.empty()) {
    throw SddReplayError(recording.source + ": no window with " +
                         std::to_string(options.num_robots) + " moving robot proxies");
  }
  const Candidate& chosen = candidates[SplitMix64(options.seed) % candidates.size()];
  const int t0 = chosen.t0;
  const int last_step = t0 + static_cast<int>(std::floor(options.duration / kStepDt + 1e-9));

  Scenario s;
  const std::string stem = std::filesystem::path(recording.source).stem().string();
  s.name = "sdd_" + stem + "_t" + std::to_string(t0) + "_nr" + std::to_string(options.num_robots);
  s.seed = options.seed;
  s.duration = options.duration;
  s.profile = *ProfileByName("sdd");
  s.layout.type = LayoutType::kOpen;

  std::vector<Eigen::Vector2d> used;  // every point the arena must hold (unshifted)
  for (size_t j = 0; j < chosen.robots.size(); ++j) {
    const AgentTrack& track = recording.tracks[chosen.robots[j]];
    RobotSpec robot;
    robot.name = "r" + std::to_string(j);
    robot.start = track.At(t0);
    robot.goal = track.At(t0 + kPredSteps);
    const Eigen::Vector2d heading = track.At(t0) - track.At(t0 - 1);
    const Eigen::Vector2d toward = heading.norm() > 1e-9 ? heading : robot.goal - robot.start;
    robot.yaw = std::atan2(toward.y(), toward.x());
    TimedTrajectory expert;
    for (int t = t0; t <= t0 + kPredSteps; ++t) expert.points.push_back(track.At(t));
    robot.expert = expert;
    used.insert(used.end(), expert.points.begin(), expert.points.end());
    s.robots.push_back(robot);
  }

  std::vector<std::pair<double, int>> nearby;  // (distance to the nearest robot, track index)
  for (int i = 0; i < static_cast<int>(recording.tracks.size()); ++i) {
    if (std::find(chosen.robots.begin(), chosen.robots.end(), i) != chosen.robots.end()) continue;
    const AgentTrack& track = recording.tracks[i];
    if (!track.Has(t0)) continue;
    double d = std::numeric_limits<double>::infinity();
    for (const RobotSpec& r : s.robots) d = std::min(d, (track.At(t0) - r.start).norm());
    if (d <= options.entity_range) nearby.emplace_back(d, i);
  }
  std::sort(nearby.begin(), nearby.end());  // ties by lower index, as the windows do
  if (static_cast<int>(nearby.size()) > options.max_entities) nearby.resize(options.max_entities);
  for (const auto& [distance, i] : nearby) {
    const AgentTrack& track = recording.tracks[i];
    EntitySpec e;
    e.name = "sdd" + std::to_string(track.id);
    e.role = track.role.value_or(Role::kPha);
    if (track.geometry.minCoeff() > 0.0) e.geometry = track.geometry;
    TimedTrajectory replay;
    for (int t = t0; t <= last_step && track.Has(t); ++t) replay.points.push_back(track.At(t));
    used.insert(used.end(), replay.points.begin(), replay.points.end());
    e.trajectory = replay;
    s.entities.push_back(std::move(e));
  }

  Eigen::Vector2d lo = used.front(), hi = used.front();
  for (const Eigen::Vector2d& p : used) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector2d centre = 0.5 * (lo + hi);
  s.layout.size = ((hi - lo).array() + 2.0 * options.arena_margin).max(4.0).matrix();
  auto shift = [&](Eigen::Vector2d& p) { p -= centre; };
  for (RobotSpec& r : s.robots) {
    shift(r.start);
    shift(r.goal);
    for (Eigen::Vector2d& p : r.expert->points) shift(p);
  }
  for (EntitySpec& e : s.entities) {
    for (Eigen::Vector2d& p : e.trajectory->points) shift(p);
  }
  return ParseScenario(ScenarioToJson(s), s.name);
}

}  // namespace sage
