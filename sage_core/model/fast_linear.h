// torch::nn::Linear evaluated through the oneDNN GEMM on the CPU: LibTorch 1.13's OpenBLAS path
// ran 3-5x below it on the denoiser's tall token matrices (thousands of rows, 64-256 columns).
#pragma once

#include <torch/torch.h>

namespace sage {

// layer(x) for x [..., in] -> [..., out], equal to layer->forward(x) up to float rounding and
// differentiable in x, the weight and the bias. Float32 CPU tensors take the oneDNN path;
// anything else (CUDA, other dtypes) calls layer.forward.
torch::Tensor ApplyLinear(torch::nn::LinearImpl& layer, const torch::Tensor& x);

}  // namespace sage
