// Hyper-parameters of the SAGE network (HGT encoder, joint denoiser, DDPM schedule), the
// perception rule and the normalisation constants: everything a checkpoint must carry to
// rebuild the model and its inputs. Read from and written to JSON with strict field checks.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace sage {

// Phase 1 (SPEC section 4): d, H, L are the paper's; the feature widths are this project's.
struct EncoderConfig {
  int d = 128;
  int heads = 4;
  int layers = 2;
  int ffn_mult = 2;          // rho's GELU FFN is d -> ffn_mult d -> d
  int lstm_hidden = 64;      // LSTM(history) and MLP_state widths (the motion slot of Phi_fuse)
  int embed_dim = 16;        // Emb_role, Emb_ctrl and MLP_geom widths
  int goal_dim = 32;         // MLP_goal width
  bool homogeneous = false;  // ablation: one shared relation type, no role embedding
  bool r2r_edges = true;     // variant switch: robot-robot edges (with self-loops)
  // The goal g of MLP_goal(g - p^0) and of J_goal: "final" (the paper's, the robot's assigned
  // goal) or "local" (RobotObservation::local_goal, the route point one horizon ahead that the
  // harness and the simulated training windows give; the final goal where there is none, as in
  // recorded data). A goal 15 m away says little about the next 4.8 s; the local one is where
  // the robot should be at their end. Checkpoints without the field were trained on "final".
  std::string goal_input = "final";
};

// Phase 2 denoiser: four pre-LN layers of temporal, agent-wise and cross attention + FFN.
struct DenoiserConfig {
  int d = 64;
  int heads = 4;
  int layers = 4;
  int ffn_mult = 2;
  int level_embed = 64;  // sinusoidal features of the diffusion level k
};

// DDPM schedule: "cosine" (Nichol and Dhariwal 2021, offset s, betas clipped at beta_max) or
// "linear" (beta_min .. beta_max).
struct DiffusionConfig {
  int steps = 100;  // K
  std::string schedule = "cosine";
  double cosine_offset = 0.008;
  double beta_min = 1e-4;  // linear only
  double beta_max = 0.2;
};

// Perceived entities O_N^0 (SPEC section 4): entity i is perceived when some robot is within
// R_i = min(sensing_range, pha_radius + max(0, r_i - r_PHA) + speed_horizon * max(0, |v_i| -
// walking_speed)), r_i its circumscribed radius, r_PHA that of the 0.5 x 0.5 pedestrian and
// |v_i| its speed over the last observed step. The nearest max_entities are kept.
struct PerceptionConfig {
  double pha_radius = 3.6;      // Hall: social/public zone boundary
  double speed_horizon = 1.0;   // seconds of travel above walking speed added to the radius
  double walking_speed = 1.3;   // m/s
  double sensing_range = 10.0;  // m
  int max_entities = 64;
};

// Network inputs are in the scene frame (origin at the robots' mean current position, world
// axes, no rotation) divided by position_scale; velocities (inputs and the target S_out) are
// divided by velocity_scale, the RMS of the training set's future velocity components.
struct Normalisation {
  double position_scale = 5.0;  // m
  double velocity_scale = 1.0;  // m/s
  double geometry_scale = 2.0;  // m
  double sample_clip = 5.0;     // |S_hat| clamp in normalised units during sampling
};

struct ModelConfig {
  EncoderConfig encoder;
  DenoiserConfig denoiser;
  DiffusionConfig diffusion;
  PerceptionConfig perception;
  Normalisation norm;
};

nlohmann::json ToJson(const ModelConfig& config);
// Missing fields keep their defaults; an unknown field, a wrong type or an out-of-range value
// throws ModelError "<what>: field 'encoder.d' ...".
ModelConfig ModelConfigFromJson(const nlohmann::json& json, const std::string& what);
void ValidateModelConfig(const ModelConfig& config, const std::string& what);

// The first field (dotted path) where two configs differ, empty when they are equal.
std::string FirstConfigDifference(const nlohmann::json& a, const nlohmann::json& b,
                                  const std::string& prefix = "");

}  // namespace sage
