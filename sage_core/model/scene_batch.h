// Padded batch tensors of one or more scenes: the encoder inputs (normalised, scene frame), the
// diffusion target S_out with its masks, and the physical context of the guidance energy.
// Agent order in every [.., A, ..] tensor: the robots first, then the perceived entities.
#pragma once

#include <torch/torch.h>

#include <Eigen/Core>
#include <vector>

#include "sage_core/data/window.h"
#include "sage_core/guidance/energy.h"
#include "sage_core/model/model_config.h"
#include "sage_core/observation.h"

namespace sage {

// Per-step features of an entity history: scene-frame position, velocity over the step (zero
// for the first step and across invalid steps), valid flag.
inline constexpr int kHistoryFeatures = 5;

struct SceneBatch {
  int64_t num_scenes = 0;
  int64_t max_robots = 0;
  int64_t max_entities = 0;  // at least 1: a scene without perceived entities has a masked slot

  // Encoder inputs. Positions are (p - origin) / position_scale in the scene frame (origin =
  // the robots' mean current position, world axes, no rotation); velocities / velocity_scale;
  // geometry (length, width) / geometry_scale.
  torch::Tensor robot_state;      // [B, R, 4] x, y, vx, vy
  torch::Tensor robot_goal;       // [B, R, 2] (g - p0) / position_scale, g by encoder.goal_input
  torch::Tensor robot_geometry;   // [B, R, 2]
  torch::Tensor robot_mask;       // [B, R] bool
  torch::Tensor entity_history;   // [B, E, 8, kHistoryFeatures]
  torch::Tensor entity_geometry;  // [B, E, 2]
  torch::Tensor entity_role;      // [B, E] int64, 0..2 (padding: 0)
  torch::Tensor entity_mask;      // [B, E] bool
  torch::Tensor agent_role;       // [B, A] int64, robots 3
  torch::Tensor agent_mask;       // [B, A] bool

  // S_out: future velocities / velocity_scale, zero where invalid; a step is valid when the
  // positions at both of its ends are (robots always, padding never).
  bool has_target = false;
  torch::Tensor target;       // [B, A, 12, 2]
  torch::Tensor target_mask;  // [B, A, 12] bool

  // Guidance energy context in scene-frame metres (the energy is translation invariant).
  bool has_energy = false;
  EnergyContext energy;

  std::vector<Eigen::Vector2d> origin;      // world position of each scene frame's origin
  std::vector<std::vector<int>> perceived;  // per scene: observation entity index of each slot
  std::vector<int> num_robots;              // per scene

  int64_t num_agents() const { return max_robots + max_entities; }
};

struct SceneBatchOptions {
  bool with_target = true;   // needs SceneWindow::truth
  bool with_energy = false;  // all scenes must share one safety profile
  // Training augmentation: rotate scene b about its origin by rotations[b] radians (positions,
  // velocities, goals, headings). Empty: no rotation.
  std::vector<double> rotations;
};

// Throws ModelError naming the window (source and frame) for non-finite values, a scene
// without robots or an entity with the robot role.
SceneBatch BuildSceneBatch(const std::vector<const SceneWindow*>& windows,
                           const ModelConfig& config, const SceneBatchOptions& options = {});

// One planning observation: encoder inputs and energy context, no target.
SceneBatch BuildSceneBatch(const Observation& observation, const ModelConfig& config);

// The same observation once per angle, scene b rotated about the robots' mean position by
// rotations[b] radians (positions, velocities, goals, headings, obstacles): one plan sampled in
// several frames (SagePlannerConfig::frame).
SceneBatch BuildSceneBatch(const Observation& observation, const ModelConfig& config,
                           const std::vector<double>& rotations);

// The rotation (rad) of each robot's goal frame: minus the angle of its local goal (its final goal
// without a route) seen from its position, or of its heading when it stands on that goal. The
// frames SagePlannerConfig::frame "goal" samples in and TrainConfig::augment_frame "goal" trains
// in.
std::vector<double> GoalFrameAngles(const Observation& observation);

// The energy context with every row repeated `times` times, sample-major (row s * B + b).
EnergyContext RepeatRows(const EnergyContext& context, int64_t times);

}  // namespace sage
