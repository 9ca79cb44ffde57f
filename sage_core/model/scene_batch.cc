#include "sage_core/model/scene_batch.h"

#include <cmath>
#include <string>

#include "sage_core/guidance/energy_context.h"
#include "sage_core/model/model_error.h"
#include "sage_core/model/perception.h"
#include "world/roles.h"

namespace sage {
namespace {

struct SceneSource {
  const Observation* observation = nullptr;
  const GroundTruth* truth = nullptr;  // null when there is no target
  std::string name;                    // for error messages
};

bool Finite(const Eigen::Vector2d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

void Require(bool ok, const SceneSource& source, const std::string& what) {
  if (!ok) throw ModelError(source.name + ": " + what);
}

void CheckScene(const SceneSource& s) {
  const Observation& o = *s.observation;
  Require(!o.robots.empty(), s, "scene has no robots");
  for (size_t j = 0; j < o.robots.size(); ++j) {
    const RobotObservation& r = o.robots[j];
    const std::string name = "robots[" + std::to_string(j) + "]";
    Require(Finite(r.position), s, name + ".position is not finite");
    Require(Finite(r.velocity), s, name + ".velocity is not finite");
    Require(std::isfinite(r.heading), s, name + ".heading is not finite");
    Require(Finite(r.goal), s, name + ".goal is not finite");
    Require(!r.local_goal || Finite(*r.local_goal), s, name + ".local_goal is not finite");
    Require(Finite(r.geometry) && r.geometry.minCoeff() >= 0.0, s,
            name + ".geometry must be finite and non-negative");
  }
  for (size_t i = 0; i < o.entities.size(); ++i) {
    const EntityObservation& e = o.entities[i];
    const std::string name = "entities[" + std::to_string(i) + "]";
    Require(e.role != Role::kRobot, s, name + ".role is robot (robots belong in robots)");
    Require(Finite(e.geometry) && e.geometry.minCoeff() >= 0.0, s,
            name + ".geometry must be finite and non-negative");
    for (int t = 0; t < kObsSteps; ++t) {
      Require(Finite(e.history[t]), s, name + ".history[" + std::to_string(t) + "] is not finite");
    }
  }
  if (s.truth != nullptr) {
    Require(s.truth->robot_future.size() == o.robots.size(), s,
            "truth.robot_future has " + std::to_string(s.truth->robot_future.size()) +
                " entries for " + std::to_string(o.robots.size()) + " robots");
    Require(s.truth->entity_future.size() == o.entities.size() &&
                s.truth->entity_future_valid.size() == o.entities.size(),
            s, "truth.entity_future does not have one entry per entity");
    for (const auto& future : s.truth->robot_future) {
      for (const auto& p : future) Require(Finite(p), s, "truth.robot_future is not finite");
    }
    for (size_t i = 0; i < o.entities.size(); ++i) {
      for (int t = 0; t < kPredSteps; ++t) {
        if (s.truth->entity_future_valid[i][t]) {
          Require(Finite(s.truth->entity_future[i][t]), s, "truth.entity_future is not finite");
        }
      }
    }
  }
}

Eigen::Matrix2d Rotation(double angle) {
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}

SceneBatch Build(const std::vector<SceneSource>& sources, const ModelConfig& config,
                 const SceneBatchOptions& options) {
  const int64_t B = static_cast<int64_t>(sources.size());
  if (B == 0) throw ModelError("scene batch: no scenes");
  if (!options.rotations.empty() && static_cast<int64_t>(options.rotations.size()) != B) {
    throw ModelError("scene batch: rotations must have one angle per scene");
  }
  SceneBatch batch;
  batch.num_scenes = B;
  batch.perceived.resize(B);
  batch.origin.resize(B);
  batch.num_robots.resize(B);
  int64_t R = 1, E = 1;
  for (int64_t b = 0; b < B; ++b) {
    CheckScene(sources[b]);
    const Observation& o = *sources[b].observation;
    batch.perceived[b] = PerceivedEntities(o, config.perception);
    batch.num_robots[b] = static_cast<int>(o.robots.size());
    R = std::max<int64_t>(R, o.robots.size());
    E = std::max<int64_t>(E, batch.perceived[b].size());
  }
  batch.max_robots = R;
  batch.max_entities = E;
  const int64_t A = R + E;
  const int T = kPredSteps;
  const double ps = 1.0 / config.norm.position_scale;
  const double vs = 1.0 / config.norm.velocity_scale;
  const double gs = 1.0 / config.norm.geometry_scale;

  std::vector<float> robot_state(B * R * 4, 0.f), robot_goal(B * R * 2, 0.f),
      robot_geom(B * R * 2, 0.f), entity_hist(B * E * kObsSteps * kHistoryFeatures, 0.f),
      entity_geom(B * E * 2, 0.f), target(B * A * T * 2, 0.f);
  std::vector<int64_t> entity_role(B * E, 0), agent_role(B * A, 0);
  std::vector<uint8_t> robot_mask(B * R, 0), entity_mask(B * E, 0), agent_mask(B * A, 0),
      target_mask(B * A * T, 0);
  // Energy context (scene-frame metres).
  std::vector<float> e_rp0(B * R * 2, 0.f), e_rth(B * R, 0.f), e_rgoal(B * R * 2, 0.f),
      e_rrad(B * R, 0.f), e_ep0(B * E * 2, 0.f), e_erad(B * E, 0.f), e_esig(B * E * 2, 1.f);
  std::vector<std::vector<Obstacle>> e_obstacles(B);  // in the scene frame

  for (int64_t b = 0; b < B; ++b) {
    const SceneSource& src = sources[b];
    const Observation& o = *src.observation;
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();
    for (const auto& r : o.robots) origin += r.position;
    origin /= static_cast<double>(o.robots.size());
    batch.origin[b] = origin;
    const double angle = options.rotations.empty() ? 0.0 : options.rotations[b];
    const Eigen::Matrix2d rot = Rotation(angle);
    auto frame = [&](const Eigen::Vector2d& p) -> Eigen::Vector2d { return rot * (p - origin); };
    for (Obstacle ob : o.obstacles) {
      ob.center = frame(ob.center);
      ob.yaw += angle;
      e_obstacles[b].push_back(ob);
    }

    for (int64_t j = 0; j < static_cast<int64_t>(o.robots.size()); ++j) {
      const RobotObservation& r = o.robots[j];
      const Eigen::Vector2d p = frame(r.position);
      const Eigen::Vector2d v = rot * r.velocity;
      const Eigen::Vector2d g =
          frame(config.encoder.goal_input == "local" ? r.LocalOrFinalGoal() : r.goal);
      float* st = &robot_state[(b * R + j) * 4];
      st[0] = p.x() * ps;
      st[1] = p.y() * ps;
      st[2] = v.x() * vs;
      st[3] = v.y() * vs;
      robot_goal[(b * R + j) * 2] = (g.x() - p.x()) * ps;
      robot_goal[(b * R + j) * 2 + 1] = (g.y() - p.y()) * ps;
      robot_geom[(b * R + j) * 2] = r.geometry.x() * gs;
      robot_geom[(b * R + j) * 2 + 1] = r.geometry.y() * gs;
      robot_mask[b * R + j] = 1;
      agent_role[b * A + j] = RoleId(Role::kRobot);
      agent_mask[b * A + j] = 1;
      e_rp0[(b * R + j) * 2] = p.x();
      e_rp0[(b * R + j) * 2 + 1] = p.y();
      e_rth[b * R + j] = static_cast<float>(r.heading + angle);
      e_rgoal[(b * R + j) * 2] = g.x();
      e_rgoal[(b * R + j) * 2 + 1] = g.y();
      e_rrad[b * R + j] = CircumscribedRadius(r.geometry.x(), r.geometry.y());
      if (src.truth != nullptr) {
        Eigen::Vector2d prev = r.position;
        for (int t = 0; t < T; ++t) {
          const Eigen::Vector2d& next = src.truth->robot_future[j][t];
          const Eigen::Vector2d vel = rot * (next - prev) / kStepDt;
          float* out = &target[((b * A + j) * T + t) * 2];
          out[0] = vel.x() * vs;
          out[1] = vel.y() * vs;
          target_mask[(b * A + j) * T + t] = 1;
          prev = next;
        }
      }
    }
    const std::vector<int>& perceived = batch.perceived[b];
    for (int64_t k = 0; k < static_cast<int64_t>(perceived.size()); ++k) {
      const EntityObservation& e = o.entities[perceived[k]];
      const int64_t slot = b * E + k;
      for (int t = 0; t < kObsSteps; ++t) {
        const Eigen::Vector2d p = frame(e.history[t]);
        float* f = &entity_hist[(slot * kObsSteps + t) * kHistoryFeatures];
        f[0] = p.x() * ps;
        f[1] = p.y() * ps;
        if (t > 0 && e.valid[t] && e.valid[t - 1]) {
          const Eigen::Vector2d v = rot * (e.history[t] - e.history[t - 1]) / kStepDt;
          f[2] = v.x() * vs;
          f[3] = v.y() * vs;
        }
        f[4] = e.valid[t] ? 1.f : 0.f;
      }
      entity_geom[slot * 2] = e.geometry.x() * gs;
      entity_geom[slot * 2 + 1] = e.geometry.y() * gs;
      entity_role[slot] = RoleId(e.role);
      entity_mask[slot] = 1;
      const int64_t a = b * A + R + k;
      agent_role[a] = RoleId(e.role);
      agent_mask[a] = 1;
      const Eigen::Vector2d p0 = frame(e.position());
      e_ep0[slot * 2] = p0.x();
      e_ep0[slot * 2 + 1] = p0.y();
      e_erad[slot] = CircumscribedRadius(e.geometry.x(), e.geometry.y());
      const RoleTraits& traits = TraitsOf(e.role);
      e_esig[slot * 2] = traits.sigma_lon;
      e_esig[slot * 2 + 1] = traits.sigma_lat;
      if (src.truth != nullptr) {
        const auto& future = src.truth->entity_future[perceived[k]];
        const auto& valid = src.truth->entity_future_valid[perceived[k]];
        Eigen::Vector2d prev = e.position();
        bool prev_valid = true;  // the entity is observed at t = 0
        for (int t = 0; t < T; ++t) {
          if (valid[t] && prev_valid) {
            const Eigen::Vector2d vel = rot * (future[t] - prev) / kStepDt;
            float* out = &target[(a * T + t) * 2];
            out[0] = vel.x() * vs;
            out[1] = vel.y() * vs;
            target_mask[a * T + t] = 1;
          }
          prev = future[t];
          prev_valid = valid[t];
        }
      }
    }
  }

  auto f32 = [](std::vector<float>& v, std::vector<int64_t> shape) {
    return torch::from_blob(v.data(), shape, torch::kFloat32).clone();
  };
  auto i64 = [](std::vector<int64_t>& v, std::vector<int64_t> shape) {
    return torch::from_blob(v.data(), shape, torch::kInt64).clone();
  };
  auto mask = [](std::vector<uint8_t>& v, std::vector<int64_t> shape) {
    return torch::from_blob(v.data(), shape, torch::kUInt8).to(torch::kBool);
  };
  batch.robot_state = f32(robot_state, {B, R, 4});
  batch.robot_goal = f32(robot_goal, {B, R, 2});
  batch.robot_geometry = f32(robot_geom, {B, R, 2});
  batch.robot_mask = mask(robot_mask, {B, R});
  batch.entity_history = f32(entity_hist, {B, E, kObsSteps, kHistoryFeatures});
  batch.entity_geometry = f32(entity_geom, {B, E, 2});
  batch.entity_role = i64(entity_role, {B, E});
  batch.entity_mask = mask(entity_mask, {B, E});
  batch.agent_role = i64(agent_role, {B, A});
  batch.agent_mask = mask(agent_mask, {B, A});
  batch.has_target = options.with_target;
  if (options.with_target) {
    batch.target = f32(target, {B, A, T, 2});
    batch.target_mask = mask(target_mask, {B, A, T});
  }
  if (options.with_energy) {
    for (int64_t b = 1; b < B; ++b) {
      if (sources[b].observation->profile.name != sources[0].observation->profile.name) {
        throw ModelError(sources[b].name + ": safety profile '" +
                         sources[b].observation->profile.name + "' differs from '" +
                         sources[0].observation->profile.name + "' of the batch");
      }
    }
    EnergyContext& c = batch.energy;
    c.robot_p0 = f32(e_rp0, {B, R, 2});
    c.robot_theta0 = f32(e_rth, {B, R});
    c.robot_goal = f32(e_rgoal, {B, R, 2});
    c.robot_radius = f32(e_rrad, {B, R});
    c.robot_mask = batch.robot_mask;
    c.entity_p0 = f32(e_ep0, {B, E, 2});
    c.entity_radius = f32(e_erad, {B, E});
    c.entity_sigma = f32(e_esig, {B, E, 2});
    c.entity_mask = batch.entity_mask;
    SetObstacles(c, e_obstacles, torch::kFloat32);
    c.profile = sources[0].observation->profile;
    c.dt = kStepDt;
    batch.has_energy = true;
  }
  return batch;
}

}  // namespace

SceneBatch BuildSceneBatch(const std::vector<const SceneWindow*>& windows,
                           const ModelConfig& config, const SceneBatchOptions& options) {
  std::vector<SceneSource> sources;
  sources.reserve(windows.size());
  for (const SceneWindow* w : windows) {
    std::string name = "window " + (w->source.empty() ? std::string("(unnamed)") : w->source) +
                       " frame " + std::to_string(w->frame);
    sources.push_back({&w->observation, options.with_target ? &w->truth : nullptr, name});
  }
  return Build(sources, config, options);
}

SceneBatch BuildSceneBatch(const Observation& observation, const ModelConfig& config) {
  SceneBatchOptions options;
  options.with_target = false;
  options.with_energy = true;
  return Build({{&observation, nullptr, "observation"}}, config, options);
}

SceneBatch BuildSceneBatch(const Observation& observation, const ModelConfig& config,
                           const std::vector<double>& rotations) {
  SceneBatchOptions options;
  options.with_target = false;
  options.with_energy = true;
  options.rotations = rotations;
  const std::vector<SceneSource> sources(rotations.size(), {&observation, nullptr, "observation"});
  return Build(sources, config, options);
}

std::vector<double> GoalFrameAngles(const Observation& observation) {
  std::vector<double> angles;
  for (const RobotObservation& r : observation.robots) {
    const Eigen::Vector2d d = r.LocalOrFinalGoal() - r.position;
    angles.push_back(d.norm() > 1e-6 ? -std::atan2(d.y(), d.x()) : -r.heading);
  }
  return angles;
}

EnergyContext RepeatRows(const EnergyContext& c, int64_t times) {
  auto rep = [times](const torch::Tensor& t) {
    std::vector<int64_t> reps(t.dim(), 1);
    reps[0] = times;
    return t.repeat(reps);
  };
  EnergyContext out;
  out.robot_p0 = rep(c.robot_p0);
  out.robot_theta0 = rep(c.robot_theta0);
  out.robot_goal = rep(c.robot_goal);
  out.robot_radius = rep(c.robot_radius);
  out.robot_mask = rep(c.robot_mask);
  out.entity_p0 = rep(c.entity_p0);
  out.entity_radius = rep(c.entity_radius);
  out.entity_sigma = rep(c.entity_sigma);
  out.entity_mask = rep(c.entity_mask);
  if (c.obstacle_geometry.defined()) {
    out.obstacle_geometry = rep(c.obstacle_geometry);
    out.obstacle_mask = rep(c.obstacle_mask);
  }
  out.profile = c.profile;
  out.dt = c.dt;
  return out;
}

}  // namespace sage
