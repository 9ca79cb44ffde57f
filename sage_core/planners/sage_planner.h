// SAGE behind the project's one planner interface: a checkpointed model, N_samp guided (or
// unguided) joint samples per observation, entity predictions for every observed entity, the
// energy of every sample, and the lowest-energy (or most consistent) sample chosen for execution.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sage_core/guidance/guidance.h"
#include "sage_core/model/gemm_precision.h"
#include "sage_core/model/sage_model.h"
#include "sage_core/model/sampler.h"
#include "sage_core/planner.h"

namespace sage {

// Limits of the sampling settings (the constructors refuse values outside them): far above the
// paper's 20 samples and stride 10, low enough that a typo cannot exhaust memory.
inline constexpr int kMaxPlanSamples = 1024;
inline constexpr int kMaxPlanStride = 1000;

struct SagePlannerConfig {
  std::string checkpoint;         // path of a SAGE checkpoint
  bool guided = true;             // Phase 3 guidance at every reverse step
  bool compute_unguided = false;  // also sample unguided (same seed) into unguided_robot_samples
  int num_samples = 20;
  int stride = 10;
  bool two_stage = false;
  GuidanceConfig guidance;  // lambda, clip norms, speed cap, energy weights and switches
  // Take w_R2R from the observation's safety profile (1.5 sim, 1.0 SDD) instead of
  // guidance.weights.w_r2r.
  bool w_r2r_from_profile = true;
  // Seeds: "per_call" uses Plan's seed (the harness passes a fresh one per replanning), "fixed"
  // uses fixed_seed for every call.
  std::string seed_mode = "per_call";
  uint64_t fixed_seed = 0;
  std::string name;  // empty: "SAGE", "SAGE-unguided", "SAGE-two-stage", ...
  // Which sample is executed. "lowest_energy" (the paper's): argmin J. "consistent": argmin
  // J + consistency_weight * C, C = the mean over the horizon of sum_j |p_j^t - c_j^t|^2 (m^2),
  // c the robots' current plans (RobotObservation::current_plan; robots without one add 0).
  // Fresh samples every 0.4 s otherwise let the choice flip between passing left and right.
  // "progress": argmin J + progress_weight * P, P = the sum over robots of the mean over the
  // horizon of |p_j^t - g_j| - |p_j^0 - g_j| (m), g_j the robot's local goal (its final goal
  // without a route): near a goal, where J_goal is small for every sample, it prefers the samples
  // that close the distance over those that circle it.
  // "safe": argmin J over the samples that keep safety_margin (m) between the robots' and the
  // entities' circumscribed circles for the first kSafetySteps steps, the entities walking on at
  // their last observed velocity (and between the team's robots, as sampled), with the robots'
  // circles clear of the static obstacles; the sample that comes nearest to that when none does.
  // The model's own entity forecasts are what the guidance weighs; this check asks only what
  // physics would, so a sample the energy ranks first but that drives into a walker on her present
  // course is not executed.
  // "safe_progress": the progress rule's J + progress_weight * P over the same safe samples.
  std::string selection = "lowest_energy";
  double consistency_weight = 1.0;
  double progress_weight = 1.0;
  double safety_margin = 0.1;
  // The denoiser's projections: "float32" (the default) or "bf16" (bf16 inputs, float32 sums:
  // 2-3x faster GEMMs on CPUs with AMX or AVX-512 BF16; float32 where the CPU lacks them).
  GemmPrecision precision = GemmPrecision::kFloat32;
  // The reverse update (sampler.h): "spec" (SPEC section 5, the default) or "ddim".
  ReverseUpdate sampler = ReverseUpdate::kSpec;
  // The frame the model samples in. "world" (the paper's): world axes about the robots' mean
  // position. "goal": one frame per robot, rotated so that robot's direction to its local goal
  // is +x, the samples shared out among them (sample s in robot s / ceil(S / N_r)'s frame) and
  // rotated back; J, which is rotation invariant, then ranks them all. Augmentation trains a
  // model on every direction, but a finite model is not exactly equivariant: the shipped
  // controlled model's plans are twice as fast and kinematically cleaner heading +x as heading
  // -x (docs/EMBODIED.md), so "goal" gives every robot the frame it was checked in.
  std::string frame = "world";
  // How a robot comes to its final goal. "model" (the paper's): the model is conditioned on the
  // route's local goal, which is the final goal once less route than the lookahead remains, and
  // arrives as its training data did. "through": the goal it is conditioned on (and J_goal's)
  // stays the lookahead away, on the ray from the robot through its final goal, so the model
  // keeps its cruise to the goal and the harness's goal check stops the robot there. The
  // shipped controlled models slow to a crawl 0.6-1 m short and circle there until time runs
  // out in a quarter of their failures (docs/EMBODIED.md).
  std::string arrival = "model";
  // Breaking the freeze (the freezing-robot problem of Trautman and Krause): while a robot has
  // stalled short of its goal (robot_stall.h's test, the baselines' deadlock breaker: less than
  // 1.5 m in the last 2.8 s), the plan is chosen with stall_progress_weight * P (P as under
  // "progress", m) added to the rule's score. Where every sample meets someone, J prefers the
  // ones that stand still; a robot in a doorway's stream then waits for a gap that never comes.
  // 0 (the default): off.
  double stall_progress_weight = 0.0;
  // Turns in one-lane passages (one_lane_passage.h, the rule Social Force and ORCA keep): a robot
  // that gives way to a teammate coming the other way through a door or a gap is conditioned on
  // its give-way point instead of its local goal (and J_goal pulls it there), so that it waits
  // short of the mouth as the model arrives at a goal. Off by default: the paper's planner has no
  // such rule, and its joint samples alone let two robots meet face to face in a 1.6 m gap.
  bool passage_give_way = false;
};

// Empty for a known SagePlannerConfig::arrival, else "unknown arrival '<a>' (known: model,
// through)".
std::string ArrivalProblem(const std::string& arrival);

// The observation SagePlannerConfig::arrival "through" conditions on: each robot whose local goal
// is its final goal (or that has no local goal) and nearer than `lookahead` (m) gets as local
// goal the point `lookahead` from it on the ray through that goal; the others are unchanged.
Observation WithGoalsHeldAhead(const Observation& observation, double lookahead);

// Empty for a known SagePlannerConfig::frame, else "unknown frame '<frame>' (known: world, goal)".
std::string FrameProblem(const std::string& frame);

// The look-ahead of SagePlannerConfig::selection "safe": 5 steps, 2 s, the stretch of a plan that
// is executed or replanned before an entity's course can change much.
inline constexpr int kSafetySteps = 5;

// Empty for a known SagePlannerConfig::selection rule, else "unknown rule '<rule>' (known: ...)"
// for the reader of whichever file or option named it.
std::string SelectionRuleProblem(const std::string& rule);
// Whether a selection rule reads SagePlannerConfig::progress_weight ("progress",
// "safe_progress") or safety_margin ("safe", "safe_progress"): records carry only what it reads.
bool SelectionUsesProgressWeight(const std::string& rule);
bool SelectionUsesSafetyMargin(const std::string& rule);

nlohmann::json ToJson(const SagePlannerConfig& config);
SagePlannerConfig SagePlannerConfigFromJson(const nlohmann::json& json, const std::string& what);

class SagePlanner : public Planner {
 public:
  // Loads config.checkpoint (ModelError naming the file on any problem).
  explicit SagePlanner(SagePlannerConfig config);
  // Uses an in-memory model (tests, benchmarks); config.checkpoint is only reported.
  SagePlanner(SagePlannerConfig config, SageModel model);

  std::string Name() const override;
  // robot_samples [N_samp][R] and entity_samples [N_samp][E] in world-frame m/s: perceived
  // entities as sampled by the model, the others extrapolated at constant velocity (last
  // observed step, zero when it is not observed). sample_energy: J of each sample with its own
  // predicted perceived entities and the observation's static obstacles (J_obs, when
  // weights.use_obs), sample_energy_terms its unweighted terms. chosen: by config.selection.
  PlanSet Plan(const Observation& observation, uint64_t seed) override;

  const SagePlannerConfig& config() const { return config_; }
  SageModel& model() { return model_; }

 private:
  SagePlannerConfig config_;
  SageModel model_{nullptr};
};

}  // namespace sage
