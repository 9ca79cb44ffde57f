#include "sage_core/metrics/open_loop.h"

#include "sage_core/metrics/displacement.h"
#include "sage_core/metrics/energy_metric.h"
#include "sage_core/metrics/safety.h"

namespace sage {
namespace {

constexpr std::array<Role, 3> kEntityRoles = {Role::kPha, Role::kHnaa, Role::kSsaa};

}  // namespace

MetricSettings MetricSettings::ForProfile(const SafetyProfile& profile) {
  MetricSettings s;
  s.profile = profile;
  s.energy_weights.w_r2r = profile.w_r2r;
  return s;
}

void RoleMetrics::Merge(const RoleMetrics& o) {
  ade.Merge(o.ade);
  fde.Merge(o.fde);
  cr.Merge(o.cr);
  md.Merge(o.md);
  pir.Merge(o.pir);
  svr.Merge(o.svr);
  count.Merge(o.count);
}

void OpenLoopMetrics::Merge(const OpenLoopMetrics& o) {
  for (auto [mine, theirs] :
       std::array<std::pair<Pooled*, const Pooled*>, 16>{{{&r_ade, &o.r_ade},
                                                          {&r_fde, &o.r_fde},
                                                          {&e_ade, &o.e_ade},
                                                          {&e_fde, &o.e_fde},
                                                          {&goal_fde, &o.goal_fde},
                                                          {&goal_sr, &o.goal_sr},
                                                          {&cr, &o.cr},
                                                          {&r2e_cr, &o.r2e_cr},
                                                          {&r2r_cr, &o.r2r_cr},
                                                          {&pir, &o.pir},
                                                          {&svr, &o.svr},
                                                          {&sp_vr, &o.sp_vr},
                                                          {&md, &o.md},
                                                          {&r2e_md, &o.r2e_md},
                                                          {&r2r_md, &o.r2r_md},
                                                          {&energy, &o.energy}}}) {
    mine->Merge(*theirs);
  }
  for (size_t k = 0; k < by_role.size(); ++k) by_role[k].Merge(o.by_role[k]);
  scenes += o.scenes;
}

const std::vector<std::string>& MetricNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"R-ADE", "R-FDE",  "Goal-FDE", "Goal-SR", "E-ADE",  "E-FDE",
                                  "CR",    "R2E-CR", "R2R-CR",   "MD",      "R2E-MD", "R2R-MD",
                                  "PIR",   "SVR",    "Sp-VR",    "Energy"};
    for (const Role role : kEntityRoles) {
      const std::string prefix(TraitsOf(role).name);
      for (const char* m : {"-ADE", "-FDE", "-CR", "-MD", "-PIR", "-SVR", "-Count"}) {
        n.push_back(prefix + m);
      }
    }
    n.push_back("Scenes");
    return n;
  }();
  return names;
}

std::map<std::string, double> OpenLoopMetrics::ToMap() const {
  std::map<std::string, double> m = {
      {"R-ADE", r_ade.Value()},     {"R-FDE", r_fde.Value()},   {"Goal-FDE", goal_fde.Value()},
      {"Goal-SR", goal_sr.Value()}, {"E-ADE", e_ade.Value()},   {"E-FDE", e_fde.Value()},
      {"CR", cr.Value()},           {"R2E-CR", r2e_cr.Value()}, {"R2R-CR", r2r_cr.Value()},
      {"MD", md.Value()},           {"R2E-MD", r2e_md.Value()}, {"R2R-MD", r2r_md.Value()},
      {"PIR", pir.Value()},         {"SVR", svr.Value()},       {"Sp-VR", sp_vr.Value()},
      {"Energy", energy.Value()},   {"Scenes", scenes}};
  for (const Role role : kEntityRoles) {
    const RoleMetrics& r = by_role[RoleId(role)];
    const std::string prefix(TraitsOf(role).name);
    m[prefix + "-ADE"] = r.ade.Value();
    m[prefix + "-FDE"] = r.fde.Value();
    m[prefix + "-CR"] = r.cr.Value();
    m[prefix + "-MD"] = r.md.Value();
    m[prefix + "-PIR"] = r.pir.Value();
    m[prefix + "-SVR"] = r.svr.Value();
    m[prefix + "-Count"] = r.count.Value();
  }
  return m;
}

OpenLoopMetrics EvaluateOpenLoop(const SceneWindow& window,
                                 const std::vector<JointSample>& robot_samples,
                                 const std::vector<JointSample>& entity_samples,
                                 const MetricSettings& settings) {
  const SafetyProfile& p = settings.profile;
  OpenLoopMetrics m;
  m.r_ade = RobotAde(window, robot_samples);
  m.r_fde = RobotFde(window, robot_samples);
  m.goal_fde = GoalFde(window, robot_samples);
  m.goal_sr = GoalSuccessRate(window, robot_samples, p.d_goal);
  m.e_ade = EntityAde(window, entity_samples);
  m.e_fde = EntityFde(window, entity_samples);
  m.r2e_cr = R2ECollisionRate(window, robot_samples, p);
  m.r2r_cr = R2RCollisionRate(window, robot_samples, p);
  m.cr = m.r2e_cr;
  m.cr.Merge(m.r2r_cr);
  m.md = MinDistance(window, robot_samples, p);
  m.r2e_md = R2EMinDistance(window, robot_samples, p);
  m.r2r_md = R2RMinDistance(window, robot_samples, p);
  m.pir = PersonalIntrusionRate(window, robot_samples, p);
  m.svr = SocialViolationRate(window, robot_samples);
  m.sp_vr = SpeedViolationRate(window, robot_samples, p.v_max);
  if (settings.compute_energy) {
    m.energy = EnergyMetric(window, robot_samples, settings.energy_weights, p);
  }
  for (const Role role : kEntityRoles) {
    RoleMetrics& r = m.by_role[RoleId(role)];
    r.ade = EntityAde(window, entity_samples, role);
    r.fde = EntityFde(window, entity_samples, role);
    r.cr = R2ECollisionRate(window, robot_samples, p, role);
    r.md = R2EMinDistance(window, robot_samples, p, role);
    r.pir = PersonalIntrusionRate(window, robot_samples, p, role);
    r.svr = SocialViolationRate(window, robot_samples, role);
    double n = 0.0;
    for (const EntityObservation& e : window.observation.entities) n += e.role == role ? 1.0 : 0.0;
    r.count.Add(n);
  }
  m.scenes = 1.0;
  return m;
}

}  // namespace sage
