// The embodied suite: config parsing, cells, one closed-loop episode per planner with finite
// metrics, SDD replays whose robots replace proxy agents, and failing planners recorded as such.
#include "experiments/lib/embodied_suite.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <set>

#include "embodied_test_util.h"
#include "experiments/lib/embodied_aggregate.h"
#include "sage_core/data/sdd_box_sizes.h"
#include "sage_core/data/sdd_reader.h"
#include "sage_core/planners/constant_velocity.h"
#include "sage_core/sim/sdd_replay_scenario.h"

namespace sage {
namespace {

using testing::EmbodiedTempDir;
using testing::ExpectFinite;
using testing::SmokeContext;
using testing::SmokeSuite;

// Values that are not applicable in some episodes (no reached goal, nobody in range).
const std::set<std::string> kNullable = {"time_to_goal", "min_entity_distance",
                                         "min_entity_clearance", "min_robot_distance",
                                         "min_wall_clearance"};

std::string ConfigError(const std::string& text) {
  try {
    ParseEmbodiedSuiteConfig(text, "suite.json");
  } catch (const EmbodiedConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(EmbodiedSuiteTest, SmokeConfigGivesEveryCellAndBadFieldsAreNamed) {
  const EmbodiedSuiteConfig c = SmokeSuite();
  EXPECT_EQ(c.planners.size(), 6u);
  EXPECT_THROW(EmbodiedCells(c, ""), EmbodiedConfigError);  // SAGE needs a checkpoint
  const std::vector<TableCell> cells = EmbodiedCells(c, "abc");
  ASSERT_EQ(cells.size(), 6u * 2 * 2 * 1);
  EXPECT_EQ(cells[0].key, "sage.controlled.nr1.s0");
  EXPECT_EQ(cells[0].config["checkpoint_sha256"], "abc");
  EXPECT_EQ(cells[2].key, "sage.sdd.nr1.s0");
  EXPECT_EQ(cells[2].config["sdd_file"], "sdd/from_raw/gates_video2.csv");
  EXPECT_FALSE(cells.back().config.contains("checkpoint_sha256"));  // social_force

  const std::string ok =
      R"({"schema": "sage-embodied/1", "name": "t", "planners": ["social_force"],
          "scene_sets": ["controlled"], "robots": [1], "seeds": [0])";
  EXPECT_EQ(ConfigError(ok + "}"), "no error");
  EXPECT_EQ(ConfigError(ok + R"(, "durration": 3})")
                .rfind("suite.json: durration: unknown key (allowed: ", 0),
            0u);
  EXPECT_EQ(ConfigError(ok + R"(, "duration": -1})"),
            "suite.json: duration: -1 is outside [0.4, 600]");
  EXPECT_NE(ConfigError(R"({"schema": "sage-embodied/1", "name": "t", "planners": ["magic"],
                           "scene_sets": ["controlled"], "robots": [1], "seeds": [0]})")
                .find("suite.json: planners[0]: unknown 'magic'"),
            std::string::npos);
  EXPECT_EQ(ConfigError("{").rfind("suite.json: line 1, column ", 0), 0u) << ConfigError("{");
  EXPECT_EQ(ConfigError(R"({"schema": "sage-embodied/1", "name": "t", "planners": ["sage"],
                           "scene_sets": ["sdd"], "robots": [1], "seeds": [0]})"),
            "suite.json: sdd: missing (scene_sets has \"sdd\")");
  EXPECT_EQ(ConfigError(R"({"schema": "sage-embodied/1", "name": "t", "planners": ["sage"],
                           "scene_sets": ["controlled"], "robots": [0], "seeds": [0]})"),
            "suite.json: robots[0]: 0 is outside [1, 64]");
}

TEST(EmbodiedSuiteTest, EveryShippedSuiteParsesToTheCellCountItsDescriptionStates) {
  int checked = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(SAGE_SOURCE_DIR "/experiments/configs")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("embodied_", 0) != 0 || entry.path().extension() != ".json") continue;
    SCOPED_TRACE(name);
    const EmbodiedSuiteConfig config = LoadEmbodiedSuiteConfig(entry.path().string());
    const std::vector<TableCell> cells = EmbodiedCells(config, "sha");
    std::set<std::string> keys;
    for (const TableCell& cell : cells) keys.insert(cell.key);
    EXPECT_EQ(keys.size(), cells.size());
    const nlohmann::json root = nlohmann::json::parse(std::ifstream(entry.path()));
    const std::string description = root.value("description", "");
    const std::smatch match = [&] {
      std::smatch m;
      std::regex_search(description, m, std::regex("([0-9]+) cells\\."));
      return m;
    }();
    if (match.empty()) continue;
    EXPECT_EQ(cells.size(), std::stoul(match[1].str()));
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

TEST(EmbodiedSuiteTest, CrowdMixReachesTheCellsAndTheirScenesAndBadSharesAreNamed) {
  const std::string ok =
      R"({"schema": "sage-embodied/1", "name": "t", "planners": ["social_force"],
          "scene_sets": ["controlled"], "robots": [1], "seeds": [3], "entities": 12)";
  EXPECT_EQ(ConfigError(ok + R"(, "crowd": {"routes": "twice"}})"),
            "suite.json: crowd.routes: unknown 'twice' (expected loop or once)");
  EXPECT_EQ(ConfigError(ok + R"(, "crowd": {"invisible_share": 1.5}})"),
            "suite.json: crowd.invisible_share: 1.5 is outside [0, 1]");
  EXPECT_EQ(ConfigError(ok + R"(, "crowd": {"invisible_share": 0.6, "hurried_share": 0.6}})"),
            "suite.json: crowd.invisible_share: the three shares must sum to at most 1");
  EXPECT_EQ(ConfigError(ok + R"(, "crowd": {"shares": 1}})")
                .rfind("suite.json: crowd.shares: unknown key", 0),
            0u);

  // Without a crowd object the cells keep the configs (and so the results) they had.
  const EmbodiedSuiteConfig plain = ParseEmbodiedSuiteConfig(ok + "}", "suite.json");
  EXPECT_FALSE(EmbodiedCells(plain, "")[0].config.contains("crowd"));
  const EmbodiedSuiteConfig mixed = ParseEmbodiedSuiteConfig(
      ok + R"(, "crowd": {"routes": "once", "invisible_share": 0.25}})", "suite.json");
  const TableCell cell = EmbodiedCells(mixed, "")[0];
  ASSERT_TRUE(cell.config.contains("crowd"));
  EXPECT_EQ(cell.config["crowd"]["routes"], "once");
  const EmbodiedCell typed = EmbodiedCellFromJson(cell.config, "cell");
  EXPECT_EQ(typed.crowd.routes, EntityRouteMode::kOnce);
  EXPECT_DOUBLE_EQ(typed.crowd.invisible_share, 0.25);

  const Scenario before =
      EmbodiedCellScenario(EmbodiedCellFromJson(EmbodiedCells(plain, "")[0].config, "cell"), "");
  const Scenario after = EmbodiedCellScenario(typed, "");
  ASSERT_EQ(before.entities.size(), after.entities.size());
  int invisible = 0, simulated = 0;
  for (size_t k = 0; k < after.entities.size(); ++k) {
    if (!after.entities[k].behaviour) continue;
    ++simulated;
    EXPECT_TRUE(before.entities[k].behaviour->loop);
    EXPECT_FALSE(after.entities[k].behaviour->loop);
    EXPECT_LE(after.entities[k].behaviour->waypoints.size(),
              before.entities[k].behaviour->waypoints.size());
    invisible += after.entities[k].behaviour->robot_awareness == RobotAwareness::kInvisible;
  }
  EXPECT_EQ(invisible, static_cast<int>(std::lround(0.25 * simulated)));
  // The same cell draws the same entities (the mix is seeded by the episode).
  EXPECT_EQ(ScenarioToJson(after), ScenarioToJson(EmbodiedCellScenario(typed, "")));
}

// A suite of SAGE and Social Force, one cell each, without its closing brace: the tests add a
// "sage" object (or nothing) and close it.
constexpr char kSageAndSocialForceSuite[] =
    R"({"schema": "sage-embodied/1", "name": "t", "planners": ["sage", "social_force"],
        "scene_sets": ["controlled"], "robots": [1], "seeds": [3])";

// The cells of kSageAndSocialForceSuite with `rest` (further keys and the closing brace).
std::vector<TableCell> SuiteCells(const std::string& rest) {
  return EmbodiedCells(
      ParseEmbodiedSuiteConfig(std::string(kSageAndSocialForceSuite) + rest, "suite.json"), "abc");
}

TEST(EmbodiedSuiteTest, SageSelectionReachesTheCellsOnlyWhenNotThePapersRule) {
  const std::string ok = kSageAndSocialForceSuite;
  EXPECT_EQ(ConfigError(ok + R"(, "sage": {"selection": "nearest"}})"),
            "suite.json: sage.selection: unknown rule 'nearest' (known: lowest_energy, consistent, "
            "progress, safe, safe_progress)");
  EXPECT_EQ(ConfigError(ok + R"(, "sage": {"consistency_weight": -1}})")
                .rfind("suite.json: sage.consistency_weight: ", 0),
            0u);
  // The paper's rule leaves the cells as they were (their finished results stay valid).
  const std::vector<TableCell> plain = SuiteCells("}");
  EXPECT_FALSE(plain[0].config.contains("selection"));
  const std::vector<TableCell> kept =
      SuiteCells(R"(, "sage": {"selection": "consistent", "consistency_weight": 2}})");
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].config["selection"], "consistent");
  EXPECT_NE(kept[0].config.dump(), plain[0].config.dump());  // another key's result
  EXPECT_FALSE(kept[1].config.contains("selection"));        // Social Force has no samples
  const EmbodiedCell typed = EmbodiedCellFromJson(kept[0].config, "cell");
  EXPECT_EQ(typed.selection, "consistent");
  EXPECT_DOUBLE_EQ(typed.consistency_weight, 2.0);
  EXPECT_FALSE(kept[0].config.contains("safety_margin"));  // only the safe rule's
  const std::vector<TableCell> safe =
      SuiteCells(R"(, "sage": {"selection": "safe", "safety_margin": 0.2}})");
  EXPECT_DOUBLE_EQ(EmbodiedCellFromJson(safe[0].config, "cell").safety_margin, 0.2);
  EXPECT_EQ(ConfigError(ok + R"(, "sage": {"safety_margin": 20}})")
                .rfind("suite.json: sage.safety_margin: ", 0),
            0u);
}

TEST(EmbodiedSuiteTest, GoalFrameReachesTheSageCellsOnlyWhenAsked) {
  const std::string ok = kSageAndSocialForceSuite;
  EXPECT_EQ(ConfigError(ok + R"(, "sage": {"frame": "ego"}})"),
            "suite.json: sage.frame: unknown frame 'ego' (known: world, goal)");
  const std::vector<TableCell> plain = SuiteCells("}");
  EXPECT_FALSE(plain[0].config.contains("frame"));  // world-frame cells keep their keys
  const std::vector<TableCell> goal = SuiteCells(R"(, "sage": {"frame": "goal"}})");
  ASSERT_EQ(goal.size(), 2u);
  EXPECT_EQ(goal[0].config["frame"], "goal");
  EXPECT_FALSE(goal[1].config.contains("frame"));  // Social Force samples nothing
  EXPECT_EQ(EmbodiedCellFromJson(goal[0].config, "cell").frame, "goal");
  nlohmann::json bad = goal[0].config;
  bad["frame"] = "robot";
  try {
    EmbodiedCellFromJson(bad, "cell.json");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("frame: unknown frame 'robot'"), std::string::npos)
        << e.what();
  }
}

TEST(EmbodiedSuiteTest, ArrivalThroughReachesTheSageCellsOnlyWhenAsked) {
  const std::string ok = kSageAndSocialForceSuite;
  EXPECT_EQ(ConfigError(ok + R"(, "sage": {"arrival": "stop"}})"),
            "suite.json: sage.arrival: unknown arrival 'stop' (known: model, through)");
  const std::vector<TableCell> plain = SuiteCells("}");
  EXPECT_FALSE(plain[0].config.contains("arrival"));  // the model's arrival keeps the keys
  const std::vector<TableCell> through = SuiteCells(R"(, "sage": {"arrival": "through"}})");
  ASSERT_EQ(through.size(), 2u);
  EXPECT_EQ(through[0].config["arrival"], "through");
  EXPECT_FALSE(through[1].config.contains("arrival"));  // Social Force samples nothing
  EXPECT_EQ(EmbodiedCellFromJson(through[0].config, "cell").arrival, "through");
  nlohmann::json bad = through[0].config;
  bad["arrival"] = 3;
  EXPECT_THROW(EmbodiedCellFromJson(bad, "cell.json"), std::exception);
  // The stall weight and the passage rule likewise.
  EXPECT_FALSE(plain[0].config.contains("stall_progress_weight"));
  EXPECT_FALSE(plain[0].config.contains("passage_give_way"));
  const std::vector<TableCell> both =
      SuiteCells(R"(, "sage": {"stall_progress_weight": 5, "passage_give_way": true}})");
  EXPECT_EQ(both[0].config["stall_progress_weight"], 5.0);
  EXPECT_EQ(both[0].config["passage_give_way"], true);
  const EmbodiedCell cell = EmbodiedCellFromJson(both[0].config, "cell");
  EXPECT_DOUBLE_EQ(cell.stall_progress_weight, 5.0);
  EXPECT_TRUE(cell.passage_give_way);
  EXPECT_EQ(ConfigError(ok + R"(, "sage": {"stall_progress_weight": -1}})")
                .rfind("suite.json: sage.stall_progress_weight: ", 0),
            0u);
}

TEST(EmbodiedSuiteTest, CollisionMonitorReachesEveryPlannersCellsOnlyWhenAsked) {
  const std::string ok = kSageAndSocialForceSuite;
  const std::vector<TableCell> plain = SuiteCells("}");
  EXPECT_FALSE(plain[0].config.contains("collision_monitor"));  // the suites before it keep keys
  EXPECT_FALSE(plain[1].config.contains("collision_monitor"));
  const std::vector<TableCell> on = SuiteCells(
      R"(, "collision_monitor": {"horizon": 0.5, "margin": 0.02, "predict_bodies": false}})");
  ASSERT_EQ(on.size(), 2u);
  for (const TableCell& cell : on) {  // SAGE and Social Force alike
    const EmbodiedCell read = EmbodiedCellFromJson(cell.config, "cell");
    ASSERT_TRUE(read.collision_monitor.has_value()) << cell.key;
    EXPECT_DOUBLE_EQ(read.collision_monitor->horizon, 0.5);
    EXPECT_DOUBLE_EQ(read.collision_monitor->step, 0.1);  // the default, written out
    EXPECT_DOUBLE_EQ(read.collision_monitor->margin, 0.02);
    EXPECT_FALSE(read.collision_monitor->predict_bodies);
  }
  EXPECT_NE(on[0].config, plain[0].config);  // so its results are not taken for the plain ones
  EXPECT_EQ(ConfigError(ok + R"(, "collision_monitor": {"margin": -1}})"),
            "suite.json: collision_monitor.margin: -1 is outside [0, 2]");
  EXPECT_EQ(ConfigError(ok + R"(, "collision_monitor": {"horizon": 0.1, "step": 0.2}})"),
            "suite.json: collision_monitor.step: must not exceed the horizon");
  EXPECT_EQ(ConfigError(ok + R"(, "collision_monitor": {"horizon": "long"}})")
                .rfind("suite.json: collision_monitor.horizon: ", 0),
            0u);
  EXPECT_EQ(ConfigError(ok + R"(, "collision_monitor": {"radius": 1}})")
                .rfind("suite.json: collision_monitor", 0),
            0u);
}

TEST(EmbodiedSuiteTest, Bf16PrecisionReachesTheSageCellsOnlyWhenAsked) {
  const std::string ok = kSageAndSocialForceSuite;
  EXPECT_EQ(ConfigError(ok + R"(, "sage": {"precision": "fp8"}})"),
            "suite.json: sage.precision: unknown precision 'fp8' (known: float32, bf16)");
  const std::vector<TableCell> plain = SuiteCells("}");
  EXPECT_FALSE(plain[0].config.contains("precision"));  // float32 cells keep their keys
  const std::vector<TableCell> bf16 = SuiteCells(R"(, "sage": {"precision": "bf16"}})");
  EXPECT_EQ(bf16[0].config["precision"], "bf16");
  EXPECT_FALSE(bf16[1].config.contains("precision"));  // Social Force
  EXPECT_EQ(EmbodiedCellFromJson(bf16[0].config, "cell").precision, "bf16");
}

TEST(EmbodiedSuiteTest, EveryPlannerRunsATinyClosedLoopEpisodeWithFiniteMetrics) {
  const std::string out = EmbodiedTempDir("planners");
  const EmbodiedRunContext context = SmokeContext(out);
  for (const TableCell& cell : EmbodiedCells(SmokeSuite(), "sha")) {
    if (cell.config["scene_set"] != "controlled" || cell.config["n_robots"] != 2) continue;
    SCOPED_TRACE(cell.key);
    const nlohmann::json r = RunEmbodiedCell(cell, context);
    ASSERT_EQ(r["status"], "completed") << r.dump();
    ExpectFinite(r, kNullable);
    ASSERT_EQ(r["robots"].size(), 2u);
    EXPECT_NEAR(r["sim_time"].get<double>(), 2.0, 1e-9);
    const int calls = r["planner_stats"]["calls"];
    // Replanning every 0.4 s over 2 s plans at t = 0, 0.4, ..., 2.0; open loop plans once.
    EXPECT_EQ(calls, cell.config["planner"] == "sage_open_loop" ? 1 : 6);
    EXPECT_GT(r["robots"][0]["plan_violation_rate"]["steps"].get<int>(), 0);
    EXPECT_GT(r["robots"][0]["tracking_error"]["samples"].get<int>(), 0);
    for (const EmbodiedMetricInfo& m : EmbodiedMetrics()) {
      ASSERT_TRUE(r["episode"].contains(m.name)) << m.name;
      if (!kNullable.count(m.name)) {
        EXPECT_TRUE(r["episode"][m.name].is_number()) << m.name;
      }
    }
    EXPECT_TRUE(std::filesystem::exists(out + "/episodes/" + cell.key + "/summary.json"));
  }
}

TEST(EmbodiedSuiteTest, SddReplayRobotsReplaceMovingProxiesAndEntitiesReplay) {
  const std::string root = SAGE_SOURCE_DIR "/data";
  const Recording recording = LoadSddRecording(
      root + "/sdd/from_raw/gates_video2.csv", "sdd/from_raw/gates_video2.csv", SddProtocol::kRaw,
      SddBoxSizes::Load(root + "/sdd/from_raw/track_box_sizes.csv"));
  SddReplayOptions options;
  options.num_robots = 3;
  options.seed = 4;
  options.duration = 8.0;
  const Scenario s = SddReplayScenario(recording, options);
  ASSERT_EQ(s.robots.size(), 3u);
  EXPECT_EQ(s.profile.name, "sdd");
  EXPECT_GT(s.entities.size(), 0u);
  EXPECT_LE(s.entities.size(), 12u);
  const Layout layout = MakeLayout(s.layout);
  for (const RobotSpec& r : s.robots) {
    // Goal = the proxy's position 12 steps (4.8 s) after t0, which is the robot's start.
    ASSERT_TRUE(r.expert.has_value());
    ASSERT_EQ(r.expert->points.size(), 13u);
    EXPECT_EQ(r.expert->points.front(), r.start);
    EXPECT_EQ(r.expert->points.back(), r.goal);
    EXPECT_GE((r.goal - r.start).norm(), options.min_travel);
    EXPECT_TRUE(layout.IsFree(r.start, 0.4));
    EXPECT_TRUE(layout.IsFree(r.goal, 0.4));
  }
  for (const EntitySpec& e : s.entities) {
    ASSERT_TRUE(e.trajectory.has_value());
    EXPECT_FALSE(e.behaviour.has_value());
    EXPECT_LE(e.trajectory->EndTime(), options.duration + 1e-9);
    for (const auto& p : e.trajectory->points) EXPECT_TRUE(layout.IsFree(p, 0.0));
  }
  // Deterministic per seed; another seed picks another window.
  EXPECT_EQ(ScenarioToJson(SddReplayScenario(recording, options)), ScenarioToJson(s));
  options.seed = 5;
  EXPECT_NE(ScenarioToJson(SddReplayScenario(recording, options)), ScenarioToJson(s));
  options.num_robots = 400;
  EXPECT_THROW(SddReplayScenario(recording, options), SddReplayError);
}

Scenario OpenArena() {
  Scenario s;
  s.name = "open";
  s.seed = 3;
  s.duration = 2.0;
  s.layout.type = LayoutType::kOpen;
  RobotSpec robot;
  robot.name = "r0";
  robot.start = {-5.0, 0.0};
  robot.goal = {5.0, 0.0};
  s.robots.push_back(robot);
  return s;
}

TEST(EmbodiedSuiteTest, TrackingErrorComparesEveryPlanBeforeItsSuccessor) {
  const Scenario scenario = OpenArena();
  ConstantVelocityOptions options;
  options.mode = ConstantVelocityOptions::Mode::kTowardGoal;
  options.cruise_speed = 1.0;
  const std::string out = EmbodiedTempDir("tracking");
  {
    // Open loop: every step of the single plan is compared.
    ConstantVelocityPlanner planner(options);
    EpisodeConfig config;
    config.open_loop = true;
    config.stop_when_done = false;
    const EpisodeResult r = RunEpisode(scenario, planner, config, out + "/open");
    ASSERT_FALSE(r.failed) << r.failure;
    EXPECT_EQ(r.robots[0].tracking_samples, 5);  // steps at 0.4, ..., 2.0 s
    // A robot starting from rest lags a plan that starts at 1 m/s.
    EXPECT_GT(r.robots[0].max_tracking_error, 0.01);
  }
  {
    // Closed loop: plans at 0, 0.4, ..., 2.0 s; each but the last has its first step compared
    // on the tick its successor is issued.
    ConstantVelocityPlanner planner(options);
    EpisodeConfig config;
    config.stop_when_done = false;
    const EpisodeResult r = RunEpisode(scenario, planner, config, out + "/closed");
    ASSERT_FALSE(r.failed) << r.failure;
    EXPECT_EQ(r.planner.calls, 6);
    EXPECT_EQ(r.robots[0].tracking_samples, 5);
    EXPECT_GT(r.robots[0].mean_tracking_error, 0.0);
    EXPECT_LT(r.robots[0].mean_tracking_error, 0.4);  // a one-step (0.4 s, 0.4 m) lag at most
  }
}

class ThrowingPlanner : public Planner {
 public:
  std::string Name() const override { return "throwing"; }
  PlanSet Plan(const Observation&, uint64_t) override { throw std::runtime_error("out of ideas"); }
};

class NanPlanner : public Planner {
 public:
  std::string Name() const override { return "nan"; }
  PlanSet Plan(const Observation& o, uint64_t) override {
    PlanSet p;
    VelocitySequence v;
    v.fill(Eigen::Vector2d(0.5, 0.0));
    v[3].x() = std::numeric_limits<double>::quiet_NaN();
    p.chosen.assign(o.robots.size(), v);
    p.robot_samples = {p.chosen};
    return p;
  }
};

TEST(EmbodiedSuiteTest, APlannerThatThrowsOrReturnsNanIsAFailedEpisodeAndTheRunGoesOn) {
  const std::string out = EmbodiedTempDir("failing");
  EmbodiedRunContext context = SmokeContext(out);
  context.make_planner = [](const std::string& name,
                            const PlannerOptions& options) -> std::unique_ptr<Planner> {
    if (name == "constant_velocity") return std::make_unique<ThrowingPlanner>();
    if (name == "social_force") return std::make_unique<NanPlanner>();
    return MakePlanner(name, options);
  };
  std::vector<TableCell> cells;
  for (const TableCell& cell : EmbodiedCells(SmokeSuite(), "sha")) {
    if (cell.config["scene_set"] == "controlled" && cell.config["n_robots"] == 1 &&
        !IsSagePlanner(cell.config["planner"])) {
      cells.push_back(cell);
    }
  }
  ASSERT_EQ(cells.size(), 3u);  // constant_velocity, constant_velocity_goal, social_force
  const ShardRunReport report =
      RunShard(cells, {0, 1}, {out, false, "t", {}},
               [&](const TableCell& c) { return RunEmbodiedCell(c, context); });
  EXPECT_EQ(report.ran, 3);
  const std::vector<nlohmann::json> results = CollectCellResults(cells, out);
  EXPECT_EQ(results[0]["status"], "failed");
  EXPECT_NE(results[0]["failure"].get<std::string>().find("planner throwing: out of ideas"),
            std::string::npos)
      << results[0]["failure"];
  EXPECT_EQ(results[1]["status"], "completed");
  EXPECT_EQ(results[2]["status"], "failed");
  EXPECT_NE(results[2]["failure"].get<std::string>().find("non-finite velocity (robot 0, step 4)"),
            std::string::npos)
      << results[2]["failure"];
  for (const auto& r : results) ExpectFinite(r, kNullable);
  const auto rows = AggregateEmbodied(results, EmbodiedGrouping::kPlanner);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].failed, 1);
  EXPECT_EQ(rows[0].metrics.at("success").n, 1);
  EXPECT_EQ(rows[0].metrics.at("success").mean, 0.0);
  EXPECT_EQ(rows[0].metrics.at("svr").n, 0);  // a failed episode has no other metric
  EXPECT_EQ(rows[1].failed, 0);
}

}  // namespace
}  // namespace sage
