// The fused inference kernels against LibTorch's own layer_norm, gelu and softmax attention, on
// the layouts the denoiser hands them, and the fused denoiser against its autograd path.
#include "sage_core/model/token_kernels.h"

#include <gtest/gtest.h>

#include "model_test_util.h"
#include "sage_core/model/denoiser.h"
#include "sage_core/model/sage_model.h"
#include "sage_core/model/synthetic_windows.h"

namespace sage {
namespace {

double MaxAbsDiff(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).abs().max().item<double>();
}

TEST(TokenKernelsTest, LayerNormAddsThePendingBiasThenNormalises) {
  torch::manual_seed(5);
  for (const int64_t d : {64, 10}) {  // the vector path and the any-width path
    const torch::Tensor x = torch::randn({37, d}) * 3.0 + 1.5;
    const torch::Tensor bias = torch::randn({d}), gamma = torch::randn({d}),
                        beta = torch::randn({d});
    torch::Tensor stream = x.clone(), out = torch::empty_like(x);
    LayerNormRows(stream.data_ptr<float>(), 37, d, bias.data_ptr<float>(), gamma.data_ptr<float>(),
                  beta.data_ptr<float>(), 1e-5f, out.data_ptr<float>());
    EXPECT_TRUE(torch::equal(stream, x + bias)) << "d " << d;
    const torch::Tensor expected = torch::layer_norm(x + bias, {d}, gamma, beta, 1e-5);
    EXPECT_LT(MaxAbsDiff(out, expected), 2e-5) << "d " << d;
    // Without a bias the stream is left alone.
    torch::Tensor plain = x.clone();
    LayerNormRows(plain.data_ptr<float>(), 37, d, nullptr, gamma.data_ptr<float>(),
                  beta.data_ptr<float>(), 1e-5f, out.data_ptr<float>());
    EXPECT_TRUE(torch::equal(plain, x));
    EXPECT_LT(MaxAbsDiff(out, torch::layer_norm(x, {d}, gamma, beta, 1e-5)), 2e-5);
  }
}

TEST(TokenKernelsTest, BiasGeluMatchesTheExactGelu) {
  torch::manual_seed(6);
  for (const int64_t n : {128, 20}) {
    // Wide enough to reach both tails, where erf saturates.
    const torch::Tensor y = torch::randn({25, n}) * 4.0;
    const torch::Tensor bias = torch::randn({n});
    torch::Tensor out = y.clone();
    AddBiasGeluRows(out.data_ptr<float>(), 25, n, bias.data_ptr<float>());
    const torch::Tensor expected = torch::gelu((y + bias).to(torch::kFloat64));
    EXPECT_LT(MaxAbsDiff(out.to(torch::kFloat64), expected), 3e-6) << "n " << n;
  }
  torch::Tensor rows = torch::zeros({3, 16});
  const torch::Tensor bias = torch::arange(16, torch::kFloat32);
  AddBiasRows(rows.data_ptr<float>(), 3, 16, bias.data_ptr<float>());
  EXPECT_TRUE(torch::equal(rows, bias.expand({3, 16})));
}

// softmax(scale (q + bq) . (k + bk) + key_bias) (v + bv) in LibTorch; q [G, Lq, dh], k, v
// [G, Lk, dh], key_bias [G, Lk].
torch::Tensor ReferenceAttention(const torch::Tensor& q, const torch::Tensor& k,
                                 const torch::Tensor& v, const torch::Tensor& key_bias,
                                 double scale) {
  torch::Tensor logits = torch::matmul(q, k.transpose(1, 2)) * scale;
  if (key_bias.defined()) logits = logits + key_bias.unsqueeze(1);
  return torch::matmul(torch::softmax(logits, -1), v);
}

TEST(TokenKernelsTest, AttentionOverPackedProjectionsMatchesSoftmaxAttention) {
  torch::manual_seed(7);
  // The denoiser's temporal attention: tokens [N, A, T] with packed q | k | v channels, heads of
  // width dh; per (n, a, h) over T. Widths 16 (compiled in) and 12 (run time); 40 queries need
  // three 16-lane blocks, the last partial.
  for (const int64_t dh : {16, 12}) {
    const int64_t N = 2, A = 3, T = 40, H = 2, d = H * dh;
    const torch::Tensor qkv = torch::randn({N, A, T, 3 * d});
    const torch::Tensor bias = torch::randn({3 * d});
    torch::Tensor out = torch::empty({N, A, T, d});
    SmallAttention p;
    p.outer1 = N, p.outer2 = A, p.heads = H, p.queries = T, p.keys = T, p.head_dim = dh;
    p.scale = 0.3f;
    const float* base = qkv.data_ptr<float>();
    p.q = base, p.k = base + d, p.v = base + 2 * d;
    p.q_layout = p.k_layout = p.v_layout = {A * T * 3 * d, T * 3 * d, dh, 3 * d};
    p.q_bias = bias.data_ptr<float>(), p.v_bias = bias.data_ptr<float>() + 2 * d;
    p.out = out.data_ptr<float>(), p.out_layout = {A * T * d, T * d, dh, d};
    AttendSmall(p);

    const torch::Tensor biased = (qkv + bias).view({N, A, T, 3, H, dh});
    auto heads = [&](int i) {  // [N * A * H, T, dh]
      return biased.select(3, i).permute({0, 1, 3, 2, 4}).reshape({N * A * H, T, dh});
    };
    const torch::Tensor expected = ReferenceAttention(heads(0), heads(1), heads(2), {}, 0.3)
                                       .view({N, A, H, T, dh})
                                       .permute({0, 1, 3, 2, 4})
                                       .reshape({N, A, T, d});
    EXPECT_LT(MaxAbsDiff(out, expected), 2e-5) << "dh " << dh;
  }
}

TEST(TokenKernelsTest, MaskedKeysAreExcludedAndFullyMaskedRowsAverage) {
  torch::manual_seed(8);
  // Cross-attention layout: queries [N, Lq, H * dh], keys and values [N, H, M, dh]; 20 keys, so
  // the logits span more than one vector; scene 1 has every key masked.
  const int64_t N = 2, Lq = 5, H = 2, dh = 8, M = 20, d = H * dh;
  const torch::Tensor q = torch::randn({N, Lq, d});
  const torch::Tensor k = torch::randn({N, H, M, dh}), v = torch::randn({N, H, M, dh});
  torch::Tensor mask = torch::ones({N, M}, torch::kBool);
  mask[0].narrow(0, 13, 7).fill_(false);
  mask[1].fill_(false);
  const torch::Tensor key_bias = torch::zeros({N, M}).masked_fill_(mask.logical_not(), -1e9f);
  torch::Tensor out = torch::empty({N, Lq, d});
  SmallAttention p;
  p.outer1 = N, p.heads = H, p.queries = Lq, p.keys = M, p.head_dim = dh, p.scale = 0.5f;
  p.q = q.data_ptr<float>(), p.k = k.data_ptr<float>(), p.v = v.data_ptr<float>();
  p.q_layout = {Lq * d, 0, dh, d};
  p.k_layout = p.v_layout = {H * M * dh, 0, M * dh, dh};
  p.key_bias = key_bias.data_ptr<float>();
  p.out = out.data_ptr<float>(), p.out_layout = {Lq * d, 0, dh, d};
  AttendSmall(p);

  const torch::Tensor qh = q.view({N, Lq, H, dh}).permute({0, 2, 1, 3}).reshape({N * H, Lq, dh});
  const torch::Tensor expected =
      ReferenceAttention(qh, k.reshape({N * H, M, dh}), v.reshape({N * H, M, dh}),
                         key_bias.repeat_interleave(H, 0), 0.5)
          .view({N, H, Lq, dh})
          .permute({0, 2, 1, 3})
          .reshape({N, Lq, d});
  EXPECT_LT(MaxAbsDiff(out, expected), 2e-5);
  // Scene 0 ignores its masked keys: changing their values changes nothing.
  torch::Tensor v2 = v.clone();
  v2[0].narrow(1, 13, 7).fill_(1e3f);
  torch::Tensor out2 = torch::empty_like(out);
  p.v = v2.data_ptr<float>(), p.out = out2.data_ptr<float>();
  AttendSmall(p);
  EXPECT_TRUE(torch::equal(out2[0], out[0]));
  // Scene 1, every key masked, averages its values.
  EXPECT_LT(MaxAbsDiff(out[1].view({Lq, H, dh}).select(1, 0), v[1][0].mean(0).expand({Lq, dh})),
            1e-5);

  // No keys at all: zero output.
  p.keys = 0, p.key_bias = nullptr;
  out2.fill_(7.0f);
  AttendSmall(p);
  EXPECT_EQ(out2.abs().max().item<float>(), 0.0f);
}

TEST(TokenKernelsTest, FusedDenoiserMatchesItsAutogradPathOnPaddedBatches) {
  // SmallConfig (d 32, 4 heads of 8) and an odd width (d 24, 2 heads of 12: LayerNorm's any-width
  // path and run-time head width).
  for (const bool odd : {false, true}) {
    ModelConfig c = testing::SmallConfig();
    if (odd) c.denoiser.d = 24, c.denoiser.heads = 2;
    torch::manual_seed(13);
    SageModel model(c);
    model->eval();
    SyntheticOptions options;
    options.num_windows = 2;
    options.robots = 2;
    options.entities = 3;
    std::vector<SceneWindow> windows = MakeSyntheticWindows(options);
    options.robots = 1;
    options.entities = 6;
    options.seed = 3;
    windows.push_back(MakeSyntheticWindows(options).front());
    const SceneBatch batch = BuildSceneBatch({&windows[0], &windows[2]}, c);  // padded both ways
    const DenoiserContext context = [&] {
      torch::NoGradGuard no_grad;
      return model->EncodeContext(batch);
    }();
    ASSERT_TRUE(context.agent_bias.defined());
    ASSERT_TRUE(context.context_bias.defined());
    const torch::Tensor x = torch::randn({2, batch.num_agents(), kPredSteps, 2});
    const torch::Tensor level = torch::tensor({80, 3}, torch::kInt64);
    torch::Tensor fused, reference;
    {
      torch::NoGradGuard no_grad;
      fused = model->denoiser()->forward(x, level, context);
    }
    reference = model->denoiser()->forward(x, level, context).detach();  // grad mode: autograd
    ASSERT_EQ(fused.sizes(), reference.sizes());
    const double scale = std::max(1.0, reference.abs().max().item<double>());
    EXPECT_LT(MaxAbsDiff(fused, reference), 1e-4 * scale) << (odd ? "d 24" : "d 32");
  }
}

}  // namespace
}  // namespace sage
