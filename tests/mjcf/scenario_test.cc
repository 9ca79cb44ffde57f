#include "world/scenario.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "tests/mjcf/mjcf_test_util.h"

namespace sage {
namespace {

using testing::ExpectSameScenario;
using testing::ReadText;
using testing::ScratchDir;
using testing::WriteText;

// A small valid scenario in the bottleneck (20 x 12 room, wall at x = 0 with a 1.6 m gap).
constexpr char kValid[] = R"({
  "schema": "sage-scenario/1",
  "name": "unit",
  "seed": 7,
  "duration": 25,
  "layout": {"type": "bottleneck"},
  "robots": [
    {"start": [-6, 0], "goal": [6, 0]},
    {"name": "second", "start": [6, 2], "yaw": 3.14, "goal": [-6, -2]}
  ],
  "entities": [
    {"role": "PHA", "behaviour": {"type": "social_force", "start": [-4, 3], "waypoints": [[4, -3]]}},
    {"role": "ssaa", "geometry": [4.0, 1.7],
     "trajectory": {"t0": 1.0, "dt": 0.4, "points": [[-8, -4], [-7, -4]]}}
  ]
})";

// Replaces the first occurrence of `from` in kValid (which must occur).
std::string Edit(const std::string& from, const std::string& to) {
  std::string text = kValid;
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The error message of parsing `text` as "case.json"; "no error" when it parses.
std::string ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "case.json");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

// One line, "<file>: <field>: ...".
void ExpectError(const std::string& text, const std::string& field, const std::string& what) {
  const std::string message = ErrorOf(text);
  EXPECT_EQ(message.rfind("case.json: " + field + ": ", 0), 0u) << message;
  EXPECT_NE(message.find(what), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(ScenarioParseTest, ReadsFieldsAndFillsDefaults) {
  const Scenario s = ParseScenario(kValid, "valid.json");
  EXPECT_EQ(s.name, "unit");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.duration, 25.0);
  EXPECT_EQ(s.profile.name, "sim");
  EXPECT_EQ(s.profile.d_safe, 0.30);
  EXPECT_EQ(s.layout.type, LayoutType::kBottleneck);
  EXPECT_EQ(s.layout.size, Eigen::Vector2d::Zero());  // defaults stay implicit
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[0].name, "robot0");
  EXPECT_EQ(s.robots[0].yaw, 0.0);
  EXPECT_EQ(s.robots[1].name, "second");
  EXPECT_EQ(s.robots[1].goal, Eigen::Vector2d(-6, -2));
  EXPECT_FALSE(s.robots[0].expert.has_value());
  ASSERT_EQ(s.entities.size(), 2u);
  EXPECT_EQ(s.entities[0].name, "entity0");
  EXPECT_EQ(s.entities[0].role, Role::kPha);
  EXPECT_EQ(EntityGeometry(s.entities[0]), Eigen::Vector2d(0.5, 0.5));
  ASSERT_TRUE(s.entities[0].behaviour.has_value());
  EXPECT_EQ(s.entities[0].behaviour->desired_speed, 0.0);
  EXPECT_FALSE(s.entities[0].behaviour->loop);
  EXPECT_EQ(s.entities[1].role, Role::kSsaa);  // role names are case-insensitive
  EXPECT_EQ(EntityGeometry(s.entities[1]), Eigen::Vector2d(4.0, 1.7));
  ASSERT_TRUE(s.entities[1].trajectory.has_value());
  EXPECT_EQ(s.entities[1].trajectory->t0, 1.0);
  EXPECT_EQ(s.robot_model.wheel_radius, RobotModelSpec{}.wheel_radius);
}

TEST(ScenarioParseTest, ProfilesByNameAndWithOverrides) {
  Scenario s = ParseScenario(Edit(R"("duration": 25,)", R"("duration": 25, "profile": "eth_ucy",)"),
                             "p.json");
  EXPECT_EQ(s.profile.name, "eth_ucy");
  EXPECT_EQ(s.profile.d_safe, 0.45);
  EXPECT_EQ(s.profile.v_max, 2.5);

  s = ParseScenario(
      Edit(R"("duration": 25,)", R"("duration": 25, "profile": {"name": "sdd", "d_goal": 0.8},)"),
      "p.json");
  EXPECT_EQ(s.profile.name, "sdd");
  EXPECT_EQ(s.profile.d_safe, 0.35);
  EXPECT_EQ(s.profile.d_goal, 0.8);

  s = ParseScenario(
      Edit(R"("duration": 25,)",
           R"("duration": 25, "profile": {"name": "lab", "base": "sim", "v_max": 1.5},)"),
      "p.json");
  EXPECT_EQ(s.profile.name, "lab");
  EXPECT_EQ(s.profile.v_max, 1.5);
  EXPECT_EQ(s.profile.d_safe, 0.30);
}

TEST(ScenarioParseTest, RobotModelOverrides) {
  const Scenario s = ParseScenario(
      Edit(R"("duration": 25,)",
           R"("duration": 25, "robot_model": {"wheel_radius": 0.08, "track_width": 0.4},)"),
      "m.json");
  EXPECT_EQ(s.robot_model.wheel_radius, 0.08);
  EXPECT_EQ(s.robot_model.track_width, 0.4);
  EXPECT_EQ(s.robot_model.chassis_mass, RobotModelSpec{}.chassis_mass);
}

TEST(ScenarioParseTest, TimeLimitAndAccelerationLimits) {
  const Scenario defaults = ParseScenario(Edit("", ""), "d.json");
  EXPECT_EQ(defaults.time_limit.factor, 3.0);
  EXPECT_EQ(defaults.time_limit.min_seconds, 10.0);
  EXPECT_EQ(defaults.robot_model.linear_acceleration_max, 1.5);
  EXPECT_EQ(defaults.robot_model.angular_acceleration_max, 3.0);
  EXPECT_EQ(ScenarioToJson(defaults).find("time_limit"), std::string::npos);  // defaults unwritten
  const Scenario s =
      ParseScenario(Edit(R"("duration": 25,)",
                         R"("duration": 25, "time_limit": {"factor": 2.5, "min_seconds": 0},
              "robot_model": {"linear_acceleration_max": 0.8},)"),
                    "t.json");
  EXPECT_EQ(s.time_limit.factor, 2.5);
  EXPECT_EQ(s.time_limit.min_seconds, 0.0);
  EXPECT_EQ(s.robot_model.linear_acceleration_max, 0.8);
  const Scenario again = ParseScenario(ScenarioToJson(s), "again.json");
  EXPECT_EQ(again.time_limit.factor, 2.5);
  EXPECT_EQ(again.robot_model.linear_acceleration_max, 0.8);
  const auto with = [](const std::string& fields) {
    return Edit(R"("duration": 25,)", R"("duration": 25, )" + fields + ",");
  };
  ExpectError(with(R"("time_limit": {"factor": 0})"), "time_limit.factor", "must be positive");
  ExpectError(with(R"("time_limit": {"factor": -1e999})"), "time_limit.factor", "not finite");
  ExpectError(with(R"("time_limit": {"min_seconds": -1})"), "time_limit.min_seconds",
              "must not be negative");
  ExpectError(with(R"("time_limit": {"k": 3})"), "time_limit.k", "unknown");
  ExpectError(with(R"("time_limit": 3)"), "time_limit", "expected an object");
  ExpectError(with(R"("robot_model": {"angular_acceleration_max": 0})"),
              "robot_model.angular_acceleration_max", "must be positive");
}

Scenario RichScenario() {
  Scenario s;
  s.name = "rich \"quoted\" name";
  s.seed = (uint64_t{1} << 63) + 5;  // beyond int64
  s.duration = 1.0 / 3.0;
  s.profile = *ProfileByName("sdd");
  s.profile.name = "custom";
  s.profile.d_safe = 0.1 + 0.2;  // 0.30000000000000004
  s.profile.w_r2r = 0.0;
  s.layout.type = LayoutType::kRoundabout;
  s.layout.size = Eigen::Vector2d(22.5, 0.0);
  s.layout.island_radius = std::sqrt(10.0);
  s.robot_model.wheel_radius = 0.0999;
  s.robot_model.wheel_kv = 7.25;
  s.robot_model.angular_acceleration_max = 2.25;
  s.time_limit.factor = 2.0 / 3.0;
  RobotSpec r0;
  r0.name = "alpha";
  r0.start = Eigen::Vector2d(-8.0, 1e-300);
  r0.yaw = -M_PI;
  r0.goal = Eigen::Vector2d(8.0, -0.1);
  r0.expert = TimedTrajectory{0.0, 0.4, {{-8.0, 0.0}, {-7.6, 0.01}, {-7.2, 0.02}}};
  s.robots.push_back(r0);
  RobotSpec r1;
  r1.name = "beta";
  r1.start = Eigen::Vector2d(0.0, -8.0);
  r1.yaw = M_PI / 2;
  r1.goal = Eigen::Vector2d(0.0, 8.0);
  s.robots.push_back(r1);
  EntitySpec e0;
  e0.name = "walker";
  e0.role = Role::kPha;
  e0.behaviour = SocialForceBehaviour{{-5.0, 5.0}, {{5.0, 5.0}, {5.0, -5.0}}, 1.1, 2.5, true};
  e0.trajectory = TimedTrajectory{-1.2, 0.4, {{-5.0, 5.0}}};
  s.entities.push_back(e0);
  EntitySpec e1;
  e1.name = "bus";
  e1.role = Role::kSsaa;
  e1.geometry = Eigen::Vector2d(10.5, 2.55);
  e1.trajectory = TimedTrajectory{3.0, 0.2, {{-6.0, -6.0}, {-5.5, -6.0}}};
  s.entities.push_back(e1);
  return s;
}

TEST(ScenarioParseTest, RobotWaypointsAreReadWrittenAndChecked) {
  const std::string text =
      Edit(R"("goal": [6, 0]})", R"("goal": [6, 0], "waypoints": [[-1, 0], [1, 0.5]]})");
  const Scenario s = ParseScenario(text, "case.json");
  ASSERT_EQ(s.robots[0].waypoints.size(), 2u);
  EXPECT_EQ(s.robots[0].waypoints[1], Eigen::Vector2d(1, 0.5));
  EXPECT_TRUE(s.robots[1].waypoints.empty());
  const std::string written = ScenarioToJson(s);
  EXPECT_EQ(ParseScenario(written, "again.json").robots[0].waypoints, s.robots[0].waypoints);
  // A robot without waypoints writes none (files without routes stay as they were).
  const std::string plain = ScenarioToJson(ParseScenario(kValid, "case.json"));
  const size_t robots = plain.find("\"robots\""), entities = plain.find("\"entities\"");
  ASSERT_LT(robots, entities);
  EXPECT_EQ(plain.substr(robots, entities - robots).find("waypoints"), std::string::npos);

  ExpectError(Edit(R"("goal": [6, 0]})", R"("goal": [6, 0], "waypoints": [[-1, 0], [0, 3]]})"),
              "robots[0].waypoints[1]", "is inside a wall");
  ExpectError(Edit(R"("goal": [6, 0]})", R"("goal": [6, 0], "waypoints": [5]})"),
              "robots[0].waypoints[0]", "expected an array of 2 numbers");
  ExpectError(Edit(R"("goal": [6, 0]})", R"("goal": [6, 0], "waypoints": {}})"),
              "robots[0].waypoints", "expected an array");
}

TEST(ScenarioJsonTest, RoundTripsExactlyAndPrintsStably) {
  const Scenario original = RichScenario();
  const std::string text = ScenarioToJson(original);
  const Scenario parsed = ParseScenario(text, "rich.json");
  ExpectSameScenario(parsed, original);
  EXPECT_EQ(ScenarioToJson(parsed), text);
  // Defaults stay out of the file; overrides are written.
  EXPECT_EQ(text.find("chassis_mass"), std::string::npos);
  EXPECT_NE(text.find("\"wheel_kv\": 7.25"), std::string::npos);
  EXPECT_NE(text.find("\"base\": \"sim\""), std::string::npos);
  EXPECT_NE(text.find("9223372036854775813"), std::string::npos);
}

TEST(ScenarioJsonTest, KnownProfileIsWrittenByName) {
  Scenario s = ParseScenario(kValid, "valid.json");
  const std::string text = ScenarioToJson(s);
  EXPECT_NE(text.find("\"profile\": \"sim\""), std::string::npos);
  ExpectSameScenario(ParseScenario(text, "again.json"), s);
}

TEST(ScenarioJsonTest, RefusesToWriteNonFiniteNumbers) {
  Scenario s = ParseScenario(kValid, "valid.json");
  s.robots[1].goal.x() = std::numeric_limits<double>::infinity();
  try {
    ScenarioToJson(s);
    FAIL() << "wrote an infinite goal";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("robots[1].goal[0]: not a finite number"),
              std::string::npos)
        << e.what();
  }
}

TEST(ScenarioFileTest, SaveThenLoadLeavesNoTemporaries) {
  ScratchDir dir;
  const Scenario s = RichScenario();
  const std::string path = dir.File("rich.json");
  SaveScenario(s, path);
  SaveScenario(s, path);  // replaces the existing file
  ExpectSameScenario(LoadScenario(path), s);
  EXPECT_EQ(ReadText(path), ScenarioToJson(s));
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(ScenarioFileTest, WriteAndReadFailuresNameThePath) {
  ScratchDir dir;
  const std::string missing = dir.File("no/such/dir/x.json");
  try {
    SaveScenario(RichScenario(), missing);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(missing + ": cannot write: ", 0), 0u) << e.what();
  }
  try {
    LoadScenario(dir.File("absent.json"));
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(dir.File("absent.json") + ": cannot open file", 0), 0u)
        << e.what();
  }
}

TEST(ScenarioFileTest, LoadNamesTheFileInErrors) {
  ScratchDir dir;
  const std::string path = dir.File("broken.json");
  WriteText(path, Edit(R"("duration": 25)", R"("duration": -1)"));
  try {
    LoadScenario(path);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": duration: -1 must be positive");
  }
}

// --- One test per kind of bad input. ---

TEST(ScenarioErrorTest, JsonSyntaxErrorGivesLineAndColumn) {
  const std::string text = "{\n  \"schema\": \"sage-scenario/1\",\n  \"name\": tru\n}";
  const std::string message = ErrorOf(text);
  EXPECT_EQ(message.rfind("case.json: line 3, column ", 0), 0u) << message;
  EXPECT_NE(message.find("syntax error"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_EQ(ErrorOf("").rfind("case.json: line 1, column ", 0), 0u) << ErrorOf("");
}

TEST(ScenarioErrorTest, MissingRequiredField) {
  ExpectError(Edit(R"(, "goal": [-6, -2])", ""), "robots[1].goal", "missing required field");
  ExpectError(Edit(R"("duration": 25,)", ""), "duration", "missing required field");
}

TEST(ScenarioErrorTest, WrongType) {
  ExpectError(Edit(R"("duration": 25)", R"("duration": "25")"), "duration",
              "expected a number, got a string");
  ExpectError(Edit(R"("start": [-6, 0])", R"("start": [-6, 0, 1])"), "robots[0].start",
              "expected an array of 2 numbers, got an array of 3");
  ExpectError(Edit(R"("seed": 7)", R"("seed": -7)"), "seed", "non-negative integer");
  ExpectError(Edit(R"("waypoints": [[4, -3]])", R"("waypoints": [[4, -3]], "loop": "yes")"),
              "entities[0].behaviour.loop", "expected true or false, got a string");
  ExpectError(R"({"schema": "sage-scenario/1", "name": "x", "duration": 1,
                  "layout": {"type": "open"}, "robots": {}})",
              "robots", "expected an array, got an object");
  ExpectError("[1, 2]", "(top level)", "expected an object, got an array");
}

TEST(ScenarioErrorTest, NonFiniteNumber) {
  ExpectError(Edit(R"("goal": [6, 0])", R"("goal": [1e999, 0])"), "robots[0].goal[0]",
              "not finite");
  ExpectError(Edit(R"("dt": 0.4)", R"("dt": -1e999)"), "entities[1].trajectory.dt", "not finite");
}

TEST(ScenarioErrorTest, OutOfRangeValues) {
  ExpectError(Edit(R"("duration": 25)", R"("duration": 0)"), "duration", "must be positive");
  ExpectError(Edit(R"("dt": 0.4)", R"("dt": 0)"), "entities[1].trajectory.dt", "must be positive");
  ExpectError(Edit(R"("points": [[-8, -4], [-7, -4]])", R"("points": [])"),
              "entities[1].trajectory.points", "at least one point");
  ExpectError(Edit(R"("geometry": [4.0, 1.7])", R"("geometry": [4.0, -1.7])"),
              "entities[1].geometry[1]", "must be positive");
  ExpectError(Edit(R"("type": "bottleneck")", R"("type": "bottleneck", "passage_width": 20)"),
              "layout.passage_width", "leaves no wall");
  ExpectError(Edit(R"("duration": 25,)", R"("duration": 25, "robot_model": {"track_width": 0.6},)"),
              "robot_model.track_width", "exceeds the robot footprint");
}

// The schema's limits are refused before anything is built: a typo must not ask for hours of
// physics or thousands of bodies.
TEST(ScenarioErrorTest, SchemaLimitsOnDurationRobotsAndEntities) {
  ExpectError(Edit(R"("duration": 25)", R"("duration": 3601)"), "duration",
              "at most 3600 s (the schema's limit)");
  EXPECT_EQ(ErrorOf(Edit(R"("duration": 25)", R"("duration": 3600)")).find("duration"),
            std::string::npos);
  std::string robots;
  for (int i = 0; i <= kMaxScenarioRobots; ++i) {
    robots += std::string(i > 0 ? ", " : "") + R"({"start": [-6, 0], "goal": [6, 0]})";
  }
  ExpectError(Edit(R"({"start": [-6, 0], "goal": [6, 0]},)", robots + ","), "robots",
              "102 robots, the schema's limit is 100");
  std::string entities;
  for (int k = 0; k <= kMaxScenarioEntities; ++k) {
    entities += std::string(k > 0 ? ", " : "") +
                R"({"role": "PHA", "trajectory": {"dt": 0.4, "points": [[-8, 4]]}})";
  }
  ExpectError(Edit(R"("entities": [)", R"("entities": [)" + entities + ","), "entities",
              "2003 entities, the schema's limit is 2000");
}

TEST(ScenarioErrorTest, UnknownRole) {
  ExpectError(Edit(R"("role": "PHA")", R"("role": "dog")"), "entities[0].role",
              "unknown role 'dog'");
  ExpectError(Edit(R"("role": "PHA")", R"("role": "robot")"), "entities[0].role",
              "robots are listed under");
}

TEST(ScenarioErrorTest, UnknownLayout) {
  ExpectError(Edit(R"("type": "bottleneck")", R"("type": "maze")"), "layout.type",
              "unknown layout 'maze'");
}

TEST(ScenarioErrorTest, UnknownProfile) {
  ExpectError(Edit(R"("duration": 25,)", R"("duration": 25, "profile": "mars",)"), "profile",
              "unknown profile 'mars'");
}

TEST(ScenarioErrorTest, UnknownKey) {
  ExpectError(Edit(R"("trajectory": {"t0")", R"("trajectroy": {"t0")"), "entities[1].trajectroy",
              "unknown key");
  ExpectError(Edit(R"("seed": 7,)", R"("seed": 7, "sead": 8,)"), "sead", "unknown key");
}

TEST(ScenarioErrorTest, DuplicateKey) {
  ExpectError(Edit(R"("yaw": 3.14,)", R"("yaw": 3.14, "yaw": 0,)"), "robots[1].yaw",
              "duplicate key");
}

TEST(ScenarioErrorTest, GoalInsideAWall) {
  // The dividing wall of the bottleneck runs along x = 0 outside the gap |y| < 0.8.
  ExpectError(Edit(R"("goal": [6, 0])", R"("goal": [0, 3])"), "robots[0].goal", "is inside a wall");
  ExpectError(Edit(R"("goal": [6, 0])", R"("goal": [9.8, 0])"), "robots[0].goal",
              "is too close to a wall");
}

TEST(ScenarioErrorTest, StartOutsideTheArena) {
  ExpectError(Edit(R"("start": [-6, 0])", R"("start": [-15, 0])"), "robots[0].start",
              "is outside the arena [-10, 10] x [-6, 6]");
}

TEST(ScenarioErrorTest, RobotsSharingAStart) {
  ExpectError(Edit(R"("start": [6, 2])", R"("start": [-6, 0.5])"), "robots[1].start",
              "overlaps robots[0]");
}

TEST(ScenarioErrorTest, EntityWithoutMotion) {
  ExpectError(
      Edit(R"(, "behaviour": {"type": "social_force", "start": [-4, 3], "waypoints": [[4, -3]]})",
           ""),
      "entities[0]", "needs a \"trajectory\", a \"behaviour\" or both");
}

TEST(ScenarioErrorTest, BehaviourProblems) {
  ExpectError(Edit(R"("type": "social_force")", R"("type": "random_walk")"),
              "entities[0].behaviour.type", "unknown behaviour");
  ExpectError(Edit(R"("waypoints": [[4, -3]])", R"("waypoints": [[4, -3]], "loop": true)"),
              "entities[0].behaviour.loop", "at least two waypoints");
  ExpectError(Edit(R"("waypoints": [[4, -3]])", R"("waypoints": [[4, -30]])"),
              "entities[0].behaviour.waypoints[0]", "outside the arena");
}

TEST(ScenarioErrorTest, SchemaAndNames) {
  ExpectError(Edit(R"("sage-scenario/1")", R"("sage-scenario/0")"), "schema", "unsupported schema");
  ExpectError(Edit(R"("name": "second")", R"("name": "robot0")"), "robots[1].name",
              "duplicate name 'robot0'");
  ExpectError(R"({"schema": "sage-scenario/1", "name": "x", "duration": 1,
                  "layout": {"type": "open"}, "robots": []})",
              "robots", "at least one robot");
}

TEST(TimedTrajectoryTest, InterpolatesInsideAndHoldsOutside) {
  const TimedTrajectory t{1.0, 0.5, {{0.0, 0.0}, {1.0, 0.0}, {1.0, 2.0}}};
  EXPECT_DOUBLE_EQ(t.EndTime(), 2.0);
  EXPECT_EQ(t.PositionAt(0.5), Eigen::Vector2d(0.0, 0.0));  // before t0: the first point
  EXPECT_EQ(t.PositionAt(1.0), Eigen::Vector2d(0.0, 0.0));
  EXPECT_TRUE(t.PositionAt(1.25).isApprox(Eigen::Vector2d(0.5, 0.0)));
  EXPECT_TRUE(t.PositionAt(1.5).isApprox(Eigen::Vector2d(1.0, 0.0)));
  EXPECT_TRUE(t.PositionAt(1.75).isApprox(Eigen::Vector2d(1.0, 1.0)));
  EXPECT_EQ(t.PositionAt(2.0), Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(t.PositionAt(9.0), Eigen::Vector2d(1.0, 2.0));  // after the end: the last point

  EXPECT_EQ(t.VelocityAt(0.9), Eigen::Vector2d::Zero());
  EXPECT_TRUE(t.VelocityAt(1.0).isApprox(Eigen::Vector2d(2.0, 0.0)));
  EXPECT_TRUE(t.VelocityAt(1.25).isApprox(Eigen::Vector2d(2.0, 0.0)));
  EXPECT_TRUE(t.VelocityAt(1.75).isApprox(Eigen::Vector2d(0.0, 4.0)));
  EXPECT_TRUE(t.VelocityAt(2.0).isApprox(Eigen::Vector2d(0.0, 4.0)));  // the last segment
  EXPECT_EQ(t.VelocityAt(2.1), Eigen::Vector2d::Zero());
}

TEST(TimedTrajectoryTest, SinglePointStandsStill) {
  const TimedTrajectory t{0.0, 0.4, {{3.0, -1.0}}};
  EXPECT_DOUBLE_EQ(t.EndTime(), 0.0);
  EXPECT_EQ(t.PositionAt(-1.0), Eigen::Vector2d(3.0, -1.0));
  EXPECT_EQ(t.PositionAt(5.0), Eigen::Vector2d(3.0, -1.0));
  EXPECT_EQ(t.VelocityAt(0.0), Eigen::Vector2d::Zero());
}

}  // namespace
}  // namespace sage
