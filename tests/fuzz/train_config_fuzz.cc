// Training configs (experiments/configs/train_*.json).
#include "common/json_document.h"
#include "fuzz_contract.h"
#include "sage_core/model/trainer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sage::fuzz::ExpectAcceptedOrRefused([&] {
    sage::TrainConfigFromJson(sage::ParseJsonDocument(sage::fuzz::Text(data, size), "fuzz.json"),
                              "fuzz.json");
  });
  return 0;
}
