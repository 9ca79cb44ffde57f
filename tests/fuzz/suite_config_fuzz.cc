// Embodied suite configs (experiments/configs/embodied_*.json) and the cells they expand to.
#include "experiments/lib/embodied_suite.h"
#include "fuzz_contract.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sage::fuzz::ExpectAcceptedOrRefused([&] {
    const sage::EmbodiedSuiteConfig config =
        sage::ParseEmbodiedSuiteConfig(sage::fuzz::Text(data, size), "fuzz.json");
    sage::EmbodiedCells(config, "0000");
  });
  return 0;
}
