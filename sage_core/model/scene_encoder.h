// Phase 1 of SAGE (SPEC section 4): layer-0 node embeddings of robots and perceived entities, L
// relation-specific HGT layers over the directed heterogeneous graph (R2N, N2R, R2R with
// self-loops, no entity-entity edges) and the context tokens C_ctx = [h_1^L .. h_|V|^L, c_G].
#pragma once

#include <torch/torch.h>

#include <array>
#include <vector>

#include "sage_core/model/model_config.h"
#include "sage_core/model/scene_batch.h"
#include "world/roles.h"

namespace sage {

// psi(b -> a) = role(b) * N_role + role(a): ordered, so reversing an edge changes the relation.
inline constexpr int RelationId(int source_role, int target_role) {
  return source_role * kNumRoles + target_role;
}

// Which parameter slot each relation id uses. Heterogeneous: one slot per relation the edge
// rule can produce (N2R psi 3, 7, 11; R2N psi 12, 13, 14; R2R psi 15 when R2R edges are on).
// Homogeneous: every relation shares slot 0. -1: the relation never occurs.
struct RelationTable {
  std::array<int, kNumRoles * kNumRoles> slot{};
  int num_slots = 0;
  bool r2r = true;
  static RelationTable Make(bool homogeneous, bool r2r_edges);
};

// The graph of a batch as the HGT layers see it.
struct HgtGraph {
  torch::Tensor robot_mask;     // [B, R] bool
  torch::Tensor entity_mask;    // [B, E] bool
  torch::Tensor entity_role;    // [B, E] int64 0..2
  torch::Tensor roles_present;  // [B, 3] float: 1 when a perceived entity of that role exists
};

class HgtLayerImpl : public torch::nn::Module {
 public:
  HgtLayerImpl(const EncoderConfig& config, const RelationTable& table);
  // h: [B, R + E, d], robots first. Returns h^l of every node.
  torch::Tensor forward(const torch::Tensor& h, const HgtGraph& graph);

  // Per relation slot and head (the head h uses columns h d_h .. (h + 1) d_h - 1).
  torch::Tensor w_q, w_k, w_v;  // [slots, d, d]
  torch::Tensor logit_bias;     // [slots, H]
  torch::Tensor gate;           // [slots, d] gamma_psi

 private:
  torch::Tensor Project(const torch::Tensor& h, const torch::Tensor& weights,
                        const torch::Tensor& slots) const;

  int64_t d_, heads_, head_dim_;
  RelationTable table_;
  // Slots used by robot targets per source role (0..2, then 3 when R2R), by entity targets per
  // their role (source robot), by robot sources per target role (0..2, then 3), and by entity
  // sources per their role (target robot).
  torch::Tensor robot_target_slots_, entity_target_slots_, robot_source_slots_,
      entity_source_slots_;
  torch::nn::Linear w_o_{nullptr};
  torch::nn::LayerNorm norm1_{nullptr}, norm2_{nullptr};
  torch::nn::Sequential ffn_{nullptr};
};
TORCH_MODULE(HgtLayer);

struct EncodedScene {
  torch::Tensor tokens;               // [B, R + E + 1, d]: node tokens (robots, entities), then c_G
  torch::Tensor mask;                 // [B, R + E + 1] bool
  std::vector<torch::Tensor> layers;  // h^0 .. h^L [B, R + E, d] when requested
};

class SceneEncoderImpl : public torch::nn::Module {
 public:
  explicit SceneEncoderImpl(const EncoderConfig& config);
  EncodedScene forward(const SceneBatch& batch, bool keep_layers = false);

  const EncoderConfig& config() const { return config_; }
  const RelationTable& relations() const { return table_; }
  std::vector<HgtLayer>& hgt_layers() { return hgt_; }

 private:
  EncoderConfig config_;
  RelationTable table_;
  torch::nn::LSTM history_lstm_{nullptr};
  torch::nn::Sequential state_mlp_{nullptr}, geometry_mlp_{nullptr}, goal_mlp_{nullptr},
      fuse_{nullptr};
  torch::nn::Embedding role_embedding_{nullptr}, control_embedding_{nullptr};
  std::vector<HgtLayer> hgt_;
  torch::nn::Linear context_projection_{nullptr};
};
TORCH_MODULE(SceneEncoder);

}  // namespace sage
