#include "sage_core/planners/sage_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <vector>

#include "common/json_reader.h"
#include "sage_core/model/checkpoint.h"
#include "sage_core/model/model_error.h"
#include "sage_core/model/sampler.h"
#include "sage_core/model/scene_batch.h"
#include "sage_core/planners/one_lane_passage.h"
#include "sage_core/planners/robot_stall.h"
#include "world/roles.h"
#include "world/route.h"
#include "world/scenario_routes.h"

namespace sage {
namespace {

// The sampling settings are checked when the planner is made, so that bad values are bad input
// (exit 2) and not an episode that fails at its first plan.
void ValidateSampling(const SagePlannerConfig& config) {
  if (config.num_samples < 1 || config.num_samples > kMaxPlanSamples) {
    throw ModelError("SAGE planner: num_samples: must be in [1, " +
                     std::to_string(kMaxPlanSamples) + "], not " +
                     std::to_string(config.num_samples));
  }
  if (config.stride < 1 || config.stride > kMaxPlanStride) {
    throw ModelError("SAGE planner: stride: must be in [1, " + std::to_string(kMaxPlanStride) +
                     "], not " + std::to_string(config.stride));
  }
}

void ValidateSelection(const SagePlannerConfig& config) {
  if (const std::string problem = SelectionRuleProblem(config.selection); !problem.empty()) {
    throw ModelError("SAGE planner: selection: " + problem);
  }
  if (!std::isfinite(config.consistency_weight) || config.consistency_weight < 0.0 ||
      config.consistency_weight > 1e6) {
    throw ModelError("SAGE planner: consistency_weight: must be in [0, 1e6]");
  }
  if (!std::isfinite(config.progress_weight) || config.progress_weight < 0.0 ||
      config.progress_weight > 1e6) {
    throw ModelError("SAGE planner: progress_weight: must be in [0, 1e6]");
  }
  if (!std::isfinite(config.stall_progress_weight) || config.stall_progress_weight < 0.0 ||
      config.stall_progress_weight > 1e6) {
    throw ModelError("SAGE planner: stall_progress_weight: must be in [0, 1e6]");
  }
  if (!std::isfinite(config.safety_margin) || config.safety_margin < -10.0 ||
      config.safety_margin > 10.0) {
    throw ModelError("SAGE planner: safety_margin: must be in [-10, 10] m");
  }
  if (const std::string problem = FrameProblem(config.frame); !problem.empty()) {
    throw ModelError("SAGE planner: frame: " + problem);
  }
  if (const std::string problem = ArrivalProblem(config.arrival); !problem.empty()) {
    throw ModelError("SAGE planner: arrival: " + problem);
  }
}

// Samples [S, B, A, T, 2] (normalised, scene b in the frame rotated by angles[b], or world axes
// when angles is empty) as world-frame velocities [count, A, T, 2] in m/s: scene b's samples in
// turn, each rotated back, the first `count` kept.
torch::Tensor WorldVelocities(const torch::Tensor& samples, const std::vector<double>& angles,
                              double velocity_scale, int64_t count) {
  if (angles.empty()) return samples.select(1, 0) * velocity_scale;
  std::vector<torch::Tensor> groups;
  for (size_t b = 0; b < angles.size(); ++b) {
    // v_world = R(-a) v: as a row vector, v R(a) with R(a) = [[c, -s], [s, c]].
    const double c = std::cos(angles[b]), sn = std::sin(angles[b]);
    const torch::Tensor back = torch::tensor({{c, -sn}, {sn, c}}, samples.options());
    groups.push_back(torch::matmul(samples.select(1, static_cast<int64_t>(b)), back));
  }
  return (torch::cat(groups, 0).narrow(0, 0, count) * velocity_scale).contiguous();
}

// World-frame velocities [S, A, T, 2] with the rows of the robots told to stay where they are (the
// goal where they stand: the harness's robots that are done) set to zero: such a robot does not
// move, whatever the model sampled for it, so J and the plan see it standing, and a teammate's
// sample that drives into it is not ranked as if it had moved out of the way.
torch::Tensor Standing(const Observation& observation, torch::Tensor velocities) {
  for (size_t j = 0; j < observation.robots.size(); ++j) {
    const RobotObservation& r = observation.robots[j];
    if ((r.goal - r.position).norm() < 1e-9) velocities.select(1, static_cast<int64_t>(j)).zero_();
  }
  return velocities;
}

// The observation with the goals the model and J_goal see (SagePlannerConfig::passage_give_way,
// arrival), or nullopt where they are the observation's own.
std::optional<Observation> ConditionedGoals(const Observation& observation,
                                            const SagePlannerConfig& config) {
  if (!config.passage_give_way && config.arrival != "through") return std::nullopt;
  Observation out = observation;
  if (config.passage_give_way) {
    const std::vector<std::optional<Eigen::Vector2d>> give_way =
        PassageGiveWayPoints(observation, OneLanePassageRule{});
    for (size_t r = 0; r < out.robots.size(); ++r) {
      if (give_way[r]) out.robots[r].local_goal = *give_way[r];
    }
  }
  if (config.arrival == "through") {
    out = WithGoalsHeldAhead(out, LocalGoalLookahead(kRouteCruiseSpeed));
  }
  return out;
}

// C of SagePlannerConfig::selection: how far sample `sample` takes the robots from the plans they
// are executing, the mean over the horizon of the summed squared distances (m^2).
double PlanDeviation(const Observation& observation, const JointSample& sample) {
  double sum = 0.0;
  for (size_t j = 0; j < observation.robots.size() && j < sample.size(); ++j) {
    const RobotObservation& robot = observation.robots[j];
    if (robot.current_plan.size() != static_cast<size_t>(kPredSteps)) continue;
    Eigen::Vector2d p = robot.position;
    for (int t = 0; t < kPredSteps; ++t) {
      p += kStepDt * sample[j][t];
      sum += (p - robot.current_plan[t]).squaredNorm();
    }
  }
  return sum / kPredSteps;
}

// P of SagePlannerConfig::selection: how much nearer sample `sample` takes the robots to their
// local goals, the mean over the horizon of the change in distance summed over robots (m;
// negative when they close in).
double PlanProgress(const Observation& observation, const JointSample& sample) {
  double sum = 0.0;
  for (size_t j = 0; j < observation.robots.size() && j < sample.size(); ++j) {
    const RobotObservation& robot = observation.robots[j];
    const Eigen::Vector2d goal = robot.LocalOrFinalGoal();
    const double start = (robot.position - goal).norm();
    Eigen::Vector2d p = robot.position;
    for (int t = 0; t < kPredSteps; ++t) {
      p += kStepDt * sample[j][t];
      sum += (p - goal).norm() - start;
    }
  }
  return sum / kPredSteps;
}

VelocitySequence ConstantVelocity(const EntityObservation& e) {
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  if (e.valid[kObsSteps - 1] && e.valid[kObsSteps - 2]) {
    v = (e.history[kObsSteps - 1] - e.history[kObsSteps - 2]) / kStepDt;
  }
  VelocitySequence seq;
  seq.fill(v);
  return seq;
}

// The slack of SagePlannerConfig::selection "safe" (m; >= 0: safe): over the first kSafetySteps
// steps of `sample`, the smallest of the gaps between a robot's circumscribed circle and an
// entity's (the entity at its last observed velocity) or another robot's (as sampled) less
// `margin`, and between the robot's circle and the static obstacles.
double PlanSlack(const Observation& observation, const JointSample& sample, double margin) {
  const RoleTraits& robot_traits = TraitsOf(Role::kRobot);
  const double robot_radius = CircumscribedRadius(robot_traits.length, robot_traits.width);
  const size_t robots = std::min(observation.robots.size(), sample.size());
  std::vector<Eigen::Vector2d> entity_velocity, entity_position;
  std::vector<double> entity_radius;
  for (const EntityObservation& e : observation.entities) {
    if (!e.valid[kObsSteps - 1]) continue;
    entity_position.push_back(e.position());
    entity_velocity.push_back(ConstantVelocity(e)[0]);
    entity_radius.push_back(CircumscribedRadius(e.geometry.x(), e.geometry.y()));
  }
  std::vector<Eigen::Vector2d> p(robots);
  for (size_t j = 0; j < robots; ++j) p[j] = observation.robots[j].position;
  double least = std::numeric_limits<double>::infinity();
  for (int t = 0; t < kSafetySteps && t < kPredSteps; ++t) {
    for (size_t j = 0; j < robots; ++j) p[j] += kStepDt * sample[j][t];
    for (size_t j = 0; j < robots; ++j) {
      for (size_t k = 0; k < entity_position.size(); ++k) {
        const Eigen::Vector2d q = entity_position[k] + (t + 1) * kStepDt * entity_velocity[k];
        least = std::min(least, (p[j] - q).norm() - robot_radius - entity_radius[k] - margin);
      }
      for (size_t i = j + 1; i < robots; ++i) {
        least = std::min(least, (p[j] - p[i]).norm() - 2.0 * robot_radius - margin);
      }
      least = std::min(least, Clearance(observation.obstacles, p[j]) - robot_radius);
    }
  }
  return least;
}

void ReadWeights(JsonFields& f, EnergyWeights& w) {
  f.Double("w_col", w.w_col, 0.0, 1e6);
  f.Double("w_soc", w.w_soc, 0.0, 1e6);
  f.Double("w_kin", w.w_kin, 0.0, 1e6);
  f.Double("w_goal", w.w_goal, 0.0, 1e6);
  f.Double("w_obs", w.w_obs, 0.0, 1e6);
  f.Double("sigma_col", w.sigma_col, 1e-6, 1e6);
  f.Double("w_r2r", w.w_r2r, 0.0, 1e6);
  f.Bool("use_col", w.use_col);
  f.Bool("use_soc", w.use_soc);
  f.Bool("use_kin", w.use_kin);
  f.Bool("use_goal", w.use_goal);
  f.Bool("use_r2r", w.use_r2r);
  f.Bool("use_obs", w.use_obs);
}

JointSample Decode(const torch::Tensor& agents, int64_t first, int64_t count) {
  // agents: [A, T, 2] float (m/s), CPU contiguous.
  JointSample out(count);
  const auto a = agents.accessor<float, 3>();
  for (int64_t i = 0; i < count; ++i) {
    for (int t = 0; t < kPredSteps; ++t)
      out[i][t] = Eigen::Vector2d(a[first + i][t][0], a[first + i][t][1]);
  }
  return out;
}

}  // namespace

bool SelectionUsesProgressWeight(const std::string& rule) {
  return rule == "progress" || rule == "safe_progress";
}

bool SelectionUsesSafetyMargin(const std::string& rule) {
  return rule == "safe" || rule == "safe_progress";
}

std::string SelectionRuleProblem(const std::string& rule) {
  if (rule == "lowest_energy" || rule == "consistent" || rule == "progress" || rule == "safe" ||
      rule == "safe_progress") {
    return "";
  }
  return "unknown rule '" + rule +
         "' (known: lowest_energy, consistent, progress, safe, safe_progress)";
}

std::string FrameProblem(const std::string& frame) {
  if (frame == "world" || frame == "goal") return "";
  return "unknown frame '" + frame + "' (known: world, goal)";
}

std::string ArrivalProblem(const std::string& arrival) {
  if (arrival == "model" || arrival == "through") return "";
  return "unknown arrival '" + arrival + "' (known: model, through)";
}

Observation WithGoalsHeldAhead(const Observation& observation, double lookahead) {
  Observation out = observation;
  for (RobotObservation& r : out.robots) {
    if ((r.LocalOrFinalGoal() - r.goal).norm() > 1e-9) continue;  // mid-route: already ahead
    const Eigen::Vector2d to_goal = r.goal - r.position;
    const double distance = to_goal.norm();
    if (distance >= lookahead || distance < 1e-6) continue;
    r.local_goal = r.position + to_goal * (lookahead / distance);
  }
  return out;
}

nlohmann::json ToJson(const SagePlannerConfig& c) {
  const EnergyWeights& w = c.guidance.weights;
  nlohmann::json j = {{"checkpoint", c.checkpoint},
                      {"guided", c.guided},
                      {"compute_unguided", c.compute_unguided},
                      {"num_samples", c.num_samples},
                      {"stride", c.stride},
                      {"two_stage", c.two_stage},
                      {"lambda", c.guidance.lambda},
                      {"grad_clip", c.guidance.grad_clip},
                      {"step_clip", c.guidance.step_clip},
                      {"speed_cap_factor", c.guidance.speed_cap_factor},
                      {"weights",
                       {{"w_col", w.w_col},
                        {"w_soc", w.w_soc},
                        {"w_kin", w.w_kin},
                        {"w_goal", w.w_goal},
                        {"w_obs", w.w_obs},
                        {"sigma_col", w.sigma_col},
                        {"w_r2r", w.w_r2r},
                        {"use_col", w.use_col},
                        {"use_soc", w.use_soc},
                        {"use_kin", w.use_kin},
                        {"use_goal", w.use_goal},
                        {"use_r2r", w.use_r2r},
                        {"use_obs", w.use_obs}}},
                      {"w_r2r_from_profile", c.w_r2r_from_profile},
                      {"seed_mode", c.seed_mode},
                      {"fixed_seed", c.fixed_seed},
                      {"name", c.name},
                      {"selection", c.selection},
                      {"consistency_weight", c.consistency_weight},
                      {"progress_weight", c.progress_weight}};
  // Written only when not the default, so that records of float32 runs keep their keys.
  if (SelectionUsesSafetyMargin(c.selection)) j["safety_margin"] = c.safety_margin;
  if (c.precision != GemmPrecision::kFloat32) j["precision"] = ToString(c.precision);
  if (c.sampler != ReverseUpdate::kSpec) j["sampler"] = ToString(c.sampler);
  if (c.frame != "world") j["frame"] = c.frame;
  if (c.arrival != "model") j["arrival"] = c.arrival;
  if (c.stall_progress_weight > 0.0) j["stall_progress_weight"] = c.stall_progress_weight;
  if (c.passage_give_way) j["passage_give_way"] = true;
  if (c.guidance.autograd) j["guidance_autograd"] = true;
  return j;
}

SagePlannerConfig SagePlannerConfigFromJson(const nlohmann::json& json, const std::string& what) {
  SagePlannerConfig c;
  JsonFields f(json, what, "");
  f.String("checkpoint", c.checkpoint);
  f.Bool("guided", c.guided);
  f.Bool("compute_unguided", c.compute_unguided);
  f.Int("num_samples", c.num_samples, 1, 10000);
  f.Int("stride", c.stride, 1, 10000);
  f.Bool("two_stage", c.two_stage);
  f.Double("lambda", c.guidance.lambda, 0.0, 1e6);
  f.Double("grad_clip", c.guidance.grad_clip, 0.0, 1e9);
  f.Double("step_clip", c.guidance.step_clip, 0.0, 1e9);
  f.Double("speed_cap_factor", c.guidance.speed_cap_factor, 1e-6, 1e6);
  if (const auto& w = f.Object("weights"); !w.is_null()) {
    JsonFields wf(w, what, "weights");
    ReadWeights(wf, c.guidance.weights);
    wf.RejectUnknown();
  }
  f.Bool("w_r2r_from_profile", c.w_r2r_from_profile);
  f.String("seed_mode", c.seed_mode);
  if (c.seed_mode != "per_call" && c.seed_mode != "fixed") {
    f.Fail("seed_mode", "unknown seed mode '" + c.seed_mode + "' (known: per_call, fixed)");
  }
  f.UInt64("fixed_seed", c.fixed_seed);
  f.String("name", c.name);
  f.String("selection", c.selection);
  f.Double("consistency_weight", c.consistency_weight, 0.0, 1e6);
  f.Double("progress_weight", c.progress_weight, 0.0, 1e6);
  f.Double("stall_progress_weight", c.stall_progress_weight, 0.0, 1e6);
  f.Bool("passage_give_way", c.passage_give_way);
  f.Bool("guidance_autograd", c.guidance.autograd);
  f.Double("safety_margin", c.safety_margin, -10.0, 10.0);
  if (const std::string problem = SelectionRuleProblem(c.selection); !problem.empty()) {
    f.Fail("selection", problem);
  }
  f.String("frame", c.frame);
  if (const std::string problem = FrameProblem(c.frame); !problem.empty()) {
    f.Fail("frame", problem);
  }
  f.String("arrival", c.arrival);
  if (const std::string problem = ArrivalProblem(c.arrival); !problem.empty()) {
    f.Fail("arrival", problem);
  }
  std::string precision = ToString(c.precision);
  f.String("precision", precision);
  if (const std::string problem = GemmPrecisionProblem(precision); !problem.empty()) {
    f.Fail("precision", problem);
  }
  c.precision = ParseGemmPrecision(precision, what);
  std::string sampler = ToString(c.sampler);
  f.String("sampler", sampler);
  if (const std::string problem = ReverseUpdateProblem(sampler); !problem.empty()) {
    f.Fail("sampler", problem);
  }
  c.sampler = ParseReverseUpdate(sampler, what);
  f.RejectUnknown();
  return c;
}

SagePlanner::SagePlanner(SagePlannerConfig config) : config_(std::move(config)) {
  if (config_.checkpoint.empty()) throw ModelError("SAGE planner: no checkpoint given");
  ValidateSampling(config_);
  ValidateSelection(config_);
  model_ = LoadCheckpoint(config_.checkpoint).model;
  model_->eval();
}

SagePlanner::SagePlanner(SagePlannerConfig config, SageModel model)
    : config_(std::move(config)), model_(std::move(model)) {
  ValidateSampling(config_);
  ValidateSelection(config_);
  model_->eval();
}

std::string SagePlanner::Name() const {
  if (!config_.name.empty()) return config_.name;
  std::string name = config_.guided ? "SAGE" : "SAGE-unguided";
  if (config_.two_stage) name += "-two-stage";
  if (!model_->config().encoder.r2r_edges) name += "-no-r2r";
  if (model_->config().encoder.homogeneous) name += "-homogeneous";
  return name;
}

PlanSet SagePlanner::Plan(const Observation& observation, uint64_t seed) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const ModelConfig& mc = model_->config();
  const std::optional<Observation> regoaled = ConditionedGoals(observation, config_);
  const Observation& conditioned = regoaled ? *regoaled : observation;
  // World axes, or one goal frame per robot (SagePlannerConfig::frame); the energy below is
  // computed in world axes either way.
  const SceneBatch batch = BuildSceneBatch(conditioned, mc);
  const std::vector<double> angles =
      config_.frame == "goal" ? GoalFrameAngles(conditioned) : std::vector<double>{};
  const SceneBatch framed =
      angles.empty() ? SceneBatch{} : BuildSceneBatch(conditioned, mc, angles);
  const SceneBatch& sampled = angles.empty() ? batch : framed;
  const int64_t frames = std::max<int64_t>(1, static_cast<int64_t>(angles.size()));
  SamplerOptions options;
  options.num_samples = static_cast<int>((config_.num_samples + frames - 1) / frames);
  options.stride = config_.stride;
  options.guided = config_.guided;
  options.two_stage = config_.two_stage;
  options.guidance = config_.guidance;
  options.precision = config_.precision;
  options.update = config_.sampler;
  if (config_.w_r2r_from_profile) options.guidance.weights.w_r2r = observation.profile.w_r2r;
  // The final energies are computed here rather than by the sampler, so that every term is kept.
  options.compute_energy = false;
  const uint64_t effective_seed = config_.seed_mode == "fixed" ? config_.fixed_seed : seed;
  const SampleOutput out = SampleScenes(model_, sampled, options, effective_seed);

  PlanSet plan;
  const int64_t S = config_.num_samples, R = batch.max_robots;
  const int num_robots = batch.num_robots[0];
  const std::vector<int>& perceived = batch.perceived[0];
  const torch::Tensor world_velocities = Standing(
      observation, WorldVelocities(out.samples, angles, mc.norm.velocity_scale, S));  // m/s
  const torch::Tensor velocities = world_velocities.to(torch::kCPU).contiguous();
  std::vector<VelocitySequence> extrapolated(observation.entities.size());
  std::vector<int> slot_of_entity(observation.entities.size(), -1);
  for (size_t k = 0; k < perceived.size(); ++k) slot_of_entity[perceived[k]] = static_cast<int>(k);
  for (size_t i = 0; i < observation.entities.size(); ++i) {
    if (slot_of_entity[i] < 0) extrapolated[i] = ConstantVelocity(observation.entities[i]);
  }
  const Clock::time_point energy_start = Clock::now();
  EnergyTerms terms;
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor& scene = world_velocities;
    terms = ComputeEnergy(RepeatRows(batch.energy, S), scene.narrow(1, 0, R),
                          scene.narrow(1, R, batch.max_entities), options.guidance.weights);
  }
  auto cpu = [](const torch::Tensor& t) { return t.to(torch::kCPU).to(torch::kFloat64); };
  const torch::Tensor energy = cpu(terms.total);
  const torch::Tensor by_term = torch::stack(
      {cpu(terms.col), cpu(terms.soc), cpu(terms.kin), cpu(terms.goal), cpu(terms.obs)}, 1);
  const auto term_a = by_term.accessor<double, 2>();
  const double energy_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - energy_start).count();
  for (int64_t s = 0; s < S; ++s) {
    const torch::Tensor agents = velocities[s];
    plan.robot_samples.push_back(Decode(agents, 0, num_robots));
    const JointSample perceived_samples = Decode(agents, R, static_cast<int64_t>(perceived.size()));
    JointSample entities(observation.entities.size());
    for (size_t i = 0; i < observation.entities.size(); ++i) {
      entities[i] = slot_of_entity[i] >= 0 ? perceived_samples[slot_of_entity[i]] : extrapolated[i];
    }
    plan.entity_samples.push_back(std::move(entities));
    plan.sample_energy.push_back(energy[s].item<double>());
    plan.sample_energy_terms.push_back(
        {term_a[s][0], term_a[s][1], term_a[s][2], term_a[s][3], term_a[s][4]});
  }
  const bool consistent = config_.selection == "consistent";
  const bool safe = SelectionUsesSafetyMargin(config_.selection);
  const bool progress = SelectionUsesProgressWeight(config_.selection);
  std::vector<double> score = plan.sample_energy;
  // The rule's own term, C or P, added to J with its weight.
  std::vector<double> term(S, 0.0);
  const double weight = consistent ? config_.consistency_weight : config_.progress_weight;
  for (int64_t s = 0; s < S && (consistent || progress); ++s) {
    term[s] = consistent ? PlanDeviation(observation, plan.robot_samples[s])
                         : PlanProgress(conditioned, plan.robot_samples[s]);
    score[s] += weight * term[s];
  }
  const bool stalled =
      config_.stall_progress_weight > 0.0 &&
      std::any_of(observation.robots.begin(), observation.robots.end(),
                  [&](const RobotObservation& r) {
                    return RobotStalled(r, StallTest{}, observation.profile.d_goal);
                  });
  for (int64_t s = 0; s < S && stalled; ++s) {
    score[s] += config_.stall_progress_weight * PlanProgress(conditioned, plan.robot_samples[s]);
  }
  int best = 0;
  int safe_count = 0;
  if (safe) {
    std::vector<double> slack(S);
    for (int64_t s = 0; s < S; ++s) {
      slack[s] = PlanSlack(observation, plan.robot_samples[s], config_.safety_margin);
      safe_count += slack[s] >= 0.0 ? 1 : 0;
    }
    for (int s = 1; s < static_cast<int>(S); ++s) {
      const bool better = safe_count > 0
                              ? slack[s] >= 0.0 && (slack[best] < 0.0 || score[s] < score[best])
                              : slack[s] > slack[best];
      if (better) best = s;
    }
  } else {
    for (int s = 1; s < static_cast<int>(S); ++s) {
      if (score[s] < score[best]) best = s;
    }
  }
  plan.chosen_sample = best;
  plan.chosen = plan.robot_samples[best];
  char text[200];
  if (safe) {
    std::snprintf(text, sizeof(text), "lowest J + %.3g P = %.4g + %.4g of %d safe of %d %s samples",
                  progress ? weight : 0.0, plan.sample_energy[best], term[best], safe_count,
                  static_cast<int>(S), config_.guided ? "guided" : "unguided");
    if (safe_count == 0) {
      std::snprintf(text, sizeof(text), "largest clearance (none of %d %s samples safe), J=%.4g",
                    static_cast<int>(S), config_.guided ? "guided" : "unguided",
                    plan.sample_energy[best]);
    }
  } else if (consistent || progress) {
    std::snprintf(text, sizeof(text), "lowest J + %.3g %s = %.4g + %.4g of %d %s samples", weight,
                  consistent ? "C" : "P", plan.sample_energy[best], term[best], static_cast<int>(S),
                  config_.guided ? "guided" : "unguided");
  } else {
    std::snprintf(text, sizeof(text), "lowest energy J=%.4g of %d %s samples",
                  plan.sample_energy[best], static_cast<int>(S),
                  config_.guided ? "guided" : "unguided");
  }
  plan.choice = text;
  if (stalled) {
    std::snprintf(text, sizeof(text), ", a robot stalled: + %.3g P", config_.stall_progress_weight);
    plan.choice += text;
  }
  plan.timing.encoder_ms = out.encoder_ms;
  plan.timing.denoiser_ms = out.denoiser_ms;
  plan.timing.guidance_ms = out.guidance_ms + energy_ms;

  if (config_.compute_unguided && config_.guided) {
    SamplerOptions unguided = options;
    unguided.guided = false;
    unguided.compute_energy = false;
    const SampleOutput u = SampleScenes(model_, sampled, unguided, effective_seed);
    const torch::Tensor uv =
        Standing(observation, WorldVelocities(u.samples, angles, mc.norm.velocity_scale, S))
            .to(torch::kCPU)
            .contiguous();
    for (int64_t s = 0; s < S; ++s)
      plan.unguided_robot_samples.push_back(Decode(uv[s], 0, num_robots));
  }
  plan.timing.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return plan;
}

}  // namespace sage
