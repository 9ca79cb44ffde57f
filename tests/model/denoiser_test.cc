#include "sage_core/model/denoiser.h"

#include <gtest/gtest.h>

#include "model_test_util.h"
#include "sage_core/model/sage_model.h"
#include "sage_core/model/synthetic_windows.h"

namespace sage {
namespace {

using testing::SmallConfig;

TEST(DenoiserTest, PaddingAgentsDoNotChangeRealAgentsOutputs) {
  const ModelConfig c = SmallConfig();
  torch::manual_seed(11);
  SageModel model(c);
  model->eval();
  SyntheticOptions options;
  options.num_windows = 1;
  options.robots = 1;
  options.entities = 2;
  const SceneWindow small = MakeSyntheticWindows(options).front();
  options.robots = 3;
  options.entities = 5;
  options.seed = 2;
  const SceneWindow big = MakeSyntheticWindows(options).front();
  torch::NoGradGuard no_grad;
  const SceneBatch alone = BuildSceneBatch({&small}, c);
  const SceneBatch padded = BuildSceneBatch({&small, &big}, c);
  torch::manual_seed(1);
  const torch::Tensor x_alone = torch::randn({1, 3, kPredSteps, 2});
  // Padded layout of scene 0: [robot, pad, pad, e1, e2, pad, pad, pad]; padding gets garbage.
  torch::Tensor x_padded = torch::randn({2, 8, kPredSteps, 2}) * 10.0;
  x_padded[0][0] = x_alone[0][0];
  x_padded[0][3] = x_alone[0][1];
  x_padded[0][4] = x_alone[0][2];
  const torch::Tensor level = torch::tensor({37, 37}, torch::kInt64);
  const torch::Tensor out_alone =
      model->denoiser()->forward(x_alone, level.narrow(0, 0, 1), model->EncodeContext(alone));
  const torch::Tensor out_padded =
      model->denoiser()->forward(x_padded, level, model->EncodeContext(padded));
  ASSERT_EQ(out_padded.sizes(), x_padded.sizes());
  EXPECT_TRUE(torch::allclose(out_alone[0][0], out_padded[0][0], 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(out_alone[0][1], out_padded[0][3], 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(out_alone[0][2], out_padded[0][4], 1e-5, 1e-5));
}

TEST(DenoiserTest, AgentsInteractAndLevelMatters) {
  const ModelConfig c = SmallConfig();
  torch::manual_seed(12);
  SageModel model(c);
  model->eval();
  SyntheticOptions options;
  options.num_windows = 1;
  options.entities = 3;
  const SceneWindow w = MakeSyntheticWindows(options).front();
  torch::NoGradGuard no_grad;
  const SceneBatch batch = BuildSceneBatch({&w}, c);
  const DenoiserContext context = model->EncodeContext(batch);
  torch::manual_seed(2);
  torch::Tensor x = torch::randn({1, 4, kPredSteps, 2});
  const torch::Tensor k = torch::tensor({50}, torch::kInt64);
  const torch::Tensor a = model->denoiser()->forward(x, k, context);
  torch::Tensor y = x.clone();
  y[0][3][7] += 1.0;  // one step of the last entity
  const torch::Tensor b = model->denoiser()->forward(y, k, context);
  // Agent-wise attention carries it to the robot at the same step, temporal attention and the
  // next layer to its other steps.
  EXPECT_GT((a[0][0] - b[0][0]).abs().max().item<double>(), 1e-5);
  const torch::Tensor c2 =
      model->denoiser()->forward(x, torch::tensor({5}, torch::kInt64), context);
  EXPECT_GT((a - c2).abs().max().item<double>(), 1e-5);
  EXPECT_EQ(model->denoiser()->forward_calls(), 3);
}

}  // namespace
}  // namespace sage
