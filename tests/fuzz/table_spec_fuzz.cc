// Table definitions (experiments/configs/tables/*.json) and the cells they expand to.
#include "common/json_document.h"
#include "experiments/lib/table_spec.h"
#include "fuzz_contract.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sage::fuzz::ExpectAcceptedOrRefused([&] {
    const sage::TableSpec spec = sage::ParseTableSpec(
        sage::ParseJsonDocument(sage::fuzz::Text(data, size), "fuzz.json"), "fuzz.json");
    sage::TableCells(spec);
  });
  return 0;
}
