// All open-loop metrics of one scene (the paper's tables, SPEC section 7) in pooled form, their
// accumulation over scenes, the role-wise entity breakdown and a flat name -> value table.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "sage_core/data/window.h"
#include "sage_core/guidance/energy.h"
#include "sage_core/metrics/pooled.h"
#include "sage_core/plan.h"
#include "world/safety_profile.h"

namespace sage {

struct MetricSettings {
  SafetyProfile profile;         // d_safe, v_max, d_goal, personal_radius, kinematic limits
  EnergyWeights energy_weights;  // J of the Energy metric: SPEC defaults
  bool compute_energy = true;

  // The profile's thresholds and SPEC default weights with w_R2R = profile.w_r2r.
  static MetricSettings ForProfile(const SafetyProfile& profile);
};

// Role-wise entity diagnostics (the paper's SDD role-wise table) for one of PHA, HNAA, SSAA.
struct RoleMetrics {
  Pooled ade, fde;          // E-ADE / E-FDE of the entities of this role
  Pooled cr, md, pir, svr;  // R2E-CR / R2E-MD / PIR / SVR restricted to this role's entities
  Pooled count;             // entities of this role per scene (count 1 per scene, every scene)

  void Merge(const RoleMetrics& other);
};

struct OpenLoopMetrics {
  // Best of N, pooled over agents.
  Pooled r_ade, r_fde, e_ade, e_fde, goal_fde, goal_sr;
  // Mean over all samples, pooled over pair-times / states.
  Pooled cr, r2e_cr, r2r_cr, pir, svr, sp_vr;
  // One value per scene (mean over samples), pooled over scenes.
  Pooled md, r2e_md, r2r_md, energy;
  std::array<RoleMetrics, 3> by_role;  // indexed by RoleId: PHA, HNAA, SSAA
  double scenes = 0.0;

  void Merge(const OpenLoopMetrics& other);

  // Every name of MetricNames() -> its value (NaN where nothing was pooled).
  std::map<std::string, double> ToMap() const;
};

// The table columns in the paper's order: R-ADE, R-FDE, Goal-FDE, Goal-SR, E-ADE, E-FDE, CR,
// R2E-CR, R2R-CR, MD, R2E-MD, R2R-MD, PIR, SVR, Sp-VR, Energy, then <role>-ADE, -FDE, -CR, -MD,
// -PIR, -SVR, -Count for PHA, HNAA, SSAA, then Scenes.
const std::vector<std::string>& MetricNames();

// Every metric of one scene. robot_samples [sample][robot]; entity_samples [sample][entity] or
// empty when the planner predicts no entities (E-ADE / E-FDE then stay undefined). Throws
// std::invalid_argument on samples that do not match the window.
OpenLoopMetrics EvaluateOpenLoop(const SceneWindow& window,
                                 const std::vector<JointSample>& robot_samples,
                                 const std::vector<JointSample>& entity_samples,
                                 const MetricSettings& settings);

// Pools scenes: fractions over all pair-times (or robot states), per-agent metrics over all
// agents, MD and Energy over scenes.
class OpenLoopAccumulator {
 public:
  explicit OpenLoopAccumulator(MetricSettings settings) : settings_(std::move(settings)) {}

  void Add(const SceneWindow& window, const std::vector<JointSample>& robot_samples,
           const std::vector<JointSample>& entity_samples) {
    total_.Merge(EvaluateOpenLoop(window, robot_samples, entity_samples, settings_));
  }
  void Add(const OpenLoopMetrics& scene) { total_.Merge(scene); }

  const OpenLoopMetrics& total() const { return total_; }
  std::map<std::string, double> ToMap() const { return total_.ToMap(); }

 private:
  MetricSettings settings_;
  OpenLoopMetrics total_;
};

}  // namespace sage
