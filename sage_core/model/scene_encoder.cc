#include "sage_core/model/scene_encoder.h"

#include <cmath>

#include "sage_core/model/attention.h"

namespace sage {
namespace {

namespace F = torch::nn::functional;

constexpr int kRobotRole = 3;  // RoleId(Role::kRobot)
constexpr int kEntityRoles = 3;

torch::nn::Sequential Mlp(int64_t in, int64_t hidden, int64_t out) {
  return torch::nn::Sequential(torch::nn::Linear(in, hidden), torch::nn::GELU(),
                               torch::nn::Linear(hidden, out));
}

torch::Tensor SlotTensor(const RelationTable& table, const std::vector<int>& relations) {
  std::vector<int64_t> slots;
  for (int psi : relations) slots.push_back(table.slot[psi]);
  return torch::tensor(slots, torch::kInt64);
}

}  // namespace

RelationTable RelationTable::Make(bool homogeneous, bool r2r_edges) {
  RelationTable t;
  t.slot.fill(-1);
  t.r2r = r2r_edges;
  std::vector<int> occurring;
  for (int s = 0; s < kEntityRoles; ++s) occurring.push_back(RelationId(s, kRobotRole));  // N2R
  for (int r = 0; r < kEntityRoles; ++r) occurring.push_back(RelationId(kRobotRole, r));  // R2N
  if (r2r_edges) occurring.push_back(RelationId(kRobotRole, kRobotRole));                 // R2R
  for (int psi : occurring) t.slot[psi] = homogeneous ? 0 : t.num_slots++;
  if (homogeneous) t.num_slots = 1;
  return t;
}

HgtLayerImpl::HgtLayerImpl(const EncoderConfig& config, const RelationTable& table)
    : d_(config.d), heads_(config.heads), head_dim_(config.d / config.heads), table_(table) {
  const int64_t S = table.num_slots;
  const double bound = 1.0 / std::sqrt(static_cast<double>(d_));
  w_q = register_parameter("w_q", torch::empty({S, d_, d_}).uniform_(-bound, bound));
  w_k = register_parameter("w_k", torch::empty({S, d_, d_}).uniform_(-bound, bound));
  w_v = register_parameter("w_v", torch::empty({S, d_, d_}).uniform_(-bound, bound));
  logit_bias = register_parameter("logit_bias", torch::zeros({S, heads_}));
  gate = register_parameter("gate", torch::zeros({S, d_}));
  const int rr = RelationId(kRobotRole, kRobotRole);
  std::vector<int> robot_target, entity_target, robot_source, entity_source;
  for (int s = 0; s < kEntityRoles; ++s) robot_target.push_back(RelationId(s, kRobotRole));
  for (int r = 0; r < kEntityRoles; ++r) entity_target.push_back(RelationId(kRobotRole, r));
  robot_source = entity_target;  // a robot source feeds entity targets of each role ...
  entity_source = robot_target;  // ... and an entity source feeds robot targets
  if (table.r2r) {
    robot_target.push_back(rr);
    robot_source.push_back(rr);
  }
  robot_target_slots_ = SlotTensor(table, robot_target);
  entity_target_slots_ = SlotTensor(table, entity_target);
  robot_source_slots_ = SlotTensor(table, robot_source);
  entity_source_slots_ = SlotTensor(table, entity_source);
  w_o_ = register_module("w_o", torch::nn::Linear(d_, d_));
  norm1_ = register_module("norm1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d_})));
  norm2_ = register_module("norm2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d_})));
  ffn_ = register_module("ffn", Mlp(d_, config.ffn_mult * d_, d_));
}

torch::Tensor HgtLayerImpl::Project(const torch::Tensor& h, const torch::Tensor& weights,
                                    const torch::Tensor& slots) const {
  const int64_t n = slots.size(0);
  const torch::Tensor w =
      weights.index_select(0, slots.to(weights.device())).permute({1, 0, 2}).reshape({d_, n * d_});
  return torch::matmul(h, w).view({h.size(0), h.size(1), n, heads_, head_dim_});
}

torch::Tensor HgtLayerImpl::forward(const torch::Tensor& h, const HgtGraph& graph) {
  const int64_t B = h.size(0), R = graph.robot_mask.size(1), E = graph.entity_mask.size(1);
  const int64_t H = heads_, dh = head_dim_;
  const double scale = 1.0 / std::sqrt(static_cast<double>(dh));
  const torch::Device device = h.device();
  const torch::Tensor hR = h.narrow(1, 0, R), hE = h.narrow(1, R, E);
  const torch::Tensor role = graph.entity_role;
  const torch::Tensor role_flat = role.reshape({-1});

  // Robot nodes project once per relation they take part in; entity nodes once per entity
  // role, keeping the projection of their own role.
  const torch::Tensor QR = Project(hR, w_q, robot_target_slots_);  // [B, R, 3(+1), H, dh]
  const torch::Tensor KR = Project(hR, w_k, robot_source_slots_);
  const torch::Tensor VR = Project(hR, w_v, robot_source_slots_);
  const torch::Tensor own_role = role.view({B, E, 1, 1, 1}).expand({B, E, 1, H, dh});
  const torch::Tensor QE = Project(hE, w_q, entity_target_slots_).gather(2, own_role).squeeze(2);
  const torch::Tensor KE = Project(hE, w_k, entity_source_slots_).gather(2, own_role).squeeze(2);
  const torch::Tensor VE = Project(hE, w_v, entity_source_slots_).gather(2, own_role).squeeze(2);

  // Robot targets. N2R logits under each source role, then the entity's own role.
  torch::Tensor e_re = torch::matmul(QR.narrow(2, 0, kEntityRoles).permute({0, 2, 3, 1, 4}),
                                     KE.permute({0, 2, 3, 1}).unsqueeze(1));  // [B,3,H,R,E]
  e_re = e_re.gather(1, role.view({B, 1, 1, 1, E}).expand({B, 1, H, R, E})).squeeze(1);
  const torch::Tensor n2r_bias = logit_bias.index_select(0, entity_source_slots_.to(device))
                                     .index_select(0, role_flat)
                                     .view({B, E, H})
                                     .permute({0, 2, 1})
                                     .unsqueeze(2);  // [B, H, 1, E]
  e_re = e_re * scale + n2r_bias;
  torch::Tensor robot_logits, robot_keys, robot_values;
  if (table_.r2r) {
    const int rr_slot = table_.slot[RelationId(kRobotRole, kRobotRole)];
    const torch::Tensor e_rr = torch::matmul(QR.select(2, kEntityRoles).permute({0, 2, 1, 3}),
                                             KR.select(2, kEntityRoles).permute({0, 2, 3, 1})) *
                                   scale +
                               logit_bias[rr_slot].view({1, H, 1, 1});
    robot_logits = torch::cat({e_rr, e_re}, -1);
    robot_keys = torch::cat({graph.robot_mask, graph.entity_mask}, 1);
    robot_values = torch::cat({VR.select(2, kEntityRoles), VE}, 1).permute({0, 2, 1, 3});
  } else {
    robot_logits = e_re;
    robot_keys = graph.entity_mask;
    robot_values = VE.permute({0, 2, 1, 3});
  }
  const torch::Tensor robot_alpha =
      MaskedSoftmax(robot_logits, robot_keys.view({B, 1, 1, robot_keys.size(1)}));
  const torch::Tensor mR = torch::matmul(robot_alpha, robot_values);  // [B, H, R, dh]

  // Entity targets: R2N from every robot, under the relation of the entity's role.
  torch::Tensor e_er = torch::matmul(QE.permute({0, 2, 1, 3}).unsqueeze(1),
                                     KR.narrow(2, 0, kEntityRoles).permute({0, 2, 3, 4, 1}));
  e_er = e_er.gather(1, role.view({B, 1, 1, E, 1}).expand({B, 1, H, E, R})).squeeze(1);
  const torch::Tensor r2n_bias = logit_bias.index_select(0, entity_target_slots_.to(device))
                                     .index_select(0, role_flat)
                                     .view({B, E, H})
                                     .permute({0, 2, 1})
                                     .unsqueeze(3);  // [B, H, E, 1]
  e_er = e_er * scale + r2n_bias;
  const torch::Tensor entity_alpha = MaskedSoftmax(e_er, graph.robot_mask.view({B, 1, 1, R}));
  torch::Tensor mE = torch::matmul(entity_alpha.unsqueeze(1),
                                   VR.narrow(2, 0, kEntityRoles).permute({0, 2, 3, 1, 4}));
  mE = mE.gather(1, role.view({B, 1, 1, E, 1}).expand({B, 1, H, E, dh})).squeeze(1);

  // Gates: sigmoid of the mean gamma over the relation types present at the target.
  const torch::Tensor n2r_gate = gate.index_select(0, entity_source_slots_.to(device));  // [3, d]
  torch::Tensor gate_sum = graph.roles_present.matmul(n2r_gate);                         // [B, d]
  torch::Tensor gate_count = graph.roles_present.sum(1, true);
  if (table_.r2r) {
    gate_sum = gate_sum + gate[table_.slot[RelationId(kRobotRole, kRobotRole)]];
    gate_count = gate_count + 1.0;
  }
  const torch::Tensor eta_R = torch::sigmoid(gate_sum / gate_count.clamp_min(1.0)).unsqueeze(1);
  const torch::Tensor eta_E = torch::sigmoid(gate.index_select(0, entity_target_slots_.to(device))
                                                 .index_select(0, role_flat)
                                                 .view({B, E, d_}));

  const torch::Tensor message = torch::cat({mR.permute({0, 2, 1, 3}).reshape({B, R, d_}) * eta_R,
                                            mE.permute({0, 2, 1, 3}).reshape({B, E, d_}) * eta_E},
                                           1);
  const torch::Tensor x = norm1_(h + w_o_(message));
  return norm2_(x + ffn_->forward(x));
}

SceneEncoderImpl::SceneEncoderImpl(const EncoderConfig& config)
    : config_(config), table_(RelationTable::Make(config.homogeneous, config.r2r_edges)) {
  const int64_t motion = config.lstm_hidden, embed = config.embed_dim, goal = config.goal_dim;
  history_lstm_ = register_module(
      "history_lstm",
      torch::nn::LSTM(torch::nn::LSTMOptions(kHistoryFeatures, motion).batch_first(true)));
  state_mlp_ = register_module("state_mlp", Mlp(4, motion, motion));
  geometry_mlp_ = register_module("geometry_mlp", Mlp(2, embed, embed));
  goal_mlp_ = register_module("goal_mlp", Mlp(2, goal, goal));
  role_embedding_ = register_module("role_embedding", torch::nn::Embedding(kNumRoles, embed));
  control_embedding_ = register_module("control_embedding", torch::nn::Embedding(2, embed));
  const int64_t fused = motion + 3 * embed + goal;
  fuse_ = register_module(
      "fuse", torch::nn::Sequential(torch::nn::LayerNorm(torch::nn::LayerNormOptions({fused})),
                                    torch::nn::Linear(fused, config.d), torch::nn::GELU(),
                                    torch::nn::Linear(config.d, config.d)));
  for (int l = 0; l < config.layers; ++l) {
    hgt_.push_back(register_module("hgt" + std::to_string(l), HgtLayer(config, table_)));
  }
  context_projection_ =
      register_module("context_projection", torch::nn::Linear(config.d, config.d));
}

EncodedScene SceneEncoderImpl::forward(const SceneBatch& batch, bool keep_layers) {
  const int64_t B = batch.num_scenes, R = batch.max_robots, E = batch.max_entities;
  const torch::Device device = batch.robot_state.device();
  auto long_full = [&](std::vector<int64_t> shape, int64_t value) {
    return torch::full(shape, value, torch::TensorOptions().dtype(torch::kInt64).device(device));
  };

  // Layer 0. Both node types fill the same slots of Phi_fuse's input:
  // [motion | Emb_ctrl | Emb_role | MLP_geom | MLP_goal].
  const auto lstm =
      history_lstm_->forward(batch.entity_history.reshape({B * E, kObsSteps, kHistoryFeatures}));
  const torch::Tensor h_n = std::get<0>(std::get<1>(lstm));  // [1, B E, hidden]
  const torch::Tensor motion_E = h_n.select(0, h_n.size(0) - 1).view({B, E, -1});
  const torch::Tensor motion_R = state_mlp_->forward(batch.robot_state);
  torch::Tensor role_R = role_embedding_(long_full({B, R}, kRobotRole));
  torch::Tensor role_E = role_embedding_(batch.entity_role);
  if (config_.homogeneous) {
    role_R = torch::zeros_like(role_R);
    role_E = torch::zeros_like(role_E);
  }
  const torch::Tensor ctrl_R = control_embedding_(long_full({B, R}, 1));
  const torch::Tensor ctrl_E = control_embedding_(long_full({B, E}, 0));
  const torch::Tensor geom_R = geometry_mlp_->forward(batch.robot_geometry);
  const torch::Tensor geom_E = geometry_mlp_->forward(batch.entity_geometry);
  const torch::Tensor goal_R = goal_mlp_->forward(batch.robot_goal);
  const torch::Tensor goal_E = goal_mlp_->forward(
      torch::zeros({B, E, 2}, torch::TensorOptions().dtype(torch::kFloat32).device(device)));
  const torch::Tensor features =
      torch::cat({torch::cat({motion_R, ctrl_R, role_R, geom_R, goal_R}, -1),
                  torch::cat({motion_E, ctrl_E, role_E, geom_E, goal_E}, -1)},
                 1);
  torch::Tensor h = fuse_->forward(features);  // [B, R + E, d]

  HgtGraph graph;
  graph.robot_mask = batch.robot_mask;
  graph.entity_mask = batch.entity_mask;
  graph.entity_role = batch.entity_role;
  graph.roles_present =
      (F::one_hot(batch.entity_role, kEntityRoles) * batch.entity_mask.unsqueeze(-1))
          .amax(1)
          .to(torch::kFloat32);

  EncodedScene out;
  if (keep_layers) out.layers.push_back(h);
  for (HgtLayer& layer : hgt_) {
    h = layer->forward(h, graph);
    if (keep_layers) out.layers.push_back(h);
  }
  const torch::Tensor node_mask = torch::cat({batch.robot_mask, batch.entity_mask}, 1);
  const torch::Tensor weights = node_mask.to(torch::kFloat32).unsqueeze(-1);
  const torch::Tensor pooled = (h * weights).sum(1) / weights.sum(1).clamp_min(1.0);
  const torch::Tensor c_G =
      F::normalize(context_projection_(pooled), F::NormalizeFuncOptions().dim(-1).eps(1e-6));
  out.tokens = torch::cat({h, c_G.unsqueeze(1)}, 1);
  out.mask = torch::cat(
      {node_mask, torch::ones({B, 1}, torch::TensorOptions().dtype(torch::kBool).device(device))},
      1);
  return out;
}

}  // namespace sage
