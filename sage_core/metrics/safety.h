// Safety and social metrics of SPEC section 7, averaged over ALL samples: collision rates,
// minimum clearance, personal-space and social-ellipse intrusions, speed violations.
//
// Robot-entity quantities are measured against the RECORDED entity futures (the ground truth,
// at its valid steps only), never against a planner's own entity predictions, so that planners
// with and without entity prediction are scored on the same entities. Robot-robot quantities use
// the planned positions of both robots. Margins m = d_safe + r_a + r_b with circumscribed radii
// of each agent's (length, width) geometry (zero geometry = point agent, r = 0).
#pragma once

#include <optional>
#include <vector>

#include "sage_core/data/window.h"
#include "sage_core/metrics/pooled.h"
#include "sage_core/plan.h"
#include "world/roles.h"
#include "world/safety_profile.h"

namespace sage {

// R2E-CR: over samples s, robots j, entities i (optionally only of `role`) and valid steps t,
// the fraction of pair-times with |p_j^t - p_i^t| < m_ji. Pooled over pair-times.
Pooled R2ECollisionRate(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                        const SafetyProfile& profile, std::optional<Role> role = std::nullopt);

// R2R-CR: over samples, unordered robot pairs j < j' and t, the fraction with d < m_jj'.
Pooled R2RCollisionRate(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                        const SafetyProfile& profile);

// CR: both kinds of pair-times pooled together.
Pooled CollisionRate(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                     const SafetyProfile& profile);

// R2E-MD: per sample, min over robot-entity pair-times of max(0, d - m); the scene value is the
// mean over samples, pooled as one value per scene (count 1). A scene without such pair-times
// contributes nothing (count 0).
Pooled R2EMinDistance(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                      const SafetyProfile& profile, std::optional<Role> role = std::nullopt);

// R2R-MD: as above over robot pairs (scenes with one robot contribute nothing).
Pooled R2RMinDistance(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                      const SafetyProfile& profile);

// MD: per sample the min over both kinds of pair-times, then as above.
Pooled MinDistance(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                   const SafetyProfile& profile);

// PIR: fraction of robot-entity pair-times with centre distance < profile.personal_radius.
Pooled PersonalIntrusionRate(const SceneWindow& window,
                             const std::vector<JointSample>& robot_samples,
                             const SafetyProfile& profile, std::optional<Role> role = std::nullopt);

// SVR: fraction of robot-entity pair-times with the entity inside robot j's forward role ellipse:
// with theta_j^t = atan2(v_y, v_x + eps) of the planned velocity at t, (d_lon, d_lat) the entity
// in that heading frame and (s_lon, s_lat) the sigmas of the entity's role:
// d_lon >= 0 and (d_lon / s_lon)^2 + (d_lat / s_lat)^2 < 1.
Pooled SocialViolationRate(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                           std::optional<Role> role = std::nullopt);

// Sp-VR: fraction of planned robot states (sample, robot, t) with |v^t| > v_max.
Pooled SpeedViolationRate(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
                          double v_max);

}  // namespace sage
