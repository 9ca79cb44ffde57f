// Every table of experiments/configs/tables on a one-window subset with a tiny untrained model:
// all cells run, every column is filled and finite, the plots are PNGs, and a shard killed
// mid-run resumes to the same merged table as an uninterrupted run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/hash.h"
#include "experiments/lib/shard_runner.h"
#include "experiments/lib/table_cell.h"
#include "experiments/lib/table_report.h"
#include "experiments/lib/table_spec.h"
#include "sage_core/model/checkpoint.h"
#include "sage_core/runtime.h"
#include "tests/model/model_test_util.h"

namespace sage {
namespace {

namespace fs = std::filesystem;

const std::string kConfigDir = std::string(SAGE_SOURCE_DIR) + "/experiments/configs/tables";

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// RFC 4180 fields of one line (quoted fields may hold commas and doubled quotes).
std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

class TablesSmoke : public ::testing::TestWithParam<std::string> {
 protected:
  static void SetUpTestSuite() {
    ConfigureRuntime(1);
    // One folder per process: ctest runs the tests of this suite in parallel processes.
    root_ =
        (fs::temp_directory_path() / ("sage_tables_smoke." + std::to_string(::getpid()))).string();
    fs::remove_all(root_);
    fs::create_directories(root_);
    checkpoint_ = root_ + "/tiny.ckpt";
    torch::manual_seed(5);
    SageModel model(testing::SmallConfig());
    SaveCheckpoint(checkpoint_, model, CheckpointMeta{});
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static TableOverrides Tiny() {
    TableOverrides o;
    o.subset = 1;
    o.num_samples = 2;
    o.stride = 50;  // two denoiser calls per plan
    o.every_checkpoint = checkpoint_;
    return o;
  }

  static TableCellRunnerOptions RunnerOptions() {
    TableCellRunnerOptions o;
    o.data_root = std::string(SAGE_SOURCE_DIR) + "/data";
    // Kept between test runs: building the SDD and ETH/UCY windows once is the slow part.
    o.cache_dir = std::string(SAGE_BINARY_DIR) + "/tests/tables_test_cache";
    return o;
  }

  static std::string root_;
  static std::string checkpoint_;
};
std::string TablesSmoke::root_;
std::string TablesSmoke::checkpoint_;

TEST_P(TablesSmoke, EveryColumnIsFilledAndFinite) {
  const std::string name = GetParam();
  const TableSpec spec = LoadTableSpec(kConfigDir + "/" + name + ".json", Tiny());
  ASSERT_EQ(spec.name, name);
  const std::vector<TableCell> cells = TableCells(spec);
  ASSERT_FALSE(cells.empty());
  // One cell folder for all tables: cells with the same config are shared, as in real runs.
  const std::string cells_dir = root_ + "/cells";
  TableCellRunner runner(RunnerOptions());
  RunShard(cells, {0, 1}, {cells_dir, false, name, {}},
           [&runner](const TableCell& cell) { return runner.Run(cell.config); });
  const std::vector<RowValues> rows =
      AggregateRows(spec, cells, CollectCellResults(cells, cells_dir));
  ASSERT_EQ(rows.size(), spec.rows.size());
  const auto paper = LoadPaperValues(kConfigDir + "/paper_values.json", name);
  ASSERT_FALSE(paper.empty()) << "no paper values for " << name;
  int quoted = 0;
  for (const RowValues& r : rows) {
    if (r.row->quoted) {
      ++quoted;
      ASSERT_TRUE(paper.count(r.row->id)) << "quoted row without paper values: " << r.row->id;
      continue;
    }
    EXPECT_EQ(r.windows, static_cast<int64_t>(r.row->parts.size()));  // one window per part
    EXPECT_GT(r.windows_total, r.windows);
    for (const TableColumn& c : spec.columns) {
      const double v = r.mean.at(c.name);
      if (name == "sdd_roles" && c.metric != "Count" && !std::isfinite(v)) {
        // A role-wise metric is undefined exactly when the window has no entity of the role.
        EXPECT_EQ(r.mean.at("Count/Scene"), 0.0) << r.row->id << " " << c.name;
        continue;
      }
      EXPECT_TRUE(std::isfinite(v)) << name << " row " << r.row->id << " column " << c.name;
    }
  }
  if (name == "main") {
    EXPECT_EQ(quoted, 3);  // Trajectron++ (2) and MID
  }

  const std::string out = root_ + "/out_" + name;
  const TableFiles files = WriteTableOutputs(spec, rows, paper, out, "smoke test");
  const std::string csv = ReadAll(files.csv), md = ReadAll(files.markdown);
  // Header + one line per row; every value of ours present in the CSV, the paper's wherever
  // paper_values.json has it.
  std::vector<std::vector<std::string>> lines;
  std::istringstream csv_in(csv);
  for (std::string line; std::getline(csv_in, line);) lines.push_back(SplitCsvLine(line));
  ASSERT_EQ(lines.size(), rows.size() + 1);
  for (size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(lines[i + 1].size(), lines[0].size()) << csv;
    for (size_t k = 0; k < lines[0].size(); ++k) {
      const std::string& header = lines[0][k];
      const bool ours = std::any_of(spec.columns.begin(), spec.columns.end(),
                                    [&](const TableColumn& c) { return c.name == header; });
      if (ours && !rows[i].row->quoted && name != "sdd_roles") {
        EXPECT_FALSE(lines[i + 1][k].empty()) << name << " " << rows[i].row->id << " " << header;
      }
      const size_t paren = header.rfind(" (paper)");
      if (paren != std::string::npos && paper.count(rows[i].row->id) &&
          paper.at(rows[i].row->id).count(header.substr(0, paren))) {
        EXPECT_FALSE(lines[i + 1][k].empty()) << name << " " << rows[i].row->id << " " << header;
      }
    }
  }
  EXPECT_NE(md.find("| " + spec.label_columns.front() + " |"), std::string::npos);
  if (name != "sdd_roles") {
    EXPECT_EQ(md.find("n/a"), std::string::npos) << md;
  }
  if (!spec.plot.is_null()) {
    const std::string png = ReadAll(files.plot);
    ASSERT_GT(png.size(), 1000u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  } else {
    EXPECT_TRUE(files.plot.empty());
  }
}

INSTANTIATE_TEST_SUITE_P(Tables, TablesSmoke, ::testing::ValuesIn(TableNames()),
                         [](const auto& info) { return info.param; });

TEST_F(TablesSmoke, ResumeAfterAKilledShardGivesTheSameMergedTable) {
  const TableSpec spec = LoadTableSpec(kConfigDir + "/main.json", Tiny());
  const std::vector<TableCell> cells = TableCells(spec);
  ASSERT_GE(cells.size(), 4u);
  const std::string whole = root_ + "/resume_whole", killed = root_ + "/resume_killed";
  fs::remove_all(whole);
  fs::remove_all(killed);
  TableCellRunner runner(RunnerOptions());
  auto run = [&runner](const TableCell& cell) { return runner.Run(cell.config); };
  RunShard(cells, {0, 1}, {whole, false, "whole", {}}, run);

  // Shard 0 of 2 completes; shard 1 is killed after its first cell, then rerun.
  EXPECT_EQ(RunShard(cells, {0, 2}, {killed, false, "s0", {}}, run).ran,
            static_cast<int>((cells.size() + 1) / 2));
  int calls = 0;
  EXPECT_THROW(RunShard(cells, {1, 2}, {killed, false, "s1", {}},
                        [&](const TableCell& cell) {
                          if (calls++ == 1) throw std::runtime_error("killed");
                          return runner.Run(cell.config);
                        }),
               std::runtime_error);
  EXPECT_THROW(CollectCellResults(cells, killed), std::runtime_error);  // a cell is missing
  const ShardRunReport resumed = RunShard(cells, {1, 2}, {killed, false, "s1", {}}, run);
  EXPECT_EQ(resumed.skipped, 1);
  EXPECT_EQ(resumed.ran, resumed.assigned - 1);

  const auto paper = LoadPaperValues(kConfigDir + "/paper_values.json", "main");
  const auto a =
      WriteTableOutputs(spec, AggregateRows(spec, cells, CollectCellResults(cells, whole)), paper,
                        whole + "/out", "");
  const auto b =
      WriteTableOutputs(spec, AggregateRows(spec, cells, CollectCellResults(cells, killed)), paper,
                        killed + "/out", "");
  EXPECT_EQ(ReadAll(a.csv), ReadAll(b.csv));
  EXPECT_EQ(ReadAll(a.markdown), ReadAll(b.markdown));
}

TEST(TablesSpec, EveryKthSubsetIsDeterministicAndBounded) {
  EXPECT_EQ(EveryKthSubset(10, 3), (std::vector<int64_t>{0, 4, 8}));
  EXPECT_EQ(EveryKthSubset(10, 5), (std::vector<int64_t>{0, 2, 4, 6, 8}));
  EXPECT_EQ(EveryKthSubset(4, 0), (std::vector<int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(EveryKthSubset(4, 9), (std::vector<int64_t>{0, 1, 2, 3}));
  EXPECT_TRUE(EveryKthSubset(0, 3).empty());
  EXPECT_NE(WindowPlanSeed(1, 0), WindowPlanSeed(1, 1));
  EXPECT_NE(WindowPlanSeed(1, 0), WindowPlanSeed(2, 0));
}

// Cells are keyed by their inputs' content: other data files or another checkpoint give other
// cells, the same content under another root the same cells.
TEST(TablesSpec, PinnedInputsKeyTheCellsByTheDataFilesAndTheCheckpoint) {
  const fs::path dir = fs::temp_directory_path() / "sage_tables_pinned";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string fixture = std::string(SAGE_SOURCE_DIR) + "/tests/data/fixtures/data";
  fs::copy(fixture, dir / "a", fs::copy_options::recursive);
  fs::copy(fixture, dir / "b", fs::copy_options::recursive);
  {
    std::ofstream ckpt(dir / "m.ckpt");
    ckpt << "one";
  }
  const nlohmann::json table = {
      {"name", "t"},
      {"title", "T"},
      {"label_columns", {"Method"}},
      {"columns", {"CR"}},
      {"checkpoints", {{"sdd", (dir / "m.ckpt").string()}}},
      {"rows",
       {{{"id", "a"},
         {"labels", {{"Method", "SAGE"}}},
         {"planner", {{"name", "sage"}}},
         {"parts", {{{"source", "dataset"}, {"dataset", "sdd/raw/test"}}}}},
        {{"id", "b"},
         {"labels", {{"Method", "SF"}}},
         {"planner", {{"name", "social_force"}}},
         {"parts", {{{"source", "dataset"}, {"dataset", "sdd/raw/test"}}}}}}}};
  auto keys = [&](const std::string& root) {
    TableSpec spec = ParseTableSpec(table, "t.json");
    PinTableInputs(spec, (dir / root).string());
    EXPECT_EQ(spec.rows[0].parts[0]["planner"]["checkpoint_sha256"], Sha256File(dir / "m.ckpt"));
    EXPECT_FALSE(spec.rows[1].parts[0]["planner"].contains("checkpoint_sha256"));
    EXPECT_EQ(spec.rows[0].parts[0]["data"]["files_sha256"].get<std::string>().size(), 64u);
    std::vector<std::string> out;
    for (const TableCell& cell : TableCells(spec)) out.push_back(cell.key);
    return out;
  };
  const std::vector<std::string> a = keys("a");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(keys("b"), a) << "the same files under another root are the same cells";
  {
    std::ofstream edit(dir / "b/sdd/from_raw/toy_video0.csv", std::ios::app);
    edit << "240,1,210.0,200.0,Pedestrian\n";
  }
  const std::vector<std::string> edited = keys("b");
  EXPECT_NE(edited[0], a[0]);
  EXPECT_NE(edited[1], a[1]);
  {
    std::ofstream ckpt(dir / "m.ckpt");
    ckpt << "two";
  }
  const std::vector<std::string> retrained = keys("a");
  EXPECT_NE(retrained[0], a[0]) << "another checkpoint, another SAGE cell";
  EXPECT_EQ(retrained[1], a[1]) << "the baseline does not depend on it";
  fs::remove(dir / "m.ckpt");
  TableSpec spec = ParseTableSpec(table, "t.json");
  try {
    PinTableInputs(spec, (dir / "a").string());
    ADD_FAILURE() << "a missing checkpoint was accepted";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find("t.json: row 'a': checkpoint: "), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(TablesSpec, BadDefinitionsNameTheFileAndField) {
  const nlohmann::json good = {
      {"name", "t"},
      {"title", "T"},
      {"label_columns", {"Method"}},
      {"columns", {"CR"}},
      {"checkpoints", {{"sdd", "x.ckpt"}}},
      {"rows",
       {{{"id", "a"},
         {"labels", {{"Method", "SAGE"}}},
         {"planner", {{"name", "sage"}}},
         {"parts", {{{"source", "dataset"}, {"dataset", "sdd/raw/test"}, {"subset", 3}}}}}}}};
  const TableSpec spec = ParseTableSpec(good, "t.json");
  ASSERT_EQ(spec.rows.size(), 1u);
  EXPECT_EQ(spec.rows[0].parts[0]["planner"]["checkpoint"], "x.ckpt");
  EXPECT_EQ(spec.rows[0].parts[0]["subset"], 3);
  EXPECT_EQ(TableCells(spec).size(), 1u);
  // A --checkpoint override reaches the cells and the provenance's list alike.
  TableOverrides replaced;
  replaced.checkpoints["sdd"] = "y.ckpt";
  const TableSpec overridden = ParseTableSpec(good, "t.json", replaced);
  EXPECT_EQ(overridden.rows[0].parts[0]["planner"]["checkpoint"], "y.ckpt");
  EXPECT_EQ(overridden.checkpoints.at("sdd"), "y.ckpt");

  // ETH/UCY windows built with another pseudo-role strategy take that strategy's model.
  nlohmann::json eth = good;
  eth["checkpoints"] = {{"eth_ucy/hotel", "st.ckpt"}, {"eth_ucy/hotel/all_pha", "pha.ckpt"}};
  eth["rows"][0]["parts"] = {
      {{"source", "dataset"}, {"dataset", "eth_ucy/hotel/test"}},
      {{"source", "dataset"}, {"dataset", "eth_ucy/hotel/test"}, {"pseudo_roles", "all_pha"}}};
  const TableSpec by_roles = ParseTableSpec(eth, "t.json");
  EXPECT_EQ(by_roles.rows[0].parts[0]["planner"]["checkpoint"], "st.ckpt");
  EXPECT_EQ(by_roles.rows[0].parts[1]["planner"]["checkpoint"], "pha.ckpt");

  auto expect_error = [&](nlohmann::json j, const std::string& fragment) {
    try {
      ParseTableSpec(j, "t.json");
      ADD_FAILURE() << "accepted: " << j.dump();
    } catch (const std::exception& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("t.json"), std::string::npos) << m;
      EXPECT_NE(m.find(fragment), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  };
  nlohmann::json j = good;
  j["rows"][0]["planner"]["name"] = "magic";
  expect_error(j, "rows[0].planner.name");
  j = good;
  j["rows"][0]["planner"]["lambda"] = "big";
  expect_error(j, "lambda");
  j = good;
  j["checkpoints"] = nlohmann::json::object();
  expect_error(j, "no checkpoint for 'sdd'");
  j = eth;
  j["checkpoints"].erase("eth_ucy/hotel/all_pha");
  expect_error(j, "no checkpoint for 'eth_ucy/hotel/all_pha'");
  j = good;
  j["rows"][0]["parts"][0]["dataset"] = "kitti/test";
  expect_error(j, "dataset");
  j = good;
  j["rows"][0]["labels"] = {{"Other", "x"}};
  expect_error(j, "labels.Method");
  j = good;
  j["rows"].push_back(good["rows"][0]);
  expect_error(j, "appears twice");
  j = good;
  j["extra"] = 1;
  expect_error(j, "extra");
  j = good;
  j["plot"] = {{"kind", "pie"}};
  expect_error(j, "plot.kind");
  j = good;
  j["plot"] = {{"kind", "lambda_curves"}, {"x", "Method"}, {"left", {"CR"}}, {"right", {"ADE"}}};
  expect_error(j, "plot.right");
  EXPECT_THROW(LoadTableSpec(kConfigDir + "/no_such_table.json"), TableError);
}

}  // namespace
}  // namespace sage
