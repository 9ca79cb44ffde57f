#include "sage_core/planners/sage_planner.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sage_core/guidance/energy_context.h"
#include "sage_core/model/model_error.h"
#include "sage_core/model/synthetic_windows.h"
#include "sage_core/planners/one_lane_passage.h"
#include "tests/model/model_test_util.h"
#include "tests/planners/standing_robot.h"
#include "world/roles.h"
#include "world/route.h"
#include "world/scenario_routes.h"

namespace sage {
namespace {

using testing::SmallConfig;

// The error reading `json` as a planner config from "planner.json"; "" when it reads.
std::string PlannerJsonError(const nlohmann::json& json) {
  try {
    SagePlannerConfigFromJson(json, "planner.json");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

SagePlanner SmallPlanner(SagePlannerConfig config) {
  torch::manual_seed(41);
  return SagePlanner(std::move(config), SageModel(SmallConfig()));
}

// SmallPlanner's model conditioned on the local goal, as the shipped simulation models are.
SagePlanner LocalGoalPlanner(SagePlannerConfig config) {
  ModelConfig local = SmallConfig();
  local.encoder.goal_input = "local";
  torch::manual_seed(41);
  return SagePlanner(std::move(config), SageModel(local));
}

TEST(SagePlannerTest, ReturnsFinitePlansOfTheRightShapeAndChoosesLowestEnergy) {
  SagePlannerConfig config;
  config.compute_unguided = true;
  SagePlanner planner = SmallPlanner(config);
  Observation o = MakeSyntheticObservation(/*robots=*/2, /*entities=*/5, /*seed=*/3);
  // A far-away walker is not perceived: predicted at constant velocity.
  EntityObservation far;
  far.id = 99;
  for (int t = 0; t < kObsSteps; ++t) far.history[t] = Eigen::Vector2d(50.0 + 0.5 * t, 40.0);
  far.valid.fill(true);
  o.entities.push_back(far);
  const PlanSet plan = planner.Plan(o, 7);
  ASSERT_EQ(plan.robot_samples.size(), 20u);
  ASSERT_EQ(plan.entity_samples.size(), 20u);
  ASSERT_EQ(plan.sample_energy.size(), 20u);
  ASSERT_EQ(plan.sample_energy_terms.size(), 20u);
  ASSERT_EQ(plan.unguided_robot_samples.size(), 20u);
  for (int s = 0; s < 20; ++s) {
    ASSERT_EQ(plan.robot_samples[s].size(), 2u);
    ASSERT_EQ(plan.entity_samples[s].size(), 6u);
    for (const auto& seq : plan.robot_samples[s]) {
      for (const auto& v : seq) EXPECT_TRUE(std::isfinite(v.x()) && std::isfinite(v.y()));
    }
    for (const auto& v : plan.entity_samples[s][5])
      EXPECT_TRUE(v.isApprox(Eigen::Vector2d(1.25, 0.0)));
    EXPECT_TRUE(std::isfinite(plan.sample_energy[s]));
    EXPECT_GE(plan.sample_energy[s], plan.sample_energy[plan.chosen_sample]);
    EXPECT_EQ(plan.sample_energy_terms[s].obs, 0.0);  // the synthetic scene has no walls
  }
  EXPECT_EQ(plan.chosen.size(), 2u);
  EXPECT_EQ(plan.chosen[1][3], plan.robot_samples[plan.chosen_sample][1][3]);
  EXPECT_NE(plan.choice.find("lowest energy J="), std::string::npos) << plan.choice;
  EXPECT_NE(plan.choice.find("of 20 guided samples"), std::string::npos) << plan.choice;
  EXPECT_GT(plan.timing.total_ms, 0.0);
  EXPECT_GT(plan.timing.encoder_ms, 0.0);
  EXPECT_GT(plan.timing.denoiser_ms, 0.0);
  EXPECT_GT(plan.timing.guidance_ms, 0.0);
  EXPECT_EQ(planner.Name(), "SAGE");
}

TEST(SagePlannerTest, DeterministicPerSeedAndFixedSeedModeIgnoresTheCallSeed) {
  SagePlannerConfig config;
  config.num_samples = 4;
  config.stride = 25;
  SagePlanner planner = SmallPlanner(config);
  const Observation o = MakeSyntheticObservation(1, 3, 4);
  const PlanSet a = planner.Plan(o, 1), b = planner.Plan(o, 1), c = planner.Plan(o, 2);
  EXPECT_EQ(a.robot_samples, b.robot_samples);
  EXPECT_NE(a.robot_samples, c.robot_samples);
  config.seed_mode = "fixed";
  config.fixed_seed = 1;
  SagePlanner fixed = SmallPlanner(config);
  EXPECT_EQ(fixed.Plan(o, 999).robot_samples, a.robot_samples);
}

TEST(SagePlannerTest, BadSamplingSettingsAreRefusedWhenThePlannerIsMade) {
  // Before, zero samples or stride failed the episode at its first plan (exit 3, not 2).
  const auto error = [](int samples, int stride) -> std::string {
    SagePlannerConfig config;
    config.num_samples = samples;
    config.stride = stride;
    try {
      SmallPlanner(config);
    } catch (const ModelError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error(0, 10).find("num_samples: must be in [1, 1024], not 0"), std::string::npos);
  EXPECT_NE(error(1025, 10).find("num_samples"), std::string::npos);
  EXPECT_NE(error(20, 0).find("stride: must be in [1, 1000], not 0"), std::string::npos);
  EXPECT_NE(error(20, -3).find("stride"), std::string::npos);
  EXPECT_EQ(error(1, 1), "");
}

TEST(SagePlannerTest, ConfigReadsEverySwitchAndRejectsUnknownFields) {
  const nlohmann::json j = {
      {"guided", false},
      {"lambda", 0.1},
      {"num_samples", 8},
      {"weights", {{"w_goal", 0.5}, {"use_soc", false}, {"w_obs", 3.0}, {"use_obs", false}}}};
  const SagePlannerConfig c = SagePlannerConfigFromJson(j, "planner.json");
  EXPECT_FALSE(c.guided);
  EXPECT_DOUBLE_EQ(c.guidance.lambda, 0.1);
  EXPECT_EQ(c.num_samples, 8);
  EXPECT_DOUBLE_EQ(c.guidance.weights.w_goal, 0.5);
  EXPECT_FALSE(c.guidance.weights.use_soc);
  EXPECT_DOUBLE_EQ(c.guidance.weights.w_obs, 3.0);
  EXPECT_FALSE(c.guidance.weights.use_obs);
  EXPECT_TRUE(SagePlannerConfig().guidance.weights.use_obs);  // on by default
  EXPECT_FALSE(SagePlannerConfigFromJson(ToJson(c), "x").guidance.weights.use_obs);
  EXPECT_EQ(SagePlannerConfigFromJson(ToJson(c), "x").guidance.weights.w_goal, 0.5);
  // The guidance gradient by hand is the default and leaves the records' keys as they were.
  EXPECT_FALSE(c.guidance.autograd);
  EXPECT_FALSE(ToJson(c).contains("guidance_autograd"));
  SagePlannerConfig autograd = c;
  autograd.guidance.autograd = true;
  EXPECT_TRUE(SagePlannerConfigFromJson(ToJson(autograd), "x").guidance.autograd);
  const std::string unknown = PlannerJsonError({{"weights", {{"w_gaol", 1.0}}}});
  EXPECT_EQ(unknown.rfind("planner.json: weights.w_gaol: unknown key (allowed: ", 0), 0u)
      << unknown;
}

// The observation turned by `angle` about the world origin: everything a planner reads.
Observation Rotated(Observation o, double angle) {
  const Eigen::Rotation2Dd rot(angle);
  for (RobotObservation& r : o.robots) {
    r.position = rot * r.position;
    r.velocity = rot * r.velocity;
    r.heading += angle;
    r.goal = rot * r.goal;
    if (r.local_goal) r.local_goal = rot * *r.local_goal;
    for (Eigen::Vector2d& p : r.history) p = rot * p;
    for (Eigen::Vector2d& p : r.current_plan) p = rot * p;
  }
  for (EntityObservation& e : o.entities) {
    for (Eigen::Vector2d& p : e.history) p = rot * p;
  }
  for (Obstacle& ob : o.obstacles) {
    ob.center = rot * ob.center;
    ob.yaw += angle;
  }
  return o;
}

TEST(SagePlannerTest, GoalFrameAnglesPointEachRobotAtItsLocalGoal) {
  Observation o;
  RobotObservation a, b, c;
  a.position = {1.0, 1.0};
  a.goal = {1.0, 9.0};  // due north: the frame turns by -90 degrees
  b.position = {0.0, 0.0};
  b.goal = {5.0, 0.0};
  b.local_goal = Eigen::Vector2d(-2.0, -2.0);  // the local goal, not the final one, counts
  c.position = {3.0, 3.0};
  c.goal = {3.0, 3.0};  // standing on its goal: its heading
  c.heading = 0.5;
  o.robots = {a, b, c};
  const std::vector<double> angles = GoalFrameAngles(o);
  ASSERT_EQ(angles.size(), 3u);
  EXPECT_NEAR(angles[0], -M_PI / 2, 1e-12);
  EXPECT_NEAR(angles[1], 3 * M_PI / 4, 1e-12);
  EXPECT_NEAR(angles[2], -0.5, 1e-12);
}

TEST(SagePlannerTest, GoalFramePlansTurnWithTheSceneAndWorldFramePlansDoNot) {
  // An untrained model is far from equivariant, so the world frame's plans of a scene turned by
  // 90 degrees are not its plans turned; sampled in each robot's goal frame they are, to float
  // rounding, because both scenes reach the model in the same frame.
  Observation o = MakeSyntheticObservation(/*robots=*/2, /*entities=*/4, /*seed=*/6);
  Obstacle wall;
  wall.center = {0.0, 6.0};
  wall.half_extents = {4.0, 0.2};
  wall.yaw = 0.3;
  o.obstacles.push_back(wall);
  const double angle = M_PI / 2;
  const Observation turned = Rotated(o, angle);
  const Eigen::Rotation2Dd rot(angle);
  const auto max_difference = [&](const PlanSet& a, const PlanSet& b) {
    double worst = 0.0;
    for (size_t s = 0; s < a.robot_samples.size(); ++s) {
      for (size_t j = 0; j < a.robot_samples[s].size(); ++j) {
        for (int t = 0; t < kPredSteps; ++t) {
          const Eigen::Vector2d d = rot * a.robot_samples[s][j][t] - b.robot_samples[s][j][t];
          worst = std::max(worst, d.norm());
        }
      }
    }
    return worst;
  };
  SagePlannerConfig config;
  config.num_samples = 6;
  config.stride = 20;
  SagePlanner world = SmallPlanner(config);
  EXPECT_GT(max_difference(world.Plan(o, 3), world.Plan(turned, 3)), 0.05);
  config.frame = "goal";
  SagePlanner goal = SmallPlanner(config);
  const PlanSet a = goal.Plan(o, 3), b = goal.Plan(turned, 3);
  ASSERT_EQ(a.robot_samples.size(), 6u);  // 3 per robot's frame
  EXPECT_LT(max_difference(a, b), 1e-3);
  EXPECT_EQ(a.chosen_sample, b.chosen_sample);
  for (size_t s = 0; s < a.sample_energy.size(); ++s) {
    EXPECT_NEAR(a.sample_energy[s], b.sample_energy[s], 1e-3 * (1.0 + a.sample_energy[s]));
  }
  // Goal-frame samples are not the world frame's: the frame reaches the model.
  EXPECT_NE(a.robot_samples, world.Plan(o, 3).robot_samples);
}

TEST(SagePlannerTest, FrameIsReadRecordedAndCheckedWhenThePlannerIsMade) {
  SagePlannerConfig c = SagePlannerConfigFromJson({{"frame", "goal"}}, "planner.json");
  EXPECT_EQ(c.frame, "goal");
  EXPECT_EQ(ToJson(c).at("frame"), "goal");
  EXPECT_FALSE(ToJson(SagePlannerConfig()).contains("frame"));  // old records keep their keys
  EXPECT_EQ(PlannerJsonError({{"frame", "robot"}}),
            "planner.json: frame: unknown frame 'robot' (known: world, goal)");
  c.frame = "ego";
  try {
    SmallPlanner(c);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("frame: unknown frame 'ego'"), std::string::npos);
  }
}

TEST(SagePlannerTest, GoalsHeldAheadMoveOnlyTheFinalGoalsNearerThanTheLookahead) {
  Observation o;
  RobotObservation near, far, mid_route, recorded, on_goal;
  near.position = {1.0, 1.0};
  near.goal = {1.0, 2.0};  // 1 m north, its route's last point: held 4.8 m north
  near.local_goal = near.goal;
  far.position = {0.0, 0.0};
  far.goal = {9.0, 0.0};  // 9 m: beyond the lookahead, unchanged
  far.local_goal = far.goal;
  mid_route.position = {0.0, 0.0};
  mid_route.goal = {1.0, 1.0};
  mid_route.local_goal = Eigen::Vector2d(-1.0, 0.0);  // a route point, not the goal: unchanged
  recorded.position = {2.0, 2.0};
  recorded.goal = {5.0, 6.0};  // no route (recorded data): its final goal, 5 m away, held 8 m
  on_goal.position = {3.0, 3.0};
  on_goal.goal = {3.0, 3.0};  // standing on it: no direction, unchanged
  o.robots = {near, far, mid_route, recorded, on_goal};
  const Observation held = WithGoalsHeldAhead(o, 8.0);
  ASSERT_EQ(held.robots.size(), 5u);
  EXPECT_TRUE(held.robots[0].local_goal->isApprox(Eigen::Vector2d(1.0, 9.0), 1e-12));
  EXPECT_TRUE(held.robots[0].goal.isApprox(near.goal));  // the goal check's goal is kept
  EXPECT_TRUE(held.robots[1].local_goal->isApprox(Eigen::Vector2d(9.0, 0.0), 1e-12));
  EXPECT_TRUE(held.robots[2].local_goal->isApprox(Eigen::Vector2d(-1.0, 0.0), 1e-12));
  EXPECT_TRUE(held.robots[3].local_goal->isApprox(Eigen::Vector2d(6.8, 8.4), 1e-12));
  EXPECT_FALSE(held.robots[4].local_goal.has_value());
}

TEST(SagePlannerTest, ArrivalThroughConditionsTheModelOnTheHeldGoal) {
  // A robot 1 m from its final goal: "through" plans as "model" would for the goal held ahead,
  // sample for sample, and differently from the goal itself.
  Observation o = MakeSyntheticObservation(/*robots=*/1, /*entities=*/3, /*seed=*/4);
  RobotObservation& r = o.robots[0];
  r.goal = r.position + Eigen::Vector2d(0.6, 0.8);
  r.local_goal = r.goal;
  SagePlannerConfig config;
  config.num_samples = 4;
  config.stride = 25;
  SagePlanner model = LocalGoalPlanner(config);
  config.arrival = "through";
  SagePlanner through = LocalGoalPlanner(config);
  const PlanSet a = through.Plan(o, 9);
  const PlanSet b = model.Plan(WithGoalsHeldAhead(o, LocalGoalLookahead(kRouteCruiseSpeed)), 9);
  EXPECT_EQ(a.robot_samples, b.robot_samples);
  EXPECT_EQ(a.sample_energy, b.sample_energy);
  EXPECT_NE(a.robot_samples, model.Plan(o, 9).robot_samples);
  EXPECT_EQ(ToJson(through.config()).at("arrival"), "through");
  EXPECT_FALSE(ToJson(SagePlannerConfig()).contains("arrival"));
  EXPECT_EQ(PlannerJsonError({{"arrival", "stop"}}),
            "planner.json: arrival: unknown arrival 'stop' (known: model, through)");
}

TEST(SagePlannerTest, ARobotWhoseGoalIsWhereItStandsIsPlannedStanding) {
  // The harness observes a robot that is done with its goal where it stands: it will not move,
  // so neither its samples nor J may have it moving; its teammates' samples are the model's.
  Observation o = MakeSyntheticObservation(/*robots=*/3, /*entities=*/2, /*seed=*/8);
  o.robots[1].goal = o.robots[1].position;
  o.robots[1].local_goal = o.robots[1].position;
  for (const char* frame : {"world", "goal"}) {
    SCOPED_TRACE(frame);
    SagePlannerConfig config;
    config.num_samples = 6;
    config.stride = 25;
    config.compute_unguided = true;
    config.frame = frame;
    const PlanSet plan = SmallPlanner(config).Plan(o, 4);
    double others = 0.0;
    for (size_t s = 0; s < plan.robot_samples.size(); ++s) {
      for (int t = 0; t < kPredSteps; ++t) {
        EXPECT_EQ(plan.robot_samples[s][1][t], Eigen::Vector2d::Zero());
        EXPECT_EQ(plan.unguided_robot_samples[s][1][t], Eigen::Vector2d::Zero());
        others += plan.robot_samples[s][0][t].norm() + plan.robot_samples[s][2][t].norm();
      }
    }
    EXPECT_GT(others, 1.0);
  }
}

TEST(SagePlannerTest, PassageGiveWayConditionsTheRobotThatWaitsOnItsGiveWayPoint) {
  // A wall across x = 0 with a 1.2 m door: robot 0, 2 m west of it, has the right of way over
  // robot 1, 3 m east, coming the other way (one_lane_passage.h).
  Observation o;
  for (const double side : {-1.0, 1.0}) {
    Obstacle wall;
    wall.half_extents = {0.1, 2.7};
    wall.center = {0.0, side * 3.3};
    o.obstacles.push_back(wall);
  }
  o.robots = {StandingRobot({-2.0, 0.0}, {8.0, 0.0}), StandingRobot({3.0, 0.0}, {-8.0, 0.0})};
  for (RobotObservation& r : o.robots) r.local_goal = r.position + 0.48 * (r.goal - r.position);
  const auto give_way = PassageGiveWayPoints(o, OneLanePassageRule{});
  ASSERT_FALSE(give_way[0]);
  ASSERT_TRUE(give_way[1]);
  Observation waiting = o;
  waiting.robots[1].local_goal = *give_way[1];
  SagePlannerConfig config;
  config.num_samples = 4;
  config.stride = 25;
  SagePlanner plain = LocalGoalPlanner(config);
  config.passage_give_way = true;
  SagePlanner turns = LocalGoalPlanner(config);
  const PlanSet a = turns.Plan(o, 5), b = plain.Plan(waiting, 5);
  EXPECT_EQ(a.robot_samples, b.robot_samples);
  EXPECT_EQ(a.sample_energy, b.sample_energy);
  EXPECT_NE(a.robot_samples, plain.Plan(o, 5).robot_samples);
  EXPECT_EQ(ToJson(turns.config()).at("passage_give_way"), true);
  EXPECT_FALSE(ToJson(SagePlannerConfig()).contains("passage_give_way"));
  EXPECT_TRUE(SagePlannerConfigFromJson({{"passage_give_way", true}}, "p.json").passage_give_way);
}

// A robot cruising at 0.9 m/s, 1 m short of its final goal, alone: the main job's model slows
// for the goal it sees; held ahead, the goal keeps it near its cruise.
TEST(SagePlannerTest, ArrivalThroughKeepsTheShippedModelAtCruiseNearItsGoal) {
  Observation o;
  RobotObservation r;
  for (int i = 0; i < kObsSteps; ++i) {
    r.history[i] = Eigen::Vector2d(-0.36 * (kObsSteps - 1 - i), 0.0);
    r.valid[i] = true;
  }
  r.position = r.history.back();
  r.velocity = Eigen::Vector2d(0.9, 0.0);
  r.goal = Eigen::Vector2d(1.0, 0.0);
  r.local_goal = r.goal;
  o.robots = {r};
  const auto mean_speed = [&](const std::string& arrival) {
    SagePlannerConfig config;
    config.checkpoint = SAGE_SOURCE_DIR "/checkpoints/sage_sim_controlled_goal_frame.ckpt";
    config.frame = "goal";
    config.arrival = arrival;
    SagePlanner planner(config);
    double sum = 0.0;
    int n = 0;
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const PlanSet plan = planner.Plan(o, seed);
      for (int t = 0; t < kSafetySteps; ++t, ++n) sum += plan.chosen[0][t].norm();
    }
    return sum / n;
  };
  const double model = mean_speed("model"), through = mean_speed("through");
  RecordProperty("mean_speed_model", std::to_string(model));
  RecordProperty("mean_speed_through", std::to_string(through));
  EXPECT_GT(through, model + 0.2) << "model " << model << " m/s, through " << through << " m/s";
  EXPECT_GT(through, 0.7);
}

// Progress P of a robot's sample toward `goal`, as SagePlannerConfig::selection "progress" has it.
double Progress(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                const VelocitySequence& v) {
  double sum = 0.0;
  Eigen::Vector2d p = start;
  for (int t = 0; t < kPredSteps; ++t) {
    p += kStepDt * v[t];
    sum += (p - goal).norm() - (start - goal).norm();
  }
  return sum / kPredSteps;
}

TEST(SagePlannerTest, StallProgressWeightChoosesTheSampleThatGetsAStalledRobotGoing) {
  Observation o = MakeSyntheticObservation(/*robots=*/1, /*entities=*/3, /*seed=*/5);
  RobotObservation& r = o.robots[0];
  r.goal = r.position + Eigen::Vector2d(8.0, 0.0);
  r.local_goal = r.position + Eigen::Vector2d(4.0, 0.0);
  for (int i = 0; i < kObsSteps; ++i) r.valid[i] = true;
  // Moving: 0.36 m per step, 2.5 m over the 2.8 s of the stall test: the rule's choice.
  for (int i = 0; i < kObsSteps; ++i) {
    r.history[i] = r.position - Eigen::Vector2d(0.36 * (kObsSteps - 1 - i), 0.0);
  }
  SagePlannerConfig config;
  config.num_samples = 8;
  config.stride = 25;
  const PlanSet plain = SmallPlanner(config).Plan(o, 2);
  config.stall_progress_weight = 1e6;  // P decides
  const PlanSet moving = SmallPlanner(config).Plan(o, 2);
  EXPECT_EQ(moving.chosen_sample, plain.chosen_sample);
  EXPECT_EQ(moving.choice, plain.choice);
  // Standing still for 2.8 s, 8 m short: the sample that closes most on the local goal.
  r.history.fill(r.position);
  const PlanSet stalled = SmallPlanner(config).Plan(o, 2);
  int most = 0;
  for (int s = 1; s < 8; ++s) {
    if (Progress(r.position, *r.local_goal, stalled.robot_samples[s][0]) <
        Progress(r.position, *r.local_goal, stalled.robot_samples[most][0])) {
      most = s;
    }
  }
  EXPECT_EQ(stalled.chosen_sample, most);
  EXPECT_NE(stalled.choice.find("a robot stalled: + 1e+06 P"), std::string::npos) << stalled.choice;
  EXPECT_EQ(ToJson(config).at("stall_progress_weight"), 1e6);
  EXPECT_FALSE(ToJson(SagePlannerConfig()).contains("stall_progress_weight"));
  config.stall_progress_weight = -1.0;
  EXPECT_THROW(SmallPlanner(config), ModelError);
}

TEST(SagePlannerTest, ConsistentSelectionKeepsToThePlanBeingExecuted) {
  Observation o = MakeSyntheticObservation(/*robots=*/2, /*entities=*/3, /*seed=*/5);
  // Robot 0 is executing a plan straight along +y at 1 m/s; robot 1 has none yet.
  for (int t = 0; t < kPredSteps; ++t) {
    o.robots[0].current_plan.push_back(o.robots[0].position +
                                       Eigen::Vector2d(0.0, (t + 1) * kStepDt));
  }
  // Hand-computed C of every sample: robot 0's mean squared distance from its plan.
  auto deviation = [&](const JointSample& sample) {
    double sum = 0.0;
    const auto p = IntegratePositions(o.robots[0].position, sample[0]);
    for (int t = 0; t < kPredSteps; ++t) sum += (p[t] - o.robots[0].current_plan[t]).squaredNorm();
    return sum / kPredSteps;
  };
  SagePlannerConfig config;
  const PlanSet paper = SmallPlanner(config).Plan(o, 9);
  config.selection = "consistent";
  config.consistency_weight = 1e6;  // the deviation alone decides
  const PlanSet kept = SmallPlanner(config).Plan(o, 9);
  ASSERT_EQ(kept.robot_samples.size(), paper.robot_samples.size());
  int nearest = 0;
  for (int s = 0; s < static_cast<int>(kept.robot_samples.size()); ++s) {
    EXPECT_EQ(kept.sample_energy[s], paper.sample_energy[s]);  // the same samples
    if (deviation(kept.robot_samples[s]) < deviation(kept.robot_samples[nearest])) nearest = s;
  }
  EXPECT_EQ(kept.chosen_sample, nearest);
  EXPECT_NE(kept.choice.find("lowest J + 1e+06 C"), std::string::npos) << kept.choice;
  // Weight 0 is the paper's rule; so is consistency without any current plan.
  config.consistency_weight = 0.0;
  EXPECT_EQ(SmallPlanner(config).Plan(o, 9).chosen_sample, paper.chosen_sample);
  config.consistency_weight = 1e6;
  o.robots[0].current_plan.clear();
  EXPECT_EQ(SmallPlanner(config).Plan(o, 9).chosen_sample, paper.chosen_sample);

  // Bad settings are refused, in the config file and when the planner is made.
  EXPECT_EQ(PlannerJsonError({{"selection", "nearest"}}),
            "planner.json: selection: unknown rule 'nearest' (known: lowest_energy, consistent, "
            "progress, safe, safe_progress)");
  EXPECT_THROW(SagePlannerConfigFromJson({{"consistency_weight", -1.0}}, "p"), std::exception);
  config.consistency_weight = std::nan("");
  EXPECT_THROW(SmallPlanner(config), ModelError);
  SagePlannerConfig round_trip;
  round_trip.selection = "consistent";
  round_trip.consistency_weight = 2.5;
  const SagePlannerConfig read = SagePlannerConfigFromJson(ToJson(round_trip), "x");
  EXPECT_EQ(read.selection, "consistent");
  EXPECT_EQ(read.consistency_weight, 2.5);
}

// P of SagePlannerConfig::selection by hand: the mean over the horizon of the change in distance
// to each robot's goal, summed over the robots.
double HandProgress(const Observation& o, const JointSample& sample) {
  double sum = 0.0;
  for (size_t j = 0; j < o.robots.size(); ++j) {
    const Eigen::Vector2d goal = o.robots[j].LocalOrFinalGoal();
    const double start = (o.robots[j].position - goal).norm();
    for (const Eigen::Vector2d& p : IntegratePositions(o.robots[j].position, sample[j])) {
      sum += (p - goal).norm() - start;
    }
  }
  return sum / kPredSteps;
}

TEST(SagePlannerTest, ProgressSelectionPrefersTheSamplesThatCloseOnTheGoal) {
  const Observation o = MakeSyntheticObservation(/*robots=*/2, /*entities=*/3, /*seed=*/5);
  const auto progress = [&](const JointSample& sample) { return HandProgress(o, sample); };
  SagePlannerConfig config;
  const PlanSet paper = SmallPlanner(config).Plan(o, 9);
  config.selection = "progress";
  config.progress_weight = 1e6;  // progress alone decides
  const PlanSet closing = SmallPlanner(config).Plan(o, 9);
  ASSERT_EQ(closing.robot_samples.size(), paper.robot_samples.size());
  int best = 0;
  for (int s = 0; s < static_cast<int>(closing.robot_samples.size()); ++s) {
    EXPECT_EQ(closing.sample_energy[s], paper.sample_energy[s]);  // the same samples
    if (progress(closing.robot_samples[s]) < progress(closing.robot_samples[best])) best = s;
  }
  EXPECT_EQ(closing.chosen_sample, best);
  EXPECT_NE(closing.choice.find("lowest J + 1e+06 P"), std::string::npos) << closing.choice;
  config.progress_weight = 0.0;  // the paper's rule
  EXPECT_EQ(SmallPlanner(config).Plan(o, 9).chosen_sample, paper.chosen_sample);

  EXPECT_THROW(SagePlannerConfigFromJson({{"progress_weight", -1.0}}, "p"), std::exception);
  config.progress_weight = INFINITY;
  EXPECT_THROW(SmallPlanner(config), ModelError);
  SagePlannerConfig round_trip;
  round_trip.selection = "progress";
  round_trip.progress_weight = 0.25;
  const SagePlannerConfig read = SagePlannerConfigFromJson(ToJson(round_trip), "x");
  EXPECT_EQ(read.selection, "progress");
  EXPECT_EQ(read.progress_weight, 0.25);
}

TEST(SagePlannerTest, SafeSelectionTakesTheLowestEnergyAmongTheSamplesThatKeepClear) {
  Observation o = MakeSyntheticObservation(/*robots=*/2, /*entities=*/3, /*seed=*/5);
  Obstacle wall;  // a wall beside the first robot, so that some samples meet it
  wall.center = o.robots[0].position + Eigen::Vector2d(0.0, 1.2);
  wall.half_extents = Eigen::Vector2d(3.0, 0.2);
  o.obstacles = {wall};
  const double robot_radius =
      CircumscribedRadius(TraitsOf(Role::kRobot).length, TraitsOf(Role::kRobot).width);
  // Hand-computed gaps of every sample over its first 5 steps (2 s): to each entity walking on at
  // its last observed velocity and between the two robots (people), and to the wall.
  struct Gaps {
    double people = 1e300, wall = 1e300;
    double Slack(double margin) const { return std::min(people - margin, wall); }
  };
  auto gaps_of = [&](const JointSample& sample) {
    Gaps g;
    const auto p0 = IntegratePositions(o.robots[0].position, sample[0]);
    const auto p1 = IntegratePositions(o.robots[1].position, sample[1]);
    for (int t = 0; t < kSafetySteps; ++t) {
      g.people = std::min(g.people, (p0[t] - p1[t]).norm() - 2 * robot_radius);
      for (const EntityObservation& e : o.entities) {
        const Eigen::Vector2d v = (e.history[kObsSteps - 1] - e.history[kObsSteps - 2]) / kStepDt;
        const Eigen::Vector2d q = e.position() + (t + 1) * kStepDt * v;
        const double r = robot_radius + CircumscribedRadius(e.geometry.x(), e.geometry.y());
        g.people = std::min({g.people, (p0[t] - q).norm() - r, (p1[t] - q).norm() - r});
      }
      g.wall = std::min({g.wall, SignedDistance(wall, p0[t]) - robot_radius,
                         SignedDistance(wall, p1[t]) - robot_radius});
    }
    return g;
  };
  SagePlannerConfig config;
  const PlanSet paper = SmallPlanner(config).Plan(o, 9);
  std::vector<Gaps> gaps;
  std::vector<double> people;
  for (const JointSample& sample : paper.robot_samples) {
    gaps.push_back(gaps_of(sample));
    people.push_back(gaps.back().people);
  }
  std::sort(people.begin(), people.end());
  config.selection = "safe";
  const auto expected = [&](double margin) {
    int best = -1;
    for (int s = 0; s < static_cast<int>(gaps.size()); ++s) {
      if (gaps[s].Slack(margin) >= 0.0 &&
          (best < 0 || paper.sample_energy[s] < paper.sample_energy[best])) {
        best = s;
      }
    }
    if (best >= 0) return best;
    best = 0;
    for (int s = 1; s < static_cast<int>(gaps.size()); ++s) {
      if (gaps[s].Slack(margin) > gaps[best].Slack(margin)) best = s;
    }
    return best;
  };
  // A margin that half the samples keep from people, and one none keeps.
  for (const double margin : {people[people.size() / 2], people.back() + 1.0}) {
    config.safety_margin = margin;
    const PlanSet safe = SmallPlanner(config).Plan(o, 9);
    for (size_t s = 0; s < safe.sample_energy.size(); ++s) {
      EXPECT_EQ(safe.sample_energy[s], paper.sample_energy[s]);  // the same samples
    }
    EXPECT_EQ(safe.chosen_sample, expected(margin)) << margin;
    EXPECT_NE(safe.choice.find("safe"), std::string::npos) << safe.choice;
  }
  // safe_progress: the progress rule's J + w P among the safe samples (here those clear of the
  // wall: the margin asks nothing of the people).
  const auto progress = [&](const JointSample& sample) { return HandProgress(o, sample); };
  config.selection = "safe_progress";
  config.safety_margin = -10.0;
  config.progress_weight = 1e6;
  int by_progress = -1;
  for (int s = 0; s < static_cast<int>(gaps.size()); ++s) {
    if (gaps[s].wall < 0.0) continue;
    const auto score = [&](int k) {
      return paper.sample_energy[k] + 1e6 * progress(paper.robot_samples[k]);
    };
    if (by_progress < 0 || score(s) < score(by_progress)) by_progress = s;
  }
  ASSERT_GE(by_progress, 0);
  EXPECT_EQ(SmallPlanner(config).Plan(o, 9).chosen_sample, by_progress);
  config.selection = "safe";
  int walled = 0;
  for (const Gaps& g : gaps) walled += g.wall < 0.0 ? 1 : 0;
  EXPECT_GT(walled, 0) << "no sample met the wall: the test does not test it";

  EXPECT_THROW(SagePlannerConfigFromJson({{"safety_margin", 11.0}}, "p"), std::exception);
  config.safety_margin = std::nan("");
  EXPECT_THROW(SmallPlanner(config), ModelError);
  SagePlannerConfig round_trip;
  round_trip.selection = "safe";
  round_trip.safety_margin = 0.25;
  const SagePlannerConfig read = SagePlannerConfigFromJson(ToJson(round_trip), "x");
  EXPECT_EQ(read.selection, "safe");
  EXPECT_EQ(read.safety_margin, 0.25);
}

// One robot at rest at (0, 0) heading for (4, 0) along a wall whose face is 0.5 m to its left
// (the margin d_safe + radius is 0.3 + 0.39), no entities.
Observation BesideAWall() {
  Observation o = MakeSyntheticObservation(/*robots=*/1, /*entities=*/0, /*seed=*/11);
  RobotObservation& r = o.robots[0];
  r.position = Eigen::Vector2d::Zero();
  r.velocity = Eigen::Vector2d::Zero();
  r.heading = 0.0;
  r.goal = Eigen::Vector2d(4.0, 0.0);
  r.local_goal.reset();
  r.history.fill(r.position);
  r.valid.fill(true);
  Obstacle wall;
  wall.center = Eigen::Vector2d(2.0, 0.6);
  wall.half_extents = Eigen::Vector2d(6.0, 0.1);
  o.obstacles = {wall};
  return o;
}

// Mean over samples of the robot's smallest clearance to the wall along its plan.
double MeanMinClearance(const PlanSet& plan, const Observation& o) {
  double sum = 0.0;
  for (const JointSample& sample : plan.robot_samples) {
    double lowest = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& p : IntegratePositions(o.robots[0].position, sample[0])) {
      lowest = std::min(lowest, SignedDistance(o.obstacles[0], p));
    }
    sum += lowest;
  }
  return sum / static_cast<double>(plan.robot_samples.size());
}

// Every sample's terms add up to its J, and J_obs is the wall's term of the world-frame energy of
// the returned plan (the planner's context is in the scene frame: the wall moved with it).
TEST(SagePlannerTest, SampleEnergyTermsIncludeTheWall) {
  SagePlannerConfig config;
  config.num_samples = 8;
  SagePlanner planner = SmallPlanner(config);
  const Observation o = BesideAWall();
  const PlanSet plan = planner.Plan(o, 3);
  ASSERT_EQ(plan.sample_energy_terms.size(), 8u);
  const EnergyContext world = EnergyContextFor(o, 8, torch::kFloat64);
  torch::Tensor vel = torch::zeros({8, 1, kPredSteps, 2}, torch::kFloat64);
  for (int s = 0; s < 8; ++s) {
    for (int t = 0; t < kPredSteps; ++t) {
      vel[s][0][t][0] = plan.robot_samples[s][0][t].x();
      vel[s][0][t][1] = plan.robot_samples[s][0][t].y();
    }
  }
  const EnergyTerms expected = ComputeEnergy(
      world, vel, torch::zeros({8, 0, kPredSteps, 2}, torch::kFloat64), config.guidance.weights);
  for (int s = 0; s < 8; ++s) {
    const EnergyBreakdown& b = plan.sample_energy_terms[s];
    EXPECT_GT(b.obs, 0.0);
    EXPECT_EQ(b.col, 0.0);  // alone: no entity, no other robot
    EXPECT_NEAR(b.obs, expected.obs[s].item<double>(), 1e-4 * (1.0 + b.obs)) << s;
    EXPECT_NEAR(b.goal, expected.goal[s].item<double>(), 1e-4 * (1.0 + b.goal)) << s;
    const double j = 2.0 * b.col + b.soc + 0.1 * b.kin + 0.3 * b.goal + 2.0 * b.obs;
    EXPECT_NEAR(plan.sample_energy[s], j, 1e-4 * (1.0 + j)) << s;
  }
}

// Same seed, same model: guidance by J_obs alone keeps the plans farther from the wall than the
// same sampler without it (where the guidance then has nothing to correct). The step (lambda
// and step clip 0.5 instead of SPEC's 0.05) is large enough for an untrained model, whose clean
// estimates do not carry a correction from one reverse step to the next, to show it: measured
// 0.52 m against 0.25 m (0.27 m against 0.25 m at SPEC's step).
TEST(SagePlannerTest, WallGuidanceIncreasesClearance) {
  SagePlannerConfig config;
  config.guidance.lambda = 0.5;
  config.guidance.step_clip = 0.5;
  config.guidance.weights.use_goal = false;
  config.guidance.weights.use_kin = false;
  SagePlanner with_walls = SmallPlanner(config);
  config.guidance.weights.use_obs = false;
  SagePlanner blind = SmallPlanner(config);
  const Observation o = BesideAWall();
  const PlanSet seen = with_walls.Plan(o, 5);
  const PlanSet ignored = blind.Plan(o, 5);
  const double seen_clearance = MeanMinClearance(seen, o);
  const double ignored_clearance = MeanMinClearance(ignored, o);
  EXPECT_GT(seen_clearance, ignored_clearance + 0.15)
      << "with J_obs " << seen_clearance << " m, without " << ignored_clearance << " m";
  for (const EnergyBreakdown& b : ignored.sample_energy_terms) EXPECT_EQ(b.obs, 0.0);
}

}  // namespace
}  // namespace sage

namespace sage {
namespace {

TEST(SagePlannerTest, PrecisionAndSamplerAreReadRecordedAndBf16PlansNearFloat32) {
  SagePlannerConfig config;
  EXPECT_FALSE(ToJson(config).contains("precision"));  // float32 records keep their keys
  config.precision = GemmPrecision::kBfloat16;
  EXPECT_EQ(ToJson(config)["precision"], "bf16");
  EXPECT_EQ(SagePlannerConfigFromJson(ToJson(config), "x").precision, GemmPrecision::kBfloat16);
  EXPECT_EQ(PlannerJsonError({{"precision", "fp8"}}),
            "planner.json: precision: unknown precision 'fp8' (known: float32, bf16)");
  SagePlannerConfig ddim;
  ddim.sampler = ReverseUpdate::kDdim;
  EXPECT_EQ(ToJson(ddim)["sampler"], "ddim");
  EXPECT_FALSE(ToJson(SagePlannerConfig{}).contains("sampler"));
  EXPECT_EQ(SagePlannerConfigFromJson(ToJson(ddim), "x").sampler, ReverseUpdate::kDdim);
  EXPECT_THROW(SagePlannerConfigFromJson({{"sampler", "euler"}}, "p"), std::exception);
  if (!CpuHasBf16Gemm()) GTEST_SKIP() << "this CPU has no bf16 dot products";
  // Same seed, same noise: the bf16 plan's samples stay close to float32's (the guided
  // correction and the clamp are float32 in both).
  const Observation o = MakeSyntheticObservation(/*robots=*/1, /*entities=*/4, /*seed=*/3);
  SagePlannerConfig f32;
  const PlanSet a = SmallPlanner(f32).Plan(o, 11);
  const PlanSet b = SmallPlanner(config).Plan(o, 11);
  ASSERT_EQ(a.robot_samples.size(), b.robot_samples.size());
  double worst = 0.0;
  for (size_t s = 0; s < a.robot_samples.size(); ++s) {
    for (size_t t = 0; t < a.robot_samples[s][0].size(); ++t) {
      worst = std::max(worst, (a.robot_samples[s][0][t] - b.robot_samples[s][0][t]).norm());
    }
  }
  EXPECT_LT(worst, 0.05);  // m/s
  EXPECT_GT(worst, 0.0);
}

}  // namespace
}  // namespace sage
