// The checkpoints the table definitions name: each one exists, loads (digests checked), was
// trained on the data and with the architecture its key stands for, and every table compares
// models of one training budget, as docs/RESULTS.md states.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "experiments/lib/table_spec.h"
#include "sage_core/model/checkpoint.h"
#include "sage_core/runtime.h"

namespace sage {
namespace {

const std::string kSourceDir = SAGE_SOURCE_DIR;

// What a checkpoint key stands for: the start of the training data's description and the
// encoder variant.
struct KeyExpectation {
  std::string data_prefix;
  bool homogeneous = false;
  bool r2r_edges = true;
};

KeyExpectation ExpectationFor(const std::string& key) {
  if (key == "sdd") return {"source=sdd/raw/train roles=labels "};
  if (key == "sdd_homogeneous") return {"source=sdd/raw/train roles=labels ", true, true};
  if (key == "sim_no_r2r") return {"sim/controlled/train ", false, false};
  if (key.rfind("sim/", 0) == 0) return {key + "/train "};
  if (key.rfind("eth_ucy/", 0) == 0) {
    // eth_ucy/<scene> (speed_threshold roles) or eth_ucy/<scene>/<strategy>.
    const size_t slash = key.find('/', 8);
    const std::string scene = key.substr(0, slash);
    const std::string roles =
        slash == std::string::npos ? "speed_threshold" : key.substr(slash + 1);
    return {"source=" + scene + "/train roles=" + roles + " "};
  }
  ADD_FAILURE() << "unknown checkpoint key " << key;
  return {};
}

// The parts of the training config that make up the budget.
nlohmann::json Budget(const LoadedCheckpoint& checkpoint) {
  const nlohmann::json& run = checkpoint.meta.training.at("config");
  return {{"epochs", run.at("epochs")},
          {"batch_size", run.at("batch_size")},
          {"learning_rate", run.at("learning_rate")},
          {"max_windows", run.at("data").at("max_windows")},
          {"encoder_d", checkpoint.config.encoder.d},
          {"encoder_layers", checkpoint.config.encoder.layers},
          {"denoiser_d", checkpoint.config.denoiser.d},
          {"denoiser_layers", checkpoint.config.denoiser.layers}};
}

TEST(TableCheckpoints, EachKeyNamesAShippedModelOfItsDataAndOneBudgetServesEveryTable) {
  ConfigureRuntime(1);
  std::map<std::string, std::string> file_of_key;  // the same key means the same file everywhere
  std::map<std::string, nlohmann::json> budget_of_file;
  for (const std::string& name : TableNames()) {
    SCOPED_TRACE(name);
    const TableSpec spec =
        LoadTableSpec(kSourceDir + "/experiments/configs/tables/" + name + ".json");
    ASSERT_FALSE(spec.checkpoints.empty());
    for (const auto& [key, file] : spec.checkpoints) {
      SCOPED_TRACE(key);
      const auto [it, inserted] = file_of_key.emplace(key, file);
      EXPECT_EQ(it->second, file) << "tables disagree on the model of " << key;
      if (budget_of_file.count(file)) continue;
      const LoadedCheckpoint checkpoint = LoadCheckpoint(kSourceDir + "/" + file);
      const KeyExpectation expected = ExpectationFor(key);
      EXPECT_EQ(checkpoint.meta.data_description.rfind(expected.data_prefix, 0), 0u)
          << file << ": trained on '" << checkpoint.meta.data_description << "'";
      EXPECT_EQ(checkpoint.config.encoder.homogeneous, expected.homogeneous) << file;
      EXPECT_EQ(checkpoint.config.encoder.r2r_edges, expected.r2r_edges) << file;
      EXPECT_EQ(checkpoint.weights_dtype, "float16") << file;
      budget_of_file[file] = Budget(checkpoint);
    }
  }
  // 5 scenes x 3 pseudo-role strategies, SDD and its homogeneous variant, 3 simulation models.
  EXPECT_EQ(budget_of_file.size(), 20u);
  std::set<std::string> budgets;
  for (const auto& [file, budget] : budget_of_file) budgets.insert(budget.dump());
  EXPECT_EQ(budgets.size(), 1u) << "the tables compare models of different budgets";
}

}  // namespace
}  // namespace sage
