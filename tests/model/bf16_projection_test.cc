// The bf16 projections of the sampler against float32: bf16 rounding by hand, the projection
// within bf16's error of the float32 product, and the fused denoiser's bf16 path near float32's.
#include "sage_core/model/bf16_projection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "model_test_util.h"
#include "sage_core/model/denoiser.h"
#include "sage_core/model/gemm_precision.h"
#include "sage_core/model/model_error.h"
#include "sage_core/model/sage_model.h"
#include "sage_core/model/synthetic_windows.h"

namespace sage {
namespace {

float FromBf16(uint16_t b) {
  const uint32_t u = static_cast<uint32_t>(b) << 16;
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

TEST(Bf16ProjectionTest, RoundsToTheNearestBf16WithTiesToEven) {
  // 1 + 2^-8 lies halfway between 1 and 1 + 2^-7 (bf16 keeps 7 mantissa bits): ties go to the
  // even mantissa, 1. 1 + 3 * 2^-8 lies halfway between 1 + 2^-7 and 1 + 2^-6: up to 1 + 2^-6.
  const float x[] = {1.0f,
                     1.0f + 0x1p-8f,
                     1.0f + 0x1p-8f + 0x1p-20f,
                     1.0f + 3 * 0x1p-8f,
                     -2.5f,
                     3.0e38f,
                     std::numeric_limits<float>::quiet_NaN()};
  uint16_t out[7];
  RoundToBf16(x, 7, out);
  EXPECT_EQ(FromBf16(out[0]), 1.0f);
  EXPECT_EQ(FromBf16(out[1]), 1.0f);
  EXPECT_EQ(FromBf16(out[2]), 1.0f + 0x1p-7f);  // just above the tie: up
  EXPECT_EQ(FromBf16(out[3]), 1.0f + 0x1p-6f);
  EXPECT_EQ(FromBf16(out[4]), -2.5f);  // exact in bf16
  EXPECT_NEAR(FromBf16(out[5]), 3.0e38f, 3.0e38f * 0x1p-8f);
  EXPECT_TRUE(std::isnan(FromBf16(out[6])));
}

TEST(Bf16ProjectionTest, PrecisionNamesParseAndUnknownOnesAreRefused) {
  EXPECT_EQ(ParseGemmPrecision("bf16", "planner.json"), GemmPrecision::kBfloat16);
  EXPECT_EQ(ParseGemmPrecision(ToString(GemmPrecision::kFloat32), "x"), GemmPrecision::kFloat32);
  try {
    ParseGemmPrecision("fp8", "planner.json");
    FAIL() << "fp8 accepted";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()),
              "planner.json: unknown precision 'fp8' (known: float32, bf16)");
  }
  EXPECT_EQ(GemmPrecisionProblem("float32"), "");
  EXPECT_EQ(GemmPrecisionProblem(""), "unknown precision '' (known: float32, bf16)");
  EXPECT_EQ(EffectiveGemmPrecision(GemmPrecision::kFloat32), GemmPrecision::kFloat32);
  EXPECT_EQ(EffectiveGemmPrecision(GemmPrecision::kBfloat16),
            CpuHasBf16Gemm() ? GemmPrecision::kBfloat16 : GemmPrecision::kFloat32);
}

TEST(Bf16ProjectionTest, ProjectsWithinBf16ErrorAndAccumulatesAndSeesWeightUpdates) {
  if (!CpuHasBf16Gemm()) GTEST_SKIP() << "this CPU has no bf16 dot products";
  torch::manual_seed(5);
  const int64_t m = 37, k = 64, n = 48;  // m not a multiple of any tile
  const torch::Tensor in = torch::randn({m, k});
  torch::Tensor weight = torch::randn({n, k});
  const torch::Tensor expected = torch::matmul(in, weight.t());
  Bf16Projections projections;
  torch::Tensor out = torch::empty({m, n});
  projections.Apply(weight, in.data_ptr<float>(), m, out.data_ptr<float>(), false);
  // Each product's inputs carry a relative error of at most 2^-8 each; the sum of k = 64 terms of
  // unit variance has a standard deviation of 8, its error one of about 8 * 2^-8 * sqrt(2).
  const double error = (out - expected).abs().max().item<double>();
  EXPECT_LT(error, 0.25);  // measured: 0.06
  EXPECT_GT(error, 1e-4);  // it really ran in bf16: float32 would agree to about 1e-5
  torch::Tensor sum = torch::ones({m, n});
  projections.Apply(weight, in.data_ptr<float>(), m, sum.data_ptr<float>(), true);
  EXPECT_LT((sum - 1.0 - out).abs().max().item<double>(), 1e-5);
  // An in-place update (an optimiser step) bumps the version: the bf16 copy is remade.
  {
    torch::NoGradGuard no_grad;
    weight.mul_(-1.0);
  }
  projections.Apply(weight, in.data_ptr<float>(), m, out.data_ptr<float>(), false);
  EXPECT_LT((out + expected).abs().max().item<double>(), 0.25);
}

TEST(Bf16ProjectionTest, FusedDenoiserInBf16StaysNearFloat32) {
  if (!CpuHasBf16Gemm()) GTEST_SKIP() << "this CPU has no bf16 dot products";
  const ModelConfig c = testing::SmallConfig();
  torch::manual_seed(13);
  SageModel model(c);
  model->eval();
  SyntheticOptions options;
  options.num_windows = 2;
  options.robots = 2;
  options.entities = 3;
  const std::vector<SceneWindow> windows = MakeSyntheticWindows(options);
  const SceneBatch batch = BuildSceneBatch({&windows[0], &windows[1]}, c);
  torch::NoGradGuard no_grad;
  DenoiserContext context = model->EncodeContext(batch);
  const torch::Tensor x = torch::randn({2, batch.num_agents(), kPredSteps, 2});
  const torch::Tensor level = torch::tensor({80, 3}, torch::kInt64);
  const torch::Tensor f32 = model->denoiser()->forward(x, level, context);
  context.precision = GemmPrecision::kBfloat16;
  const torch::Tensor bf16 = model->denoiser()->forward(x, level, context);
  const double rms = f32.pow(2).mean().sqrt().item<double>();
  const double error = (bf16 - f32).pow(2).mean().sqrt().item<double>();
  EXPECT_LT(error, 0.005 * rms);  // measured: 0.09 % of the output's RMS
  EXPECT_GT(error, 1e-6 * rms);
}

}  // namespace
}  // namespace sage
