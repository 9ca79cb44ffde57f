// Best-of-N displacement and goal metrics (SPEC section 7): for each agent the best sample under
// that metric alone, then pooled over agents. Pure functions of a window and its samples.
#pragma once

#include <optional>
#include <vector>

#include "sage_core/data/window.h"
#include "sage_core/metrics/pooled.h"
#include "sage_core/plan.h"
#include "world/roles.h"

namespace sage {

// R-ADE: per robot, min over samples of the mean over t = 1..T of |p^t - p_gt^t|; pooled over
// robots (sum of the per-robot minima, count = robots).
Pooled RobotAde(const SceneWindow& window, const std::vector<JointSample>& robot_samples);

// R-FDE: per robot, min over samples of |p^T - p_gt^T|; pooled over robots.
Pooled RobotFde(const SceneWindow& window, const std::vector<JointSample>& robot_samples);

// Goal-FDE: per robot, min over samples of |p^T - g|; pooled over robots.
Pooled GoalFde(const SceneWindow& window, const std::vector<JointSample>& robot_samples);

// Goal-SR: fraction of robots whose best Goal-FDE is <= d_goal.
Pooled GoalSuccessRate(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                       double d_goal);

// E-ADE / E-FDE over each entity's VALID recorded future steps (entities without one are
// skipped): ADE = min over samples of the mean over valid t of |p^t - p_gt^t|; FDE = min over
// samples of the error at the last valid step. Pooled over entities, optionally only those of
// `role`. Empty `entity_samples` (nothing predicted) gives an undefined (empty) Pooled.
Pooled EntityAde(const SceneWindow& window, const std::vector<JointSample>& entity_samples,
                 std::optional<Role> role = std::nullopt);
Pooled EntityFde(const SceneWindow& window, const std::vector<JointSample>& entity_samples,
                 std::optional<Role> role = std::nullopt);

}  // namespace sage
