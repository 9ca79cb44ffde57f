// Scene JSON for the planner (sage_plan --scene; sage_core/model/PLAN_FORMAT.md).
#include "common/json_document.h"
#include "fuzz_contract.h"
#include "sage_core/model/plan_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sage::fuzz::ExpectAcceptedOrRefused([&] {
    sage::ObservationFromJson(sage::ParseJsonDocument(sage::fuzz::Text(data, size), "fuzz.json"),
                              "fuzz.json");
  });
  return 0;
}
