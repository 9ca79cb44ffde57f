// Aggregation of embodied results: Student-t intervals by hand, grouping with failures and
// nulls, and the aggregate of two shards equal to the aggregate of one run of all cells.
#include "experiments/lib/embodied_aggregate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "embodied_test_util.h"
#include "experiments/lib/shard_runner.h"

namespace sage {
namespace {

using testing::EmbodiedTempDir;
using testing::SmokeContext;
using testing::SmokeSuite;

TEST(EmbodiedAggregateTest, StudentIntervalsMatchHandComputedValues) {
  EXPECT_DOUBLE_EQ(StudentT975(1), 12.7062);
  EXPECT_DOUBLE_EQ(StudentT975(30), 2.0423);
  // Reference quantiles t_{0.975}(df): 40 -> 2.02108, 60 -> 2.00030, 120 -> 1.97993.
  EXPECT_NEAR(StudentT975(40), 2.02108, 2e-4);
  EXPECT_NEAR(StudentT975(60), 2.00030, 1e-4);
  EXPECT_NEAR(StudentT975(120), 1.97993, 1e-4);
  EXPECT_NEAR(StudentT975(1000000), 1.95996, 1e-4);
  EXPECT_THROW(StudentT975(0), std::invalid_argument);
  // {1, 2, 3}: mean 2, s = 1, half-width t(2) / sqrt(3) = 4.3027 / 1.7321 = 2.4842.
  const MetricSummary s = Summarize({1.0, 2.0, 3.0});
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_NEAR(s.ci95, 4.3027 / std::sqrt(3.0), 1e-12);
  EXPECT_EQ(Summarize({7.0}).ci95, 0.0);
  EXPECT_EQ(Summarize({}).n, 0);
}

nlohmann::json Result(const std::string& key, const std::string& planner, int n_robots,
                      const std::string& status, nlohmann::json episode) {
  EmbodiedCell cell;  // the other fields keep their defaults
  cell.planner = planner;
  cell.n_robots = n_robots;
  cell.scene_set = "controlled";
  cell.checkpoint_sha256 = "sha";
  return {
      {"key", key}, {"config", EmbodiedCellJson(cell)}, {"status", status}, {"episode", episode}};
}

TEST(EmbodiedAggregateTest, GroupsCountFailuresAsUnsuccessfulAndSkipNulls) {
  const auto counts = [](int robots, int success, int collision, int timeout) {
    return nlohmann::json{{"robots", robots},
                          {"success", success},
                          {"collision", collision},
                          {"timeout", timeout},
                          {"stuck", 0}};
  };
  std::vector<nlohmann::json> results = {
      Result("a", "sage", 1, "completed",
             {{"success", 1.0},
              {"svr", 0.2},
              {"time_to_goal", 4.0},
              {"outcome_counts", counts(1, 1, 0, 0)}}),
      Result("b", "sage", 3, "completed",
             {{"success", 0.0},
              {"svr", 0.4},
              {"time_to_goal", nullptr},
              {"outcome_counts", counts(3, 0, 1, 2)}}),
      Result("c", "sage", 3, "failed", {{"success", 1.0}, {"svr", 0.9}}),
      Result("d", "social_force", 1, "completed",
             {{"success", 1.0}, {"svr", 0.1}, {"outcome_counts", counts(1, 1, 0, 0)}}),
      Result("e", "social_force", 1, "failed", nullptr),
  };
  results[4]["failure"] = "scene: sdd/from_raw/x.csv: no window with 1 moving robot proxies";
  const auto rows = AggregateEmbodied(results, EmbodiedGrouping::kPlanner);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].planner, "sage");
  EXPECT_EQ(rows[0].episodes, 3);
  EXPECT_EQ(rows[0].failed, 1);
  EXPECT_EQ(rows[1].episodes, 1);  // the cell without a scene is no episode
  EXPECT_EQ(rows[1].no_scene, 1);
  EXPECT_NEAR(rows[0].metrics.at("success").mean, 1.0 / 3.0, 1e-12);  // the failure counts as 0
  EXPECT_EQ(rows[0].metrics.at("svr").n, 2);                          // the failure is left out
  EXPECT_NEAR(rows[0].metrics.at("svr").mean, 0.3, 1e-12);
  EXPECT_NEAR(rows[0].metrics.at("svr").ci95, 12.7062 * std::sqrt(0.02) / std::sqrt(2.0), 1e-9);
  EXPECT_EQ(rows[0].metrics.at("time_to_goal").n, 1);
  // Robots are the outcome trials: 1 + 3, and the failed episode's 3 without success. Wilson's
  // 95 % interval of 1 in 7 is [0.0257, 0.5131]; of 1 in 1, [0.2065, 1].
  EXPECT_EQ(rows[0].robots, 7);
  EXPECT_NEAR(rows[0].outcomes.at("success").share, 1.0 / 7.0, 1e-12);
  EXPECT_NEAR(rows[0].outcomes.at("success").low, 0.0257, 1e-4);
  EXPECT_NEAR(rows[0].outcomes.at("success").high, 0.5131, 1e-4);
  EXPECT_NEAR(rows[0].outcomes.at("timeout").share, 2.0 / 7.0, 1e-12);
  EXPECT_NEAR(rows[0].outcomes.at("collision").share, 1.0 / 7.0, 1e-12);
  EXPECT_NEAR(rows[1].outcomes.at("success").low, 0.2065, 1e-4);
  EXPECT_EQ(rows[1].outcomes.at("success").high, 1.0);
  const auto by_nr = AggregateEmbodied(results, EmbodiedGrouping::kPlannerRobots);
  ASSERT_EQ(by_nr.size(), 3u);
  EXPECT_EQ(by_nr[1].n_robots, 3);
  EXPECT_EQ(by_nr[1].failed, 1);
  const std::string md = EmbodiedMainTableMarkdown(rows);
  EXPECT_NE(md.find("| sage | 3 (1) | 0.14 [0.03, 0.51] | 0.14 [0.03, 0.51] | 0.29 [0.08, 0.64] |"),
            std::string::npos)
      << md;
  const std::string csv = EmbodiedCsv(rows, false);
  EXPECT_EQ(csv.find("latency"), std::string::npos);
  EXPECT_NE(csv.find("\nsocial_force,all,all,1,0,1,1,1.000000,0.206543,1.000000,0.000000,"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find(",1.000000,,1,"), std::string::npos) << csv;  // success mean, no ci, n
  EXPECT_THROW(
      AggregateEmbodied({{{"key", "x"}, {"status", "completed"}}}, EmbodiedGrouping::kPlanner),
      std::runtime_error);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Drops what depends on wall-clock time, which differs between any two runs of a cell.
nlohmann::json WithoutTiming(nlohmann::json r) {
  r.erase("wall_seconds");
  r.erase("planner_stats");
  for (const EmbodiedMetricInfo& m : EmbodiedMetrics()) {
    if (m.timing) r["episode"].erase(m.name);
  }
  return r;
}

TEST(EmbodiedAggregateTest, TwoShardsAggregateToTheSameTablesAsOneRun) {
  std::vector<TableCell> cells;
  for (const TableCell& cell : EmbodiedCells(SmokeSuite(), Sha256File(testing::TinyCheckpoint()))) {
    const std::string planner = cell.config["planner"];
    if (planner == "sage" || planner == "sage_open_loop" || planner == "social_force" ||
        planner == "constant_velocity_goal") {
      cells.push_back(cell);
    }
  }
  ASSERT_EQ(cells.size(), 16u);
  const std::string sharded = EmbodiedTempDir("sharded"), whole = EmbodiedTempDir("whole");
  for (int i = 0; i < 2; ++i) {
    const EmbodiedRunContext context = SmokeContext(sharded);
    RunShard(cells, {i, 2}, {sharded, false, "t", {}},
             [&](const TableCell& c) { return RunEmbodiedCell(c, context); });
  }
  const EmbodiedRunContext context = SmokeContext(whole);
  RunShard(cells, {0, 1}, {whole, false, "t", {}},
           [&](const TableCell& c) { return RunEmbodiedCell(c, context); });
  const auto a = CollectCellResults(cells, sharded), b = CollectCellResults(cells, whole);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(WithoutTiming(a[i]), WithoutTiming(b[i])) << cells[i].key;
    EXPECT_EQ(a[i]["status"], "completed") << cells[i].key << ": " << a[i].dump();
  }
  for (EmbodiedGrouping g : {EmbodiedGrouping::kPlanner, EmbodiedGrouping::kPlannerRobots,
                             EmbodiedGrouping::kPlannerSceneSet}) {
    EXPECT_EQ(EmbodiedCsv(AggregateEmbodied(a, g), false),
              EmbodiedCsv(AggregateEmbodied(b, g), false));
  }
  WriteEmbodiedReports(a, sharded + "/tables", "smoke");
  const std::string md = ReadFile(sharded + "/tables/embodied.md");
  EXPECT_NE(md.find("## Feasibility report"), std::string::npos);
  EXPECT_NE(md.find("| sage_open_loop |"), std::string::npos);
  EXPECT_EQ(ReadFile(sharded + "/tables/embodied_by_planner.csv"),
            EmbodiedCsv(AggregateEmbodied(a, EmbodiedGrouping::kPlanner)));
}

}  // namespace
}  // namespace sage
