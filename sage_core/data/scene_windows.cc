#include "sage_core/data/scene_windows.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sage_core/data/robot_groups.h"

namespace sage {
namespace {

// A displacement shorter than this is a standing agent, whose heading falls
// back to 0.
constexpr double kStandingDisplacement = 1e-9;

Role RecordedRole(const AgentTrack& track, const History& history, const HistoryMask& valid,
                  const SpeedThresholds& thresholds) {
  if (track.role) return *track.role;
  return RoleFromMeanSpeed(MeanObservedSpeed(history, valid), thresholds);
}

RobotObservation MakeRobot(const AgentTrack& track, int t0) {
  RobotObservation robot;
  robot.id = track.id;
  for (int i = 0; i < kObsSteps; ++i) {
    robot.history[i] = track.At(t0 - (kObsSteps - 1) + i);
    robot.valid[i] = true;
  }
  robot.position = robot.history[kObsSteps - 1];
  const Eigen::Vector2d displacement = robot.position - robot.history[kObsSteps - 2];
  robot.velocity = displacement / kStepDt;
  robot.heading = displacement.norm() > kStandingDisplacement
                      ? std::atan2(displacement.y(), displacement.x())
                      : 0.0;
  robot.goal = track.At(t0 + kPredSteps);
  robot.geometry = track.geometry;
  return robot;
}

EntityObservation MakeEntity(const AgentTrack& track, int t0, const SpeedThresholds& thresholds) {
  EntityObservation entity;
  entity.id = track.id;
  entity.geometry = track.geometry;
  const int run = std::min(track.RunEndingAt(t0), kObsSteps);
  const Eigen::Vector2d& earliest = track.At(t0 - run + 1);
  for (int i = 0; i < kObsSteps; ++i) {
    entity.valid[i] = i >= kObsSteps - run;
    entity.history[i] = entity.valid[i] ? track.At(t0 - (kObsSteps - 1) + i) : earliest;
  }
  entity.role = RecordedRole(track, entity.history, entity.valid, thresholds);
  return entity;
}

}  // namespace

std::vector<int> EligibleRobots(const Recording& recording, int t0) {
  std::vector<int> eligible;
  for (int i = 0; i < static_cast<int>(recording.tracks.size()); ++i) {
    if (recording.tracks[i].RunEndingAt(t0 + kPredSteps) >= kWindowSteps) eligible.push_back(i);
  }
  return eligible;
}

SceneWindow AssembleWindow(const Recording& recording, int t0, const std::vector<int>& robots,
                           const WindowOptions& options) {
  SceneWindow window;
  window.source = recording.source;
  window.frame = t0 * recording.frames_per_step;
  Observation& obs = window.observation;
  obs.time = t0 * kStepDt;
  obs.profile = options.profile;

  obs.robots.reserve(robots.size());
  window.robot_track_ids.reserve(robots.size());
  window.robot_roles.reserve(robots.size());
  window.truth.robot_future.reserve(robots.size());
  for (int r : robots) {
    const AgentTrack& track = recording.tracks.at(r);
    if (track.RunEndingAt(t0 + kPredSteps) < kWindowSteps) {
      throw std::invalid_argument("AssembleWindow: robot track is not recorded t0-7..t0+12");
    }
    obs.robots.push_back(MakeRobot(track, t0));
    const RobotObservation& robot = obs.robots.back();
    window.robot_track_ids.push_back(track.id);
    window.robot_roles.push_back(
        RecordedRole(track, robot.history, robot.valid, options.speed_thresholds));
    FuturePositions future;
    for (int s = 1; s <= kPredSteps; ++s) future[s - 1] = track.At(t0 + s);
    window.truth.robot_future.push_back(future);
  }

  struct Candidate {
    double distance;
    int id;
    int index;
  };
  std::vector<Candidate> candidates;
  candidates.reserve(recording.tracks.size());
  for (int i = 0; i < static_cast<int>(recording.tracks.size()); ++i) {
    const AgentTrack& track = recording.tracks[i];
    if (!track.Has(t0) || std::find(robots.begin(), robots.end(), i) != robots.end()) continue;
    double distance = std::numeric_limits<double>::infinity();
    for (const RobotObservation& robot : obs.robots) {
      distance = std::min(distance, (track.At(t0) - robot.position).norm());
    }
    if (options.entity_range > 0.0 && distance > options.entity_range) continue;
    candidates.push_back({distance, track.id, i});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.distance != b.distance ? a.distance < b.distance : a.id < b.id;
  });
  const std::size_t kept =
      std::min(candidates.size(), static_cast<std::size_t>(std::max(options.max_entities, 0)));
  obs.entities.reserve(kept);
  window.truth.entity_future.reserve(kept);
  window.truth.entity_future_valid.reserve(kept);
  for (std::size_t c = 0; c < kept; ++c) {
    const AgentTrack& track = recording.tracks[candidates[c].index];
    obs.entities.push_back(MakeEntity(track, t0, options.speed_thresholds));
    FuturePositions future;
    FutureMask valid{};
    Eigen::Vector2d last = track.At(t0);
    for (int s = 1; s <= kPredSteps; ++s) {
      valid[s - 1] = track.Has(t0 + s);
      if (valid[s - 1]) last = track.At(t0 + s);
      future[s - 1] = last;
    }
    window.truth.entity_future.push_back(future);
    window.truth.entity_future_valid.push_back(valid);
  }
  return window;
}

std::vector<SceneWindow> BuildWindows(const Recording& recording, const WindowOptions& options) {
  if (options.num_robots < 1) throw std::invalid_argument("BuildWindows: num_robots must be >= 1");
  if (options.stride < 1) throw std::invalid_argument("BuildWindows: stride must be >= 1");
  std::vector<SceneWindow> windows;
  if (recording.tracks.empty()) return windows;
  const int first_t0 = recording.FirstStep() + kObsSteps - 1;
  const int last_t0 = recording.LastStep() - kPredSteps;
  for (int t0 = first_t0; t0 <= last_t0; t0 += options.stride) {
    const std::vector<int> eligible = EligibleRobots(recording, t0);
    if (options.num_robots == 1) {
      for (int r : eligible) windows.push_back(AssembleWindow(recording, t0, {r}, options));
      continue;
    }
    std::vector<Eigen::Vector2d> positions;
    for (int r : eligible) positions.push_back(recording.tracks[r].At(t0));
    for (const std::vector<int>& group : ChooseRobotGroups(positions, options.num_robots)) {
      std::vector<int> robots;
      for (int g : group) robots.push_back(eligible[g]);
      windows.push_back(AssembleWindow(recording, t0, robots, options));
    }
  }
  return windows;
}

}  // namespace sage
