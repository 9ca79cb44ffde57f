#include "sage_core/model/gemm_precision.h"

#include <oneapi/dnnl/dnnl.hpp>

#include "sage_core/model/model_error.h"

namespace sage {

std::string ToString(GemmPrecision precision) {
  return precision == GemmPrecision::kBfloat16 ? "bf16" : "float32";
}

std::string GemmPrecisionProblem(const std::string& text) {
  if (text == "float32" || text == "bf16") return "";
  return "unknown precision '" + text + "' (known: float32, bf16)";
}

GemmPrecision ParseGemmPrecision(const std::string& text, const std::string& what) {
  if (const std::string problem = GemmPrecisionProblem(text); !problem.empty()) {
    throw ModelError(what + ": " + problem);
  }
  return text == "bf16" ? GemmPrecision::kBfloat16 : GemmPrecision::kFloat32;
}

bool CpuHasBf16Gemm() {
  const auto isa = static_cast<unsigned>(dnnl::get_effective_cpu_isa());
  const auto bf16 = static_cast<unsigned>(dnnl_cpu_isa_avx512_core_bf16);
  return (isa & bf16) == bf16;
}

GemmPrecision EffectiveGemmPrecision(GemmPrecision requested) {
  static const bool has_bf16 = CpuHasBf16Gemm();  // the CPU does not change while we run
  return requested == GemmPrecision::kBfloat16 && !has_bf16 ? GemmPrecision::kFloat32 : requested;
}

}  // namespace sage
