#include "sage_core/metrics/sample_positions.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sage {
namespace {

[[noreturn]] void Fail(const SceneWindow& window, const std::string& what) {
  throw std::invalid_argument("metrics: window " +
                              (window.source.empty() ? std::string("(unnamed)") : window.source) +
                              " @ " + std::to_string(window.frame) + ": " + what);
}

bool Finite(const Eigen::Vector2d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

SamplePositions Integrate(const SceneWindow& window, const std::vector<JointSample>& samples,
                          const std::vector<Eigen::Vector2d>& p0, const std::string& kind) {
  SamplePositions out;
  out.reserve(samples.size());
  for (size_t s = 0; s < samples.size(); ++s) {
    if (samples[s].size() != p0.size()) {
      Fail(window, kind + " sample " + std::to_string(s) + " has " +
                       std::to_string(samples[s].size()) + " sequences, the window has " +
                       std::to_string(p0.size()) + " " + kind + "s");
    }
    std::vector<FuturePositions> agents;
    agents.reserve(p0.size());
    for (size_t a = 0; a < p0.size(); ++a) {
      for (int t = 0; t < kPredSteps; ++t) {
        if (!Finite(samples[s][a][t])) {
          Fail(window, kind + " sample " + std::to_string(s) + " " + kind + " " +
                           std::to_string(a) + " step " + std::to_string(t + 1) +
                           ": non-finite velocity");
        }
      }
      agents.push_back(IntegratePositions(p0[a], samples[s][a]));
    }
    out.push_back(std::move(agents));
  }
  return out;
}

}  // namespace

void CheckWindow(const SceneWindow& window) {
  const Observation& obs = window.observation;
  const GroundTruth& truth = window.truth;
  if (truth.robot_future.size() != obs.robots.size()) {
    Fail(window, "truth.robot_future has " + std::to_string(truth.robot_future.size()) +
                     " entries for " + std::to_string(obs.robots.size()) + " robots");
  }
  if (truth.entity_future.size() != obs.entities.size() ||
      truth.entity_future_valid.size() != obs.entities.size()) {
    Fail(window, "truth.entity_future / entity_future_valid do not match the " +
                     std::to_string(obs.entities.size()) + " entities");
  }
  for (size_t j = 0; j < obs.robots.size(); ++j) {
    const RobotObservation& r = obs.robots[j];
    if (!Finite(r.position) || !Finite(r.goal) || !Finite(r.geometry) ||
        !std::isfinite(r.heading)) {
      Fail(window,
           "robot " + std::to_string(j) + ": non-finite position, goal, heading or geometry");
    }
    for (int t = 0; t < kPredSteps; ++t) {
      if (!Finite(truth.robot_future[j][t])) {
        Fail(window, "truth.robot_future[" + std::to_string(j) + "] step " + std::to_string(t + 1) +
                         " is not finite");
      }
    }
  }
  for (size_t i = 0; i < obs.entities.size(); ++i) {
    const EntityObservation& e = obs.entities[i];
    if (!Finite(e.position()) || !Finite(e.geometry)) {
      Fail(window, "entity " + std::to_string(i) + ": non-finite position or geometry");
    }
    for (int t = 0; t < kPredSteps; ++t) {
      if (truth.entity_future_valid[i][t] && !Finite(truth.entity_future[i][t])) {
        Fail(window, "truth.entity_future[" + std::to_string(i) + "] step " +
                         std::to_string(t + 1) + " is valid but not finite");
      }
    }
  }
}

SamplePositions PlannedRobotPositions(const SceneWindow& window,
                                      const std::vector<JointSample>& robot_samples) {
  if (robot_samples.empty()) Fail(window, "no robot samples");
  std::vector<Eigen::Vector2d> p0;
  for (const RobotObservation& r : window.observation.robots) p0.push_back(r.position);
  return Integrate(window, robot_samples, p0, "robot");
}

SamplePositions PredictedEntityPositions(const SceneWindow& window,
                                         const std::vector<JointSample>& entity_samples) {
  std::vector<Eigen::Vector2d> p0;
  for (const EntityObservation& e : window.observation.entities) p0.push_back(e.position());
  return Integrate(window, entity_samples, p0, "entity");
}

}  // namespace sage
