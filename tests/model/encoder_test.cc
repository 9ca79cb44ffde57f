#include <gtest/gtest.h>

#include "model_test_util.h"
#include "sage_core/model/scene_encoder.h"
#include "sage_core/model/synthetic_windows.h"

namespace sage {
namespace {

constexpr double kRoundOff = 1e-6;

using testing::SmallConfig;

// One robot, entities 0..2 PHA and entity 3 HNAA, all perceived.
SceneWindow MixedWindow(int robots = 1) {
  SyntheticOptions options;
  options.num_windows = 1;
  options.robots = robots;
  options.entities = 4;
  options.seed = 5;
  SceneWindow w = MakeSyntheticWindows(options).front();
  for (int i = 0; i < 4; ++i) {
    w.observation.entities[i].role = i == 3 ? Role::kHnaa : Role::kPha;
    w.observation.entities[i].valid.fill(true);
  }
  return w;
}

EncodedScene Encode(SceneEncoder& encoder, const SceneWindow& w, const ModelConfig& c) {
  torch::NoGradGuard no_grad;
  return encoder->forward(BuildSceneBatch({&w}, c), /*keep_layers=*/true);
}

// Max |difference| of node `node` at layer `layer` between two encodings.
double Diff(const EncodedScene& a, const EncodedScene& b, int layer, int node) {
  return (a.layers[layer][0][node] - b.layers[layer][0][node]).abs().max().item<double>();
}

TEST(RelationTest, RelationIdsAreOrderedAndSelectDifferentSlots) {
  const int robot = RoleId(Role::kRobot), pha = RoleId(Role::kPha);
  EXPECT_EQ(RelationId(robot, pha), 12);  // R2N robot -> PHA
  EXPECT_EQ(RelationId(pha, robot), 3);   // N2R PHA -> robot
  const RelationTable t = RelationTable::Make(false, true);
  EXPECT_EQ(t.num_slots, 7);
  EXPECT_NE(t.slot[RelationId(robot, pha)], t.slot[RelationId(pha, robot)]);
  EXPECT_EQ(t.slot[RelationId(pha, pha)], -1);  // no entity-entity edges
  EXPECT_GE(t.slot[RelationId(robot, robot)], 0);
  EXPECT_EQ(RelationTable::Make(false, false).slot[RelationId(robot, robot)], -1);
  const RelationTable h = RelationTable::Make(true, true);
  EXPECT_EQ(h.num_slots, 1);
  EXPECT_EQ(h.slot[RelationId(robot, pha)], h.slot[RelationId(pha, robot)]);
}

TEST(EncoderTest, PerturbingOneRelationChangesOnlyItsTargets) {
  const ModelConfig c = SmallConfig();
  torch::manual_seed(3);
  SceneEncoder encoder(c.encoder);
  const SceneWindow w = MixedWindow();
  const EncodedScene before = Encode(encoder, w, c);
  const RelationTable& t = encoder->relations();
  const int robot = RoleId(Role::kRobot), pha = RoleId(Role::kPha);
  // Nodes: 0 robot, 1..3 PHA, 4 HNAA (perceived order is by distance, so look roles up).
  const SceneBatch batch = BuildSceneBatch({&w}, c);
  std::vector<int> pha_nodes, hnaa_nodes;
  for (int k = 0; k < 4; ++k) {
    (batch.entity_role[0][k].item<int64_t>() == pha ? pha_nodes : hnaa_nodes).push_back(1 + k);
  }
  ASSERT_EQ(pha_nodes.size(), 3u);
  ASSERT_EQ(hnaa_nodes.size(), 1u);
  {
    torch::NoGradGuard no_grad;
    encoder->hgt_layers()[0]->w_v[t.slot[RelationId(robot, pha)]].add_(0.5);  // R2N robot->PHA
  }
  const EncodedScene r2n = Encode(encoder, w, c);
  for (int node : pha_nodes) EXPECT_GT(Diff(before, r2n, 1, node), 1e-4) << node;
  // Untouched targets may differ by float rounding (BLAS blocks the batched products over all
  // nodes), four orders of magnitude below what a real edge does.
  EXPECT_LT(Diff(before, r2n, 1, 0), kRoundOff);              // the robot receives no R2N edge
  EXPECT_LT(Diff(before, r2n, 1, hnaa_nodes[0]), kRoundOff);  // HNAA uses robot->HNAA
  {
    torch::NoGradGuard no_grad;
    encoder->hgt_layers()[0]->w_v[t.slot[RelationId(robot, pha)]].sub_(0.5);
    encoder->hgt_layers()[0]->w_k[t.slot[RelationId(pha, robot)]].add_(0.5);  // N2R PHA->robot
  }
  const EncodedScene n2r = Encode(encoder, w, c);
  EXPECT_GT(Diff(before, n2r, 1, 0), 1e-4);
  for (int node = 1; node <= 4; ++node) EXPECT_LT(Diff(before, n2r, 1, node), kRoundOff) << node;
}

TEST(EncoderTest, EntityWithoutEdgeToAnotherReachesItOnlyThroughARobot) {
  const ModelConfig c = SmallConfig();
  torch::manual_seed(4);
  SceneEncoder encoder(c.encoder);
  SceneWindow w = MixedWindow();
  const EncodedScene before = Encode(encoder, w, c);
  const SceneBatch batch = BuildSceneBatch({&w}, c);
  const int moved = batch.perceived[0][0];  // the nearest entity, node 1
  for (auto& p : w.observation.entities[moved].history) p += Eigen::Vector2d(0.3, -0.2);
  const EncodedScene after = Encode(encoder, w, c);
  EXPECT_GT(Diff(before, after, 0, 1), 1e-4);  // its own embedding moves
  EXPECT_GT(Diff(before, after, 1, 0), 1e-4);  // the robot hears it at layer 1 (N2R)
  for (int node = 2; node <= 4; ++node) {
    EXPECT_LT(Diff(before, after, 1, node), kRoundOff) << node;  // no entity-entity edge
    EXPECT_GT(Diff(before, after, 2, node), 1e-6) << node;       // two hops via the robot
  }
}

TEST(EncoderTest, R2ROffRemovesRobotRobotInfluence) {
  for (bool r2r : {true, false}) {
    ModelConfig c = SmallConfig();
    c.encoder.r2r_edges = r2r;
    torch::manual_seed(6);
    SceneEncoder encoder(c.encoder);
    SceneWindow w = MixedWindow(/*robots=*/2);
    w.observation.entities.clear();  // robots only: R2R is the only possible path
    w.truth.entity_future.clear();
    w.truth.entity_future_valid.clear();
    const EncodedScene before = Encode(encoder, w, c);
    w.observation.robots[1].goal += Eigen::Vector2d(2.0, 1.0);
    const EncodedScene after = Encode(encoder, w, c);
    EXPECT_GT(Diff(before, after, 0, 1), 1e-4);
    const double robot0 = Diff(before, after, c.encoder.layers, 0);
    if (r2r) {
      EXPECT_GT(robot0, 1e-4);
    } else {
      EXPECT_EQ(robot0, 0.0);
      // Without R2R and entities a robot has no incoming edge: still finite.
      EXPECT_TRUE(torch::isfinite(after.tokens).all().item<bool>());
    }
  }
}

TEST(EncoderTest, PaddingDoesNotChangeRealNodes) {
  const ModelConfig c = SmallConfig();
  torch::manual_seed(7);
  SceneEncoder encoder(c.encoder);
  SyntheticOptions options;
  options.num_windows = 2;
  options.robots = 1;
  options.entities = 3;
  std::vector<SceneWindow> w = MakeSyntheticWindows(options);
  options.robots = 2;
  options.entities = 6;
  options.seed = 9;
  w.push_back(MakeSyntheticWindows(options).front());
  torch::NoGradGuard no_grad;
  const EncodedScene alone = encoder->forward(BuildSceneBatch({&w[0]}, c));
  const EncodedScene padded = encoder->forward(BuildSceneBatch({&w[0], &w[2]}, c));
  // Scene 0 alone: [robot, e1, e2, e3, c_G]; padded: [robot, pad, e1..e3, pad, pad, pad, c_G].
  const int64_t R = 2, E = 6;
  ASSERT_EQ(padded.tokens.size(1), R + E + 1);
  auto close = [](const torch::Tensor& a, const torch::Tensor& b) {
    return torch::allclose(a, b, 1e-5, 1e-5);
  };
  EXPECT_TRUE(close(alone.tokens[0][0], padded.tokens[0][0]));
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(close(alone.tokens[0][1 + k], padded.tokens[0][R + k]));
  EXPECT_TRUE(close(alone.tokens[0][4], padded.tokens[0][R + E]));  // c_G
  EXPECT_FALSE(padded.mask[0][1].item<bool>());
  EXPECT_NEAR(padded.tokens[0][R + E].norm().item<double>(), 1.0, 1e-5);  // l2-normalised
}

}  // namespace
}  // namespace sage
