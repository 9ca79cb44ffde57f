#include "sage_core/metrics/displacement.h"

#include <algorithm>
#include <limits>

#include "sage_core/metrics/sample_positions.h"

namespace sage {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Pools, over robots, min over samples of error(positions of robot j in sample s, j).
template <typename Error>
Pooled BestOverSamplesPerRobot(const SceneWindow& window,
                               const std::vector<JointSample>& robot_samples, Error error) {
  CheckWindow(window);
  const SamplePositions planned = PlannedRobotPositions(window, robot_samples);
  Pooled pooled;
  for (size_t j = 0; j < window.observation.robots.size(); ++j) {
    double best = kInf;
    for (const auto& sample : planned) best = std::min(best, error(sample[j], j));
    pooled.Add(best);
  }
  return pooled;
}

enum class EntityError { kAverage, kFinal };

Pooled EntityDisplacement(const SceneWindow& window, const std::vector<JointSample>& entity_samples,
                          std::optional<Role> role, EntityError kind) {
  CheckWindow(window);
  Pooled pooled;
  if (entity_samples.empty()) return pooled;
  const SamplePositions predicted = PredictedEntityPositions(window, entity_samples);
  const GroundTruth& truth = window.truth;
  for (size_t i = 0; i < window.observation.entities.size(); ++i) {
    if (role && window.observation.entities[i].role != *role) continue;
    const FutureMask& valid = truth.entity_future_valid[i];
    int last = -1;
    int n_valid = 0;
    for (int t = 0; t < kPredSteps; ++t) {
      if (valid[t]) {
        last = t;
        ++n_valid;
      }
    }
    if (n_valid == 0) continue;
    double best = kInf;
    for (const auto& sample : predicted) {
      double err = 0.0;
      if (kind == EntityError::kFinal) {
        err = (sample[i][last] - truth.entity_future[i][last]).norm();
      } else {
        for (int t = 0; t < kPredSteps; ++t) {
          if (valid[t]) err += (sample[i][t] - truth.entity_future[i][t]).norm();
        }
        err /= n_valid;
      }
      best = std::min(best, err);
    }
    pooled.Add(best);
  }
  return pooled;
}

}  // namespace

Pooled RobotAde(const SceneWindow& window, const std::vector<JointSample>& robot_samples) {
  return BestOverSamplesPerRobot(window, robot_samples, [&](const FuturePositions& p, size_t j) {
    double sum = 0.0;
    for (int t = 0; t < kPredSteps; ++t) sum += (p[t] - window.truth.robot_future[j][t]).norm();
    return sum / kPredSteps;
  });
}

Pooled RobotFde(const SceneWindow& window, const std::vector<JointSample>& robot_samples) {
  return BestOverSamplesPerRobot(window, robot_samples, [&](const FuturePositions& p, size_t j) {
    return (p[kPredSteps - 1] - window.truth.robot_future[j][kPredSteps - 1]).norm();
  });
}

Pooled GoalFde(const SceneWindow& window, const std::vector<JointSample>& robot_samples) {
  return BestOverSamplesPerRobot(window, robot_samples, [&](const FuturePositions& p, size_t j) {
    return (p[kPredSteps - 1] - window.observation.robots[j].goal).norm();
  });
}

Pooled GoalSuccessRate(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                       double d_goal) {
  const Pooled best =
      BestOverSamplesPerRobot(window, robot_samples, [&](const FuturePositions& p, size_t j) {
        // The event "this sample reaches the goal", minimised as 0 = reached.
        return (p[kPredSteps - 1] - window.observation.robots[j].goal).norm() <= d_goal ? 0.0 : 1.0;
      });
  return Pooled{best.count - best.sum, best.count};
}

Pooled EntityAde(const SceneWindow& window, const std::vector<JointSample>& entity_samples,
                 std::optional<Role> role) {
  return EntityDisplacement(window, entity_samples, role, EntityError::kAverage);
}

Pooled EntityFde(const SceneWindow& window, const std::vector<JointSample>& entity_samples,
                 std::optional<Role> role) {
  return EntityDisplacement(window, entity_samples, role, EntityError::kFinal);
}

}  // namespace sage
