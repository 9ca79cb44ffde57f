// Plan files the harness executes open loop (harness/PLAN_FILE.md).
#include "fuzz_contract.h"
#include "harness/plan_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sage::fuzz::ExpectAcceptedOrRefused(
      [&] { sage::ParsePlanFile(sage::fuzz::Text(data, size), "fuzz.json"); });
  return 0;
}
