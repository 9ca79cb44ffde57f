// The sage_run program on bad input: every malformed scenario or plan file gives a one-line error
// naming the file and the field, and exit code 2; a good plan file runs and is checked.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "harness_test_util.h"

namespace sage {
namespace {

using nlohmann::json;
using testing::ReadFile;
using testing::TempDir;

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

RunResult RunCli(const std::string& args, const std::string& dir) {
  const std::string out = dir + "/stdout.txt", err = dir + "/stderr.txt";
  const std::string command =
      std::string(SAGE_BINARY_DIR "/tools/sage_run ") + args + " > " + out + " 2> " + err;
  const int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadFile(out);
  r.err = ReadFile(err);
  return r;
}

std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

json BaseScenario() {
  Scenario s = testing::OpenScenario();
  s.duration = 1.0;
  s.entities.push_back(testing::HeadOnPedestrian());
  return json::parse(ScenarioToJson(s));
}

void ExpectBadInput(const RunResult& r, const std::string& file, const std::string& field) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(field), std::string::npos) << r.err;
}

TEST(CliTest, GoodScenarioRuns) {
  const std::string dir = TempDir("run");
  const std::string path = Write(dir, "good.json", BaseScenario().dump());
  const RunResult r =
      RunCli("--scenario " + path + " --planner social_force --out " + dir + "/out", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("completed"), std::string::npos);
  EXPECT_FALSE(ReadFile(dir + "/out/summary.json").empty());
}

// Bad option values on the command line: one line naming the option, exit 2, nothing written.
TEST(CliTest, BadOptionValuesGiveOneLineErrors) {
  const std::string dir = TempDir("options");
  const std::string path = Write(dir, "good.json", BaseScenario().dump());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--replan-period nan", "--replan-period"},
      {"--replan-period -1", "--replan-period"},
      {"--duration inf", "--duration"},
      {"--w-obs -1", "--w-obs"},
      {"--planner orca --orca-time-horizon 0", "time_horizon"},
      {"--planner orca --orca-internal-dt 0.3", "internal_dt"},
      {"--planner orca --orca-entity-responsibility nan", "entity_responsibility"},
      {"--planner orca --orca-stall-distance -1", "stall_distance"},
      {"--planner orca --orca-stall-radius 0", "stall_radius"},
      {"--planner orca --orca-stall-time-horizon inf", "stall_time_horizon"},
      {"--physics-hz 1e9", "--physics-hz"},
      {"--seed -1", "--seed"},
      {"--threads 100000", "--threads"},
      {"--planner sage --checkpoint " SAGE_SOURCE_DIR
       "/checkpoints/sage_sim_controlled.ckpt --samples 0",
       "num_samples"},
      {"--planner sage --checkpoint " SAGE_SOURCE_DIR
       "/checkpoints/sage_sim_controlled.ckpt --stride 0",
       "stride"},
      {"--planner social_force --sf-headway-deceleration -1", "headway_deceleration"},
      {"--planner social_force --sf-headway-reaction-time nan", "headway_reaction_time"},
      {"--planner social_force --sf-headway-margin 5", "headway_margin"},
      {"--planner social_force --sf-yield-range -2", "yield_range"},
      {"--planner social_force --sf-passage-width nan", "passage_width"},
      {"--planner social_force --sf-passage-hold-back -1", "passage_hold_back"},
      {"--planner social_force --sf-headway-range inf", "headway_range"},
      {"--planner social_force --sf-headway-oncoming-speed -0.1", "headway_oncoming_speed"},
      {"--selection nearest", "--selection"},
      {"--consistency-weight -1", "--consistency-weight"},
      {"--consistency-weight nan", "--consistency-weight"},
      {"--progress-weight -0.5", "--progress-weight"},
      {"--selection fastest", "--selection"},
      {"--precision fp8", "--precision"},
      {"--sampler euler", "--sampler"},
      {"--collision-monitor --monitor-horizon nan", "--monitor-horizon"},
      {"--collision-monitor --monitor-horizon 0.05", "--monitor-horizon"},
      {"--collision-monitor --monitor-margin -0.1", "--monitor-margin"},
      {"--collision-monitor --monitor-creep 0.5", "--monitor-creep"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto& [args, field] = cases[i];
    SCOPED_TRACE(args);
    const std::string out = dir + "/out_" + std::to_string(i);
    const RunResult r = RunCli("--scenario " + path + " --out " + out + " " + args, dir);
    ExpectBadInput(r, "", field);
    EXPECT_FALSE(std::filesystem::exists(out + "/summary.json"));
  }
  // The CrowdNav ending is a flag; the run goes through.
  const RunResult r = RunCli(
      "--scenario " + path + " --planner orca --end-on-collision --out " + dir + "/end", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(ReadFile(dir + "/end/summary.json"))["config"]["end_on_collision"], true);
  // So is the collision monitor, with its settings recorded.
  const RunResult m = RunCli("--scenario " + path +
                                 " --planner orca --collision-monitor --monitor-horizon 0.5 "
                                 "--monitor-static --monitor-creep 0.08 --out " +
                                 dir + "/monitor",
                             dir);
  EXPECT_EQ(m.exit_code, 0) << m.err;
  const json monitor =
      json::parse(ReadFile(dir + "/monitor/summary.json"))["config"]["collision_monitor"];
  EXPECT_DOUBLE_EQ(monitor["horizon"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(monitor["margin"].get<double>(), 0.02);  // the default
  EXPECT_FALSE(monitor["predict_bodies"].get<bool>());
  EXPECT_DOUBLE_EQ(monitor["creep_speed"].get<double>(), 0.08);
  EXPECT_TRUE(
      json::parse(ReadFile(dir + "/end/summary.json"))["config"]["collision_monitor"].is_null());
}

TEST(CliTest, InputsThatAreNotRegularFilesGiveOneLineErrorsAtOnce) {
  // A named pipe blocked the reader forever and /dev/zero was read until memory ran out; now
  // each is refused before it is opened. `timeout` turns a regression into a failure, not a hang.
  const std::string dir = TempDir("not_regular");
  const std::string pipe = dir + "/scenario.json";
  ASSERT_EQ(std::system(("mkfifo '" + pipe + "'").c_str()), 0);
  const std::string good = Write(dir, "good.json", BaseScenario().dump());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--scenario '" + pipe + "'", "named pipe"},
      {"--scenario /dev/zero", "device"},
      {"--scenario '" + good + "' --plan-file '" + pipe + "'", "named pipe"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto& [args, what] = cases[i];
    SCOPED_TRACE(args);
    const std::string out = dir + "/out_" + std::to_string(i);
    const std::string command = std::string("timeout 60 " SAGE_BINARY_DIR "/tools/sage_run ") +
                                args + " --out '" + out + "' > /dev/null 2> '" + dir + "/err.txt'";
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2);
    const std::string err = ReadFile(dir + "/err.txt");
    EXPECT_EQ(err.find('\n'), err.size() - 1) << "not one line: " << err;
    EXPECT_NE(err.find(what), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(out + "/summary.json"));
  }
}

TEST(CliTest, MalformedScenariosGiveOneLineErrors) {
  const std::string dir = TempDir("bad");
  struct Case {
    std::string name, field;
    std::function<std::string()> text;
  };
  const std::vector<Case> cases = {
      {"syntax", "line", [] { return BaseScenario().dump().substr(0, 40); }},
      {"missing_field", "goal",
       [] {
         json j = BaseScenario();
         j["robots"][0].erase("goal");
         return j.dump();
       }},
      {"wrong_type", "duration",
       [] {
         json j = BaseScenario();
         j["duration"] = "long";
         return j.dump();
       }},
      {"not_finite", "start",
       [] {
         std::string text = BaseScenario().dump();
         const std::string from = "\"start\":[-5.0,";
         const size_t at = text.find(from);
         return at == std::string::npos ? text : text.replace(at, from.size(), "\"start\":[1e999,");
       }},
      {"unknown_role", "role",
       [] {
         json j = BaseScenario();
         j["entities"][0]["role"] = "unicorn";
         return j.dump();
       }},
      {"unknown_layout", "layout",
       [] {
         json j = BaseScenario();
         j["layout"]["type"] = "maze";
         return j.dump();
       }},
      {"goal_in_wall", "goal",
       [] {
         json j = BaseScenario();
         j["robots"][0]["goal"] = {10.0, 0.0};  // on the arena's boundary wall
         return j.dump();
       }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = Write(dir, c.name + ".json", c.text());
    const RunResult r = RunCli("--scenario " + path + " --out " + dir + "/out_" + c.name, dir);
    ExpectBadInput(r, path, c.field);
  }
  const RunResult missing = RunCli("--scenario " + dir + "/nope.json --out " + dir + "/o", dir);
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("nope.json"), std::string::npos);
}

json SharpTurnPlan() {
  json velocities = json::array();
  for (int t = 0; t < 12; ++t) velocities.push_back(t < 6 ? json{1.0, 0.0} : json{0.0, 1.0});
  return {{"schema", "sage-plan/1"}, {"dt", 0.4}, {"robots", {{{"velocities", velocities}}}}};
}

TEST(CliTest, PlanFileRunsOpenLoopAndReportsFeasibility) {
  const std::string dir = TempDir("plan");
  const std::string scenario = Write(dir, "scenario.json", BaseScenario().dump());
  const std::string plan = Write(dir, "plan.json", SharpTurnPlan().dump());
  const RunResult r = RunCli(
      "--scenario " + scenario + " --plan-file " + plan + " --duration 6 --out " + dir + "/o", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("INFEASIBLE"), std::string::npos) << r.out;
  const json summary = json::parse(ReadFile(dir + "/o/summary.json"));
  EXPECT_FALSE(summary["plan_check"][0]["planned_violations"]["feasible"].get<bool>());
  EXPECT_EQ(summary["plan_check"][0]["steps"].size(), 12u);
}

TEST(CliTest, MalformedPlanFilesGiveOneLineErrors) {
  const std::string dir = TempDir("badplan");
  const std::string scenario = Write(dir, "scenario.json", BaseScenario().dump());
  struct Case {
    std::string name, field;
    std::string text;
  };
  json short_plan = SharpTurnPlan();
  short_plan["robots"][0]["velocities"].erase(11);
  json wrong_type = SharpTurnPlan();
  wrong_type["robots"][0]["velocities"][3] = "fast";
  std::string not_finite = SharpTurnPlan().dump();
  not_finite.replace(not_finite.find("[1.0,0.0]"), 9, "[1e999,0.0]");
  json no_robots = SharpTurnPlan();
  no_robots.erase("robots");
  json two_robots = SharpTurnPlan();  // the scenario has one robot
  two_robots["robots"].push_back(two_robots["robots"][0]);
  const std::vector<Case> cases = {
      {"syntax", "syntax", "{\"robots\": ["},
      {"short", "robots[0].velocities", short_plan.dump()},
      {"wrong_type", "robots[0].velocities[3]", wrong_type.dump()},
      {"not_finite", "robots[0].velocities[0][0]", not_finite},
      {"no_robots", "robots", no_robots.dump()},
      {"other_team", "robots: the plan has 2 robots, the scenario 1", two_robots.dump()},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string plan = Write(dir, c.name + ".json", c.text);
    const RunResult r =
        RunCli("--scenario " + scenario + " --plan-file " + plan + " --out " + dir + "/o", dir);
    ExpectBadInput(r, plan, c.field);
    EXPECT_FALSE(std::filesystem::exists(dir + "/o/summary.json"));
  }
}

}  // namespace
}  // namespace sage
