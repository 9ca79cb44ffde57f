// Helpers of the embodied-suite tests: a tiny SAGE checkpoint, fresh output folders, the smoke
// suite and a recursive finiteness check of result JSON.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "common/hash.h"
#include "experiments/lib/embodied_suite.h"

namespace sage::testing {

inline std::string EmbodiedTempDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "sage_embodied_tests" /
      (std::string(info->test_suite_name()) + "." + info->name() + "." + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// An untrained small SAGE checkpoint, written once per process (embodied_tiny_model_test.cc).
const std::string& TinyCheckpoint();

inline EmbodiedSuiteConfig SmokeSuite() {
  return LoadEmbodiedSuiteConfig(SAGE_SOURCE_DIR "/experiments/configs/embodied_smoke.json");
}

inline EmbodiedRunContext SmokeContext(const std::string& out_dir) {
  EmbodiedRunContext context;
  context.checkpoint = TinyCheckpoint();
  context.data_root = SAGE_SOURCE_DIR "/data";
  context.episodes_dir = out_dir + "/episodes";
  return context;
}

// Every number in `j` is finite; a null is allowed only under a key in `nullable`.
inline void ExpectFinite(const nlohmann::json& j, const std::set<std::string>& nullable,
                         const std::string& path = "") {
  if (j.is_object()) {
    for (const auto& item : j.items()) {
      if (item.value().is_null()) {
        EXPECT_TRUE(nullable.count(item.key())) << path << "." << item.key() << " is null";
      } else {
        ExpectFinite(item.value(), nullable, path + "." + item.key());
      }
    }
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i)
      ExpectFinite(j[i], nullable, path + "[" + std::to_string(i) + "]");
  } else if (j.is_number()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << path;
  }
}

}  // namespace sage::testing
