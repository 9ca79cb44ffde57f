// The strict JSON layer every reader uses (duplicate keys, overflowing numbers, NaN refused).
#include "common/json_document.h"
#include "fuzz_contract.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sage::fuzz::ExpectAcceptedOrRefused(
      [&] { sage::ParseJsonDocument(sage::fuzz::Text(data, size), "fuzz.json"); });
  return 0;
}
