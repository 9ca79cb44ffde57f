#include "sage_core/metrics/safety.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sage_core/guidance/energy.h"
#include "sage_core/metrics/sample_positions.h"
#include "world/heading.h"
#include "world/social_ellipse.h"

namespace sage {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double RobotRadius(const SceneWindow& w, size_t j) {
  const Eigen::Vector2d& g = w.observation.robots[j].geometry;
  return CircumscribedRadius(g.x(), g.y());
}

double EntityRadius(const SceneWindow& w, size_t i) {
  const Eigen::Vector2d& g = w.observation.entities[i].geometry;
  return CircumscribedRadius(g.x(), g.y());
}

// One robot-entity pair-time: sample s, robot j, entity i, step t (0-based), the planned robot
// position and the recorded entity position.
struct R2EPairTime {
  size_t s, j, i;
  int t;
  const Eigen::Vector2d& robot;
  const Eigen::Vector2d& entity;
};

// Calls fn for every robot-entity pair-time at the entity's valid recorded steps.
template <typename Fn>
void ForEachR2E(const SceneWindow& w, const SamplePositions& planned, std::optional<Role> role,
                Fn fn) {
  const auto& entities = w.observation.entities;
  for (size_t s = 0; s < planned.size(); ++s) {
    for (size_t j = 0; j < planned[s].size(); ++j) {
      for (size_t i = 0; i < entities.size(); ++i) {
        if (role && entities[i].role != *role) continue;
        for (int t = 0; t < kPredSteps; ++t) {
          if (!w.truth.entity_future_valid[i][t]) continue;
          fn(R2EPairTime{s, j, i, t, planned[s][j][t], w.truth.entity_future[i][t]});
        }
      }
    }
  }
}

// Calls fn(s, j, j', t, d) for every unordered robot pair-time.
template <typename Fn>
void ForEachR2R(const SamplePositions& planned, Fn fn) {
  for (size_t s = 0; s < planned.size(); ++s) {
    for (size_t j = 0; j < planned[s].size(); ++j) {
      for (size_t k = j + 1; k < planned[s].size(); ++k) {
        for (int t = 0; t < kPredSteps; ++t) {
          fn(s, j, k, (planned[s][j][t] - planned[s][k][t]).norm());
        }
      }
    }
  }
}

// Per-sample minimum clearance max(0, d - m) over the selected pair kinds; the scene value is
// the mean over samples (count 1), or nothing when there are no pair-times at all.
Pooled MinClearance(const SceneWindow& w, const std::vector<JointSample>& robot_samples,
                    const SafetyProfile& profile, bool r2e, bool r2r, std::optional<Role> role) {
  CheckWindow(w);
  const SamplePositions planned = PlannedRobotPositions(w, robot_samples);
  std::vector<double> best(planned.size(), kInf);
  if (r2e) {
    ForEachR2E(w, planned, role, [&](const R2EPairTime& p) {
      const double m = SafetyMargin(profile, RobotRadius(w, p.j), EntityRadius(w, p.i));
      best[p.s] = std::min(best[p.s], std::max(0.0, (p.robot - p.entity).norm() - m));
    });
  }
  if (r2r) {
    ForEachR2R(planned, [&](size_t s, size_t j, size_t k, double d) {
      const double m = SafetyMargin(profile, RobotRadius(w, j), RobotRadius(w, k));
      best[s] = std::min(best[s], std::max(0.0, d - m));
    });
  }
  Pooled pooled;
  if (best.empty() || best[0] == kInf) return pooled;  // every sample has the same pair-times
  double sum = 0.0;
  for (const double b : best) sum += b;
  pooled.Add(sum / static_cast<double>(best.size()));
  return pooled;
}

}  // namespace

Pooled R2ECollisionRate(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                        const SafetyProfile& profile, std::optional<Role> role) {
  CheckWindow(window);
  const SamplePositions planned = PlannedRobotPositions(window, robot_samples);
  Pooled pooled;
  ForEachR2E(window, planned, role, [&](const R2EPairTime& p) {
    const double m = SafetyMargin(profile, RobotRadius(window, p.j), EntityRadius(window, p.i));
    pooled.Add((p.robot - p.entity).norm() < m ? 1.0 : 0.0);
  });
  return pooled;
}

Pooled R2RCollisionRate(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                        const SafetyProfile& profile) {
  CheckWindow(window);
  const SamplePositions planned = PlannedRobotPositions(window, robot_samples);
  Pooled pooled;
  ForEachR2R(planned, [&](size_t, size_t j, size_t k, double d) {
    const double m = SafetyMargin(profile, RobotRadius(window, j), RobotRadius(window, k));
    pooled.Add(d < m ? 1.0 : 0.0);
  });
  return pooled;
}

Pooled CollisionRate(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                     const SafetyProfile& profile) {
  Pooled pooled = R2ECollisionRate(window, robot_samples, profile);
  pooled.Merge(R2RCollisionRate(window, robot_samples, profile));
  return pooled;
}

Pooled R2EMinDistance(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                      const SafetyProfile& profile, std::optional<Role> role) {
  return MinClearance(window, robot_samples, profile, true, false, role);
}

Pooled R2RMinDistance(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                      const SafetyProfile& profile) {
  return MinClearance(window, robot_samples, profile, false, true, std::nullopt);
}

Pooled MinDistance(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                   const SafetyProfile& profile) {
  return MinClearance(window, robot_samples, profile, true, true, std::nullopt);
}

Pooled PersonalIntrusionRate(const SceneWindow& window,
                             const std::vector<JointSample>& robot_samples,
                             const SafetyProfile& profile, std::optional<Role> role) {
  CheckWindow(window);
  const SamplePositions planned = PlannedRobotPositions(window, robot_samples);
  Pooled pooled;
  ForEachR2E(window, planned, role, [&](const R2EPairTime& p) {
    pooled.Add((p.robot - p.entity).norm() < profile.personal_radius ? 1.0 : 0.0);
  });
  return pooled;
}

Pooled SocialViolationRate(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                           std::optional<Role> role) {
  CheckWindow(window);
  const SamplePositions planned = PlannedRobotPositions(window, robot_samples);
  Pooled pooled;
  ForEachR2E(window, planned, role, [&](const R2EPairTime& p) {
    const Eigen::Vector2d& v = robot_samples[p.s][p.j][p.t];
    const double theta = std::atan2(v.y(), v.x() + kHeadingEpsilon);
    const Eigen::Vector2d rel = p.entity - p.robot;
    const HeadingFrameOffset offset =
        ToHeadingFrame(rel.x(), rel.y(), std::cos(theta), std::sin(theta));
    const bool inside =
        InsideSocialEllipse(TraitsOf(window.observation.entities[p.i].role), offset);
    pooled.Add(inside ? 1.0 : 0.0);
  });
  return pooled;
}

Pooled SpeedViolationRate(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                          double v_max) {
  CheckWindow(window);
  PlannedRobotPositions(window, robot_samples);  // validates the samples
  Pooled pooled;
  for (const JointSample& sample : robot_samples) {
    for (const VelocitySequence& seq : sample) {
      for (const Eigen::Vector2d& v : seq) pooled.Add(v.norm() > v_max ? 1.0 : 0.0);
    }
  }
  return pooled;
}

}  // namespace sage
