// BatchedMatmul and ApplyLinear against LibTorch's own matmul and Linear, forward and backward,
// on the strided views the denoiser hands them.
#include <gtest/gtest.h>

#include "sage_core/model/batched_matmul.h"
#include "sage_core/model/fast_linear.h"

namespace sage {
namespace {

void ExpectClose(const torch::Tensor& actual, const torch::Tensor& expected, double tol = 1e-5) {
  ASSERT_EQ(actual.sizes(), expected.sizes());
  const double scale = std::max(1.0, expected.abs().max().item<double>());
  EXPECT_LE((actual - expected).abs().max().item<double>(), tol * scale);
}

TEST(BatchedMatmulTest, MatchesMatmulOnPermutedSlicesOfAPackedProjection) {
  torch::manual_seed(3);
  // The denoiser's layout: qkv [N, A, T, 3, H, dh], attention over T per (n, a, h).
  const torch::Tensor qkv = torch::randn({2, 3, 12, 3, 4, 16});
  const torch::Tensor q = qkv.select(3, 0).permute({0, 1, 3, 4, 2});  // [N,A,H,dh,T]
  const torch::Tensor k = qkv.select(3, 1).permute({0, 1, 3, 2, 4});  // [N,A,H,T,dh]
  ASSERT_FALSE(q.is_contiguous());
  ExpectClose(BatchedMatmul(k, q, 0.25), torch::matmul(k, q) * 0.25);
  const torch::Tensor p = torch::softmax(torch::randn({2, 3, 4, 12, 12}), -2);
  ExpectClose(BatchedMatmul(p.transpose(-1, -2), k), torch::matmul(p.transpose(-1, -2), k));
}

TEST(BatchedMatmulTest, HandlesSingleRowsColumnsExpandedAndEmptyOperands) {
  torch::manual_seed(4);
  const torch::Tensor a = torch::randn({5, 1, 7});
  const torch::Tensor b = torch::randn({5, 7, 1});
  ExpectClose(BatchedMatmul(a, b), torch::matmul(a, b));
  ExpectClose(BatchedMatmul(b, a), torch::matmul(b, a));
  // An expanded (zero-stride) operand is copied, not misread.
  const torch::Tensor row = torch::randn({1, 1, 6}).expand({3, 4, 6});
  const torch::Tensor m = torch::randn({3, 6, 2});
  ExpectClose(BatchedMatmul(row, m), torch::matmul(row, m));
  const torch::Tensor batch_expanded = torch::randn({1, 4, 6}).expand({3, 4, 6});
  ExpectClose(BatchedMatmul(batch_expanded, m), torch::matmul(batch_expanded, m));
  EXPECT_EQ(
      BatchedMatmul(torch::randn({2, 3, 0}), torch::randn({2, 0, 4})).abs().sum().item<float>(),
      0.0f);
  EXPECT_EQ(BatchedMatmul(torch::randn({0, 3, 2}), torch::randn({0, 2, 4})).sizes(),
            torch::IntArrayRef({0, 3, 4}));
}

TEST(BatchedMatmulTest, BroadcastingAndOtherDtypesFallBackToMatmul) {
  torch::manual_seed(5);
  const torch::Tensor a = torch::randn({2, 3, 4, 5});
  const torch::Tensor b = torch::randn({1, 3, 5, 6});
  ExpectClose(BatchedMatmul(a, b, 2.0), torch::matmul(a, b) * 2.0);
  const torch::Tensor ad = a.to(torch::kFloat64), bd = torch::randn({2, 3, 5, 6}, torch::kFloat64);
  ExpectClose(BatchedMatmul(ad, bd), torch::matmul(ad, bd), 1e-12);
}

TEST(BatchedMatmulTest, GradientsMatchMatmul) {
  torch::manual_seed(6);
  const torch::Tensor base_a = torch::randn({2, 4, 3, 5}).requires_grad_(true);
  const torch::Tensor base_b = torch::randn({2, 4, 6, 5}).requires_grad_(true);
  const torch::Tensor weight = torch::randn({2, 4, 3, 6});
  // b is used transposed (a column-major view), as the keys are.
  const torch::Tensor ours = (BatchedMatmul(base_a, base_b.transpose(-1, -2), 0.5) * weight).sum();
  const auto ours_grads = torch::autograd::grad({ours}, {base_a, base_b});
  const torch::Tensor ref = (torch::matmul(base_a, base_b.transpose(-1, -2)) * 0.5 * weight).sum();
  const auto ref_grads = torch::autograd::grad({ref}, {base_a, base_b});
  ExpectClose(ours_grads[0], ref_grads[0]);
  ExpectClose(ours_grads[1], ref_grads[1]);
}

TEST(ApplyLinearTest, MatchesLinearForwardAndBackward) {
  torch::manual_seed(7);
  torch::nn::Linear layer(16, 48);
  const torch::Tensor x = torch::randn({3, 5, 7, 16}).requires_grad_(true);
  const torch::Tensor weight = torch::randn({3, 5, 7, 48});
  const torch::Tensor ours = ApplyLinear(*layer, x);
  const torch::Tensor ref = layer->forward(x);
  ExpectClose(ours, ref);
  const std::vector<torch::Tensor> inputs = {x, layer->weight, layer->bias};
  const auto ours_grads = torch::autograd::grad({(ours * weight).sum()}, inputs);
  const auto ref_grads = torch::autograd::grad({(ref * weight).sum()}, inputs);
  for (size_t i = 0; i < inputs.size(); ++i) ExpectClose(ours_grads[i], ref_grads[i]);
}

TEST(ApplyLinearTest, NonContiguousInputWithoutBiasAndWithoutGrad) {
  torch::manual_seed(8);
  torch::nn::Linear layer(torch::nn::LinearOptions(8, 3).bias(false));
  const torch::Tensor x = torch::randn({4, 8, 6}).transpose(1, 2);  // [4, 6, 8], not contiguous
  torch::NoGradGuard no_grad;
  ExpectClose(ApplyLinear(*layer, x), layer->forward(x));
  EXPECT_EQ(ApplyLinear(*layer, torch::randn({0, 8})).sizes(), torch::IntArrayRef({0, 3}));
}

}  // namespace
}  // namespace sage
