// The episode protocol in MuJoCo: per-robot time limits from the route, robots done at their goal
// or limit, success / collision / timeout outcomes and who is at fault for a contact.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "harness/episode.h"
#include "harness/fixed_plan_planner.h"
#include "harness_test_util.h"
#include "sage_core/planners/constant_velocity.h"
#include "world/scenario_routes.h"
#include "world/time_limit.h"

namespace sage {
namespace {

using testing::OpenScenario;
using testing::ReadFile;
using testing::ReadJsonLines;
using testing::TempDir;

// A planner that keeps every robot where it is: zero velocities.
class StandStillPlanner : public Planner {
 public:
  std::string Name() const override { return "stand_still"; }
  PlanSet Plan(const Observation& observation, uint64_t) override {
    PlanSet p;
    VelocitySequence v;
    v.fill(Eigen::Vector2d::Zero());
    p.chosen.assign(observation.robots.size(), v);
    p.robot_samples = {p.chosen};
    return p;
  }
};

// Drives every robot at a fixed world velocity, whatever it meets.
class FixedVelocityPlanner : public Planner {
 public:
  explicit FixedVelocityPlanner(Eigen::Vector2d v) : v_(v) {}
  std::string Name() const override { return "fixed_velocity"; }
  PlanSet Plan(const Observation& observation, uint64_t) override {
    PlanSet p;
    VelocitySequence v;
    v.fill(v_);
    p.chosen.assign(observation.robots.size(), v);
    p.robot_samples = {p.chosen};
    return p;
  }

 private:
  Eigen::Vector2d v_;
};

TEST(TimeLimitTest, FollowsTheFormula) {
  TimeLimitSpec spec;  // k = 3, T_min = 10 s
  EXPECT_DOUBLE_EQ(RobotTimeLimit(spec, 10.0, 1.0, 100.0), 30.0);
  EXPECT_DOUBLE_EQ(RobotTimeLimit(spec, 2.0, 1.0, 100.0), 10.0);  // the floor
  EXPECT_DOUBLE_EQ(RobotTimeLimit(spec, 10.0, 1.0, 25.0), 25.0);  // the scenario's cap
  EXPECT_DOUBLE_EQ(RobotTimeLimit(spec, 10.0, 2.0, 100.0), 15.0);
  spec.factor = 2.0;
  spec.min_seconds = 0.0;
  EXPECT_DOUBLE_EQ(UncappedRobotTimeLimit(spec, 7.5, 1.0), 15.0);
}

// A pedestrian replayed along the robot's x axis walks into a robot that stands still: the robot
// is touched, but hit-by, not at fault, and its outcome is a timeout, not a collision.
TEST(EpisodeProtocolTest, StandingRobotHitByAnEntityIsNotAtFault) {
  Scenario scenario = OpenScenario();
  scenario.duration = 12.0;
  scenario.time_limit.min_seconds = 12.0;  // 3 x 10 m = 30 s, capped at 12 s
  scenario.entities.push_back(testing::HeadOnPedestrian());
  StandStillPlanner planner;
  const EpisodeResult r = RunEpisode(scenario, planner, {}, TempDir("out"));
  ASSERT_FALSE(r.failed) << r.failure;
  const RobotMetrics& m = r.robots[0];
  EXPECT_GE(m.contacts_entity, 1);
  EXPECT_EQ(m.at_fault(), 0);
  EXPECT_GE(m.hit_by, 1);
  EXPECT_EQ(m.outcome, EpisodeOutcome::kTimeout);
  EXPECT_NE(m.outcome, EpisodeOutcome::kCollision);
  EXPECT_EQ(m.done_reason, DoneReason::kTimeLimit);
  EXPECT_NEAR(m.done_time, 12.0, 0.02);
  // The contact's record says who moved into whom.
  bool hit_by = false;
  for (const auto& e : ReadJsonLines(r.out_dir + "/events.jsonl")) {
    if (e["kind"] != "contact_entity") continue;
    EXPECT_FALSE(e["at_fault"].get<bool>());
    EXPECT_LE(e["robot_approach"].get<double>(), kAtFaultApproachSpeed);
    hit_by |= e["other_approach"].get<double>() > 0.5;  // the walker comes at 1 m/s
  }
  EXPECT_TRUE(hit_by);
  const auto summary = nlohmann::json::parse(ReadFile(r.out_dir + "/summary.json"));
  EXPECT_EQ(summary["robots"][0]["outcome"], "timeout");
  EXPECT_EQ(summary["robots"][0]["at_fault"]["total"], 0);
  EXPECT_EQ(summary["episode"]["outcomes"]["timeout"]["count"], 1);
  EXPECT_EQ(summary["episode"]["outcomes"]["collision"]["count"], 0);
}

// A robot driven at 0.8 m/s into the arena's east wall is at fault: its outcome is a collision,
// and with end_on_collision it is done (and stops) at the contact.
TEST(EpisodeProtocolTest, RobotDrivenIntoAWallIsAtFault) {
  Scenario scenario = OpenScenario();  // 20 x 20 m arena: walls at x = +-10
  scenario.robots[0].start = {7.0, 0.0};
  scenario.robots[0].goal = {0.0, 5.0};
  scenario.duration = 8.0;
  FixedVelocityPlanner planner(Eigen::Vector2d(0.8, 0.0));
  for (const bool end_on_collision : {false, true}) {
    SCOPED_TRACE(end_on_collision ? "end on collision" : "drive on");
    EpisodeConfig config;
    config.end_on_collision = end_on_collision;
    const EpisodeResult r =
        RunEpisode(scenario, planner, config, TempDir(end_on_collision ? "end" : "on"));
    ASSERT_FALSE(r.failed) << r.failure;
    const RobotMetrics& m = r.robots[0];
    EXPECT_GE(m.contacts_wall, 1);
    EXPECT_GE(m.at_fault_wall, 1);
    EXPECT_EQ(m.outcome, EpisodeOutcome::kCollision);
    // The chassis front (0.3 m ahead of the axle) meets the wall at x = 10 after about 2.7 m.
    EXPECT_GT(m.first_at_fault_time, 2.7 / 0.8);
    EXPECT_LT(m.first_at_fault_time, 2.7 / 0.8 + 2.0);
    if (end_on_collision) {
      EXPECT_EQ(m.done_reason, DoneReason::kCollision);
      EXPECT_NEAR(m.done_time, m.first_at_fault_time, 0.05);
      EXPECT_LT(r.sim_time, m.done_time + 1.0);  // the episode ends once its only robot is done
    } else {
      EXPECT_EQ(m.done_reason, DoneReason::kTimeLimit);
    }
  }
}

// The collision monitor between the tracker and the wheels: the same robot driven at the wall
// stops short of it, slowed for the last stretch, and never touches it.
TEST(EpisodeProtocolTest, CollisionMonitorStopsARobotDrivenAtAWallShortOfIt) {
  Scenario scenario = OpenScenario();
  scenario.robots[0].start = {7.0, 0.0};
  scenario.robots[0].goal = {0.0, 5.0};
  scenario.duration = 8.0;
  FixedVelocityPlanner planner(Eigen::Vector2d(0.8, 0.0));
  EpisodeConfig config;
  config.collision_monitor = CollisionMonitorConfig{};  // 0.5 s, 0.02 m
  const EpisodeResult r = RunEpisode(scenario, planner, config, TempDir("out"));
  ASSERT_FALSE(r.failed) << r.failure;
  const RobotMetrics& m = r.robots[0];
  EXPECT_EQ(m.contacts_wall, 0);
  EXPECT_EQ(m.at_fault(), 0);
  // Its front face (0.3 m ahead, 0.09 m inside the circumscribed circle the clearance is measured
  // with) ends near the 0.02 m margin; it slows once the wall is nearer than half a second of
  // its speed, and then ever more as it closes in: most of the 8 s.
  const double face_gap = m.min_wall_clearance + (0.5 * std::hypot(0.6, 0.5) - 0.3);
  EXPECT_GT(face_gap, 0.0);
  EXPECT_LT(face_gap, 0.12);
  EXPECT_GT(m.monitor_slowed_time, 2.0);
  EXPECT_DOUBLE_EQ(m.monitor_wall_time, m.monitor_slowed_time);
  const auto summary = nlohmann::json::parse(ReadFile(r.out_dir + "/summary.json"));
  EXPECT_DOUBLE_EQ(summary["config"]["collision_monitor"]["margin"].get<double>(), 0.02);
}

// A robot driven at 1 m/s along its route, blind to a pedestrian who crosses it (replayed: she
// does not react), runs into her; behind the collision monitor it gives way and reaches its goal
// without an at-fault contact, at its defaults (edging on at 0.08 m/s) and without the creep speed
// (held to a standstill).
TEST(EpisodeProtocolTest, CollisionMonitorLetsABlindRobotPassACrossingPedestrian) {
  Scenario scenario = OpenScenario();
  scenario.entities.push_back(testing::CrossingPedestrian());
  FixedVelocityPlanner planner(Eigen::Vector2d(1.0, 0.0));
  CollisionMonitorConfig standstill;
  standstill.creep_speed = 0.0;
  for (const int monitor : {0, 1, 2}) {
    SCOPED_TRACE(monitor == 0 ? "no monitor" : monitor == 1 ? "defaults" : "no creep");
    EpisodeConfig config;
    if (monitor == 1) config.collision_monitor = CollisionMonitorConfig{};
    if (monitor == 2) config.collision_monitor = standstill;
    const EpisodeResult r = RunEpisode(scenario, planner, config, TempDir(std::to_string(monitor)));
    ASSERT_FALSE(r.failed) << r.failure;
    const RobotMetrics& m = r.robots[0];
    if (monitor > 0) {
      EXPECT_EQ(m.at_fault(), 0);
      EXPECT_EQ(m.outcome, EpisodeOutcome::kSuccess);
      EXPECT_GT(m.monitor_slowed_time, 0.0);
      // She may walk on into where it stands: such contacts are hers.
      EXPECT_EQ(m.at_fault_entity, 0);
    } else {
      EXPECT_GE(m.at_fault_entity, 1);
      EXPECT_EQ(m.outcome, EpisodeOutcome::kCollision);
      EXPECT_EQ(m.monitor_slowed_time, 0.0);
    }
  }
}

// The time limit follows the route, not the straight line: in the doorway layout the route bends
// through the door, and a robot that never moves is done at max(T_min, 3 L / v), timed out and
// stuck.
TEST(EpisodeProtocolTest, TimeLimitFollowsTheRoute) {
  Scenario scenario = LoadScenario(SAGE_SOURCE_DIR "/scenarios/doorway.json");
  scenario.robots.resize(1);
  scenario.robots[0].start = {-7.0, 3.0};  // both 3 m off the door's axis: the route dips to it
  scenario.robots[0].goal = {7.0, 3.0};
  scenario.entities.clear();
  scenario.duration = 200.0;
  scenario.time_limit.factor = 1.5;
  const std::vector<Route> routes = ScenarioRoutes(scenario, MakeLayout(scenario.layout));
  const double length = routes[0].Length();
  const double straight = (scenario.robots[0].goal - scenario.robots[0].start).norm();
  ASSERT_GT(length, straight + 0.5);
  StandStillPlanner planner;
  const EpisodeResult r = RunEpisode(scenario, planner, {}, TempDir("out"));
  ASSERT_FALSE(r.failed) << r.failure;
  const RobotMetrics& m = r.robots[0];
  const double limit = std::max(10.0, 1.5 * length / kRouteCruiseSpeed);
  EXPECT_NEAR(m.time_limit, limit, 1e-9);
  EXPECT_NEAR(m.shortest_path, length, 1e-9);
  EXPECT_EQ(m.outcome, EpisodeOutcome::kTimeout);
  EXPECT_TRUE(m.stuck);
  EXPECT_NEAR(m.done_time, limit, 0.02);
  EXPECT_NEAR(r.sim_time, limit + EpisodeConfig().settle_time, 0.05);
  const auto summary = nlohmann::json::parse(ReadFile(r.out_dir + "/summary.json"));
  EXPECT_EQ(summary["config"]["time_limit"]["factor"], 1.5);
  EXPECT_NEAR(summary["robots"][0]["time_limit"].get<double>(), limit, 1e-9);
}

// A robot at its goal is done: it stops there within its acceleration limits and stays, and the
// episode ends when every robot is done.
TEST(EpisodeProtocolTest, RobotAtItsGoalStopsAndSucceeds) {
  const Scenario scenario = OpenScenario();
  ConstantVelocityOptions options;
  options.mode = ConstantVelocityOptions::Mode::kTowardGoal;
  options.cruise_speed = 1.0;
  ConstantVelocityPlanner planner(options);
  const EpisodeResult r = RunEpisode(scenario, planner, {}, TempDir("out"));
  ASSERT_FALSE(r.failed) << r.failure;
  const RobotMetrics& m = r.robots[0];
  EXPECT_EQ(m.outcome, EpisodeOutcome::kSuccess);
  EXPECT_EQ(m.done_reason, DoneReason::kGoal);
  EXPECT_NEAR(m.done_time, m.time_to_goal, 1e-9);
  EXPECT_LT(m.time_to_goal, m.time_limit);
  EXPECT_NEAR(r.sim_time, m.done_time + EpisodeConfig().settle_time, 0.03);
}

}  // namespace
}  // namespace sage
