#include "experiments/lib/shard_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

namespace sage {
namespace {

namespace fs = std::filesystem;

std::string FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("sage_shard_runner_" + name);
  fs::remove_all(dir);
  return dir.string();
}

std::vector<TableCell> Cells(int n) {
  std::vector<TableCell> cells;
  for (int i = 0; i < n; ++i) cells.push_back({"cell_" + std::to_string(i), {{"x", i}}});
  return cells;
}

nlohmann::json Square(const TableCell& cell) {
  const int x = cell.config.at("x");
  return {{"y", x * x}};
}

TEST(ShardRunner, ParsesShardsAndRejectsNonsense) {
  const ShardSpec s = ParseShard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  for (const char* bad : {"", "3", "5/5", "-1/4", "1/0", "1/4x", "a/b"}) {
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
  }
}

TEST(ShardRunner, ShardsPartitionTheCellsAndMergeEqualsOneRun) {
  const std::vector<TableCell> cells = Cells(7);
  const std::string sharded = FreshDir("sharded"), whole = FreshDir("whole");
  int ran = 0;
  for (int i = 0; i < 3; ++i) {
    ran += RunShard(cells, {i, 3}, {sharded, false, "t", {}}, Square).ran;
  }
  EXPECT_EQ(ran, 7);
  RunShard(cells, {0, 1}, {whole, false, "t", {}}, Square);
  const auto a = CollectCellResults(cells, sharded), b = CollectCellResults(cells, whole);
  ASSERT_EQ(a.size(), 7u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a[4]["y"], 16);
  EXPECT_EQ(a[4]["key"], "cell_4");
}

TEST(ShardRunner, AKilledShardResumesWhereItStopped) {
  const std::vector<TableCell> cells = Cells(6);
  const std::string dir = FreshDir("killed");
  int calls = 0;
  auto dies_on_third = [&](const TableCell& cell) {
    if (++calls == 3) throw std::runtime_error("killed");
    return Square(cell);
  };
  EXPECT_THROW(RunShard(cells, {0, 1}, {dir, false, "t", {}}, dies_on_third), std::runtime_error);
  EXPECT_THROW(CollectCellResults(cells, dir), std::runtime_error);  // 4 missing
  // A partial merge takes the two finished cells and names the four others.
  std::vector<std::string> missing;
  const auto partial = CollectCellResults(cells, dir, &missing);
  ASSERT_EQ(partial.size(), 2u);
  EXPECT_EQ(partial[0]["key"], cells[0].key);
  EXPECT_EQ(missing.size(), 4u);
  EXPECT_EQ(missing[0], cells[2].key);
  calls = 0;
  const ShardRunReport resumed = RunShard(cells, {0, 1}, {dir, false, "t", {}}, Square);
  EXPECT_EQ(resumed.skipped, 2);
  EXPECT_EQ(resumed.ran, 4);
  const std::string whole = FreshDir("killed_whole");
  RunShard(cells, {0, 1}, {whole, false, "t", {}}, Square);
  EXPECT_EQ(CollectCellResults(cells, dir), CollectCellResults(cells, whole));
}

TEST(ShardRunner, MissingCellsAreNamedAndChangedTablesRefused) {
  const std::vector<TableCell> cells = Cells(4);
  const std::string dir = FreshDir("missing");
  RunShard(cells, {0, 2}, {dir, false, "t", {}}, Square);
  try {
    CollectCellResults(cells, dir);
    FAIL() << "expected missing cells";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("2 of 4 cells"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cell_1"), std::string::npos) << e.what();
  }
  RunShard(cells, {1, 2}, {dir, false, "t", {}}, Square);
  std::vector<TableCell> changed = cells;
  changed[2].config["x"] = 99;
  EXPECT_THROW(CollectCellResults(changed, dir), std::runtime_error);
}

// A result is reused only by the code that made it: after a code change the rerun recomputes the
// cell and the merge refuses the old result, unless told that any code will do.
TEST(ShardRunner, CellsOfOtherCodeAreRerunAndRefusedAtTheMerge) {
  const std::vector<TableCell> cells = Cells(3);
  const std::string dir = FreshDir("code");
  const CellCodeCheck a{"sha256:aaa", false}, b{"sha256:bbb", false};
  EXPECT_EQ(RunShard(cells, {0, 1}, {dir, false, "t", a}, Square).ran, 3);
  const ShardRunReport same = RunShard(cells, {0, 1}, {dir, false, "t", a}, Square);
  EXPECT_EQ(same.skipped, 3);
  EXPECT_EQ(same.ran, 0);
  EXPECT_EQ(CollectCellResults(cells, dir, nullptr, a)[2].at("code_version"), "sha256:aaa");
  try {
    CollectCellResults(cells, dir, nullptr, b);
    FAIL() << "results of other code merged";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cell_0.json: code_version: run by other code "
                                         "(sha256:aaa) than this program (sha256:bbb)"),
              std::string::npos)
        << e.what();
  }
  CellCodeCheck any = b;
  any.any_code = true;
  EXPECT_EQ(RunShard(cells, {0, 1}, {dir, false, "t", any}, Square).skipped, 3);
  EXPECT_EQ(CollectCellResults(cells, dir, nullptr, any).size(), 3u);

  // Code b reruns one shard: its cells are replaced, and the table mixes two versions until the
  // other shard is rerun too.
  const ShardRunReport rerun = RunShard(cells, {0, 2}, {dir, false, "t", b}, Square);
  EXPECT_EQ(rerun.stale, 2);
  EXPECT_EQ(rerun.ran, 2);
  EXPECT_EQ(rerun.skipped, 0);
  EXPECT_THROW(CollectCellResults(cells, dir, nullptr, b), std::runtime_error);  // cell_1 is a's
  EXPECT_EQ(CountCodeVersions(CollectCellResults(cells, dir, nullptr, any)), 2);
  RunShard(cells, {1, 2}, {dir, false, "t", b}, Square);
  const std::vector<nlohmann::json> merged = CollectCellResults(cells, dir, nullptr, b);
  EXPECT_EQ(CountCodeVersions(merged), 1);
  EXPECT_EQ(merged[1].at("y"), 1);

  // Results written before the code was recorded are other code too.
  const std::string old = FreshDir("code_unrecorded");
  RunShard(cells, {0, 1}, {old, false, "t", {}}, Square);
  EXPECT_EQ(RunShard(cells, {0, 1}, {old, false, "t", a}, Square).stale, 3);
}

TEST(ShardRunner, KeysMustBeUniqueAndFileSafe) {
  const std::string dir = FreshDir("keys");
  EXPECT_THROW(RunShard({{"a/b", {}}}, {0, 1}, {dir, false, "t", {}}, Square),
               std::invalid_argument);
  EXPECT_THROW(RunShard({{"a", {}}, {"a", {}}}, {0, 1}, {dir, false, "t", {}}, Square),
               std::invalid_argument);
}

}  // namespace
}  // namespace sage
