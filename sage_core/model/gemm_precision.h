// The arithmetic of the sampler's token projections: float32 (the default, equal to the autograd
// path up to rounding) or bfloat16 inputs with float32 accumulation on CPUs that multiply bf16.
#pragma once

#include <string>

namespace sage {

enum class GemmPrecision { kFloat32, kBfloat16 };

// "float32" or "bf16".
std::string ToString(GemmPrecision precision);
// Empty when `text` names a precision, else "unknown precision '<text>' (known: float32, bf16)":
// the one message every config reader gives.
std::string GemmPrecisionProblem(const std::string& text);
// Parses "float32" or "bf16"; any other text throws ModelError("<what>: <problem>").
GemmPrecision ParseGemmPrecision(const std::string& text, const std::string& what);

// Whether the CPU has native bf16 dot products (AVX-512 BF16 or AMX) as oneDNN sees them; without
// them oneDNN emulates bf16 more slowly than float32, so bf16 requests run in float32.
bool CpuHasBf16Gemm();
// `requested`, or kFloat32 where bf16 is requested and the CPU lacks it.
GemmPrecision EffectiveGemmPrecision(GemmPrecision requested);

}  // namespace sage
