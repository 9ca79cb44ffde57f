// Scenario files: ParseScenario accepts or refuses; an accepted scenario builds its MJCF and
// round-trips through ScenarioToJson (the parser's output is always the writer's input).
#include "fuzz_contract.h"
#include "mjcf/scene_builder.h"
#include "world/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sage::fuzz::ExpectAcceptedOrRefused([&] {
    const sage::Scenario scenario = sage::ParseScenario(sage::fuzz::Text(data, size), "fuzz.json");
    try {
      sage::BuildSceneMjcf(scenario);
      sage::ParseScenario(sage::ScenarioToJson(scenario), "roundtrip.json");
    } catch (const std::exception& e) {
      sage::fuzz::Finding("an accepted scenario fails to build or round-trip", e.what());
    }
  });
  return 0;
}
