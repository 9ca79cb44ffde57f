#include <gtest/gtest.h>

#include "model_test_util.h"
#include "sage_core/model/sage_model.h"
#include "sage_core/model/synthetic_windows.h"
#include "sage_core/model/trainer.h"

namespace sage {
namespace {

using testing::SmallConfig;

class DiffusionLossTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::manual_seed(17);
    model_ = SageModel(SmallConfig());
    model_->eval();
    SyntheticOptions options;
    options.num_windows = 4;
    options.robots = 2;
    options.entities = 5;
    windows_ = MakeSyntheticWindows(options);
    batch_ =
        BuildSceneBatch({&windows_[0], &windows_[1], &windows_[2], &windows_[3]}, model_->config());
    torch::manual_seed(5);
    level_ = torch::tensor({2, 30, 61, 100}, torch::kInt64);
    noise_ = torch::randn(batch_.target.sizes());
  }
  double Loss(double robot_weight) {
    torch::NoGradGuard no_grad;
    return model_->DiffusionLoss(batch_, level_, noise_, robot_weight).item<double>();
  }
  // Valid (agent, step) entries in the robots' rows and in the entities' rows.
  std::pair<double, double> Counts() const {
    const torch::Tensor mask = batch_.target_mask.to(torch::kFloat64);
    const double robots = mask.slice(1, 0, batch_.max_robots).sum().item<double>();
    return {robots, mask.sum().item<double>() - robots};
  }

  SageModel model_{nullptr};
  std::vector<SceneWindow> windows_;
  SceneBatch batch_;
  torch::Tensor level_, noise_;
};

TEST_F(DiffusionLossTest, RobotWeightMakesAWeightedMeanOfRobotAndEntityEntries) {
  const auto [n_r, n_e] = Counts();
  ASSERT_GT(n_r, 0.0);
  ASSERT_GT(n_e, 0.0);
  // L(w) = (w S_r + S_e) / (2 (w n_r + n_e)) with S_r, S_e the robots' and the entities' sums
  // of squared errors: two weights give S_r and S_e, which must predict a third.
  const double l1 = Loss(1.0), l3 = Loss(3.0);
  // 2 l1 (n_r + n_e) = S_r + S_e; 2 l3 (3 n_r + n_e) = 3 S_r + S_e.
  const double a = 2.0 * l1 * (n_r + n_e), b = 2.0 * l3 * (3.0 * n_r + n_e);
  const double s_r = (b - a) / 2.0, s_e = a - s_r;
  ASSERT_GT(s_r, 0.0);
  ASSERT_GT(s_e, 0.0);
  const double predicted = (7.0 * s_r + s_e) / (2.0 * (7.0 * n_r + n_e));
  EXPECT_NEAR(Loss(7.0), predicted, 1e-5 * predicted);
  // The robots' own mean differs from the entities' here, so the weight really moves the loss.
  EXPECT_GT(std::abs(s_r / n_r - s_e / n_e), 1e-3 * (s_r + s_e) / (n_r + n_e));
  EXPECT_GT(std::abs(Loss(7.0) - l1), 1e-4 * l1);
}

TEST_F(DiffusionLossTest, WeightOneIsThePlainMeanBitForBit) {
  torch::NoGradGuard no_grad;
  const torch::Tensor plain = model_->DiffusionLoss(batch_, level_, noise_);
  EXPECT_TRUE(torch::equal(plain, model_->DiffusionLoss(batch_, level_, noise_, 1.0)));
}

TEST(TrainConfigTest, RobotLossWeightIsReadValidatedAndOnlyWrittenWhenSet) {
  nlohmann::json json = {{"epochs", 1}, {"data", {{"source", "synthetic"}}}};
  EXPECT_FALSE(ToJson(TrainConfigFromJson(json, "t.json")).contains("robot_loss_weight"));
  json["robot_loss_weight"] = 4.0;
  const TrainConfig config = TrainConfigFromJson(json, "t.json");
  EXPECT_EQ(config.robot_loss_weight, 4.0);
  EXPECT_EQ(ToJson(config).at("robot_loss_weight"), 4.0);
  json["robot_loss_weight"] = -1.0;
  try {
    TrainConfigFromJson(json, "t.json");
    FAIL() << "a negative weight was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("t.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("robot_loss_weight"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sage
