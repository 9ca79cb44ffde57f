// Windows cut from the fixtures: counts computed by hand, robot state, neighbour order,
// history padding and masks, future masks, roles and geometry.
#include "sage_core/data/scene_windows.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sage_core/data/eth_ucy_reader.h"
#include "sage_core/data/pseudo_roles.h"
#include "sage_core/data/sdd_box_sizes.h"
#include "sage_core/data/sdd_reader.h"
#include "tests/data/data_test_support.h"

namespace sage {
namespace {

using testing_support::FixturePath;

// eth_ucy/toy/test/toy.txt (10 frames per step; step k = frame / 10):
//   ped 1 (A): steps 0..19, (0.4k, 0)            1 m/s east    -> t0 = 7            1 window
//   ped 2 (B): steps 0..20, (8 - 0.4k, 3)        1 m/s west    -> t0 = 7, 8         2 windows
//   ped 3 (C): steps 5..15, (2.8 + 1.2(k-7), 1)  3 m/s east    -> 11 steps < 20     0 windows
//   ped 4 (D): steps 0..19, (10, 10)             standing      -> t0 = 7            1 window
// A robot needs steps t0-7..t0+12, so t0 runs over 7..(last - 12): 4 windows in all, ordered
// (t0 = 7: A, B, D), (t0 = 8: B).
Recording ToyEth(PseudoRoleStrategy strategy = PseudoRoleStrategy::kSpeedThreshold) {
  Recording rec = LoadEthUcyRecording(FixturePath("eth_ucy/toy/test/toy.txt"), "toy.txt");
  AssignPseudoRoles(rec, strategy);
  return rec;
}

WindowOptions EthOptions() {
  WindowOptions options;
  options.profile = *ProfileByName("eth_ucy");
  options.max_entities = 8;
  return options;
}

void ExpectNear(const Eigen::Vector2d& actual, const Eigen::Vector2d& expected) {
  EXPECT_NEAR(actual.x(), expected.x(), 1e-12);
  EXPECT_NEAR(actual.y(), expected.y(), 1e-12);
}

std::vector<int> EntityIds(const SceneWindow& w) {
  std::vector<int> ids;
  for (const EntityObservation& e : w.observation.entities) ids.push_back(e.id);
  return ids;
}

TEST(SceneWindows, ToyEthCountsAndOrder) {
  const std::vector<SceneWindow> windows = BuildWindows(ToyEth(), EthOptions());
  ASSERT_EQ(windows.size(), 4u);
  const int expected_robot[] = {1, 2, 4, 2};
  const double expected_frame[] = {70, 70, 70, 80};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(windows[i].robot_track_ids, std::vector<int>{expected_robot[i]});
    EXPECT_EQ(windows[i].observation.robots.at(0).id, expected_robot[i]);
    EXPECT_EQ(windows[i].frame, expected_frame[i]);
    EXPECT_NEAR(windows[i].observation.time, expected_frame[i] / 10 * 0.4, 1e-12);
    EXPECT_EQ(windows[i].source, "toy.txt");
    EXPECT_EQ(windows[i].observation.profile.name, "eth_ucy");
    EXPECT_EQ(windows[i].observation.profile.d_safe, 0.45);
  }
  // Stride 2: t0 = 7, 9, ...; nobody is eligible at t0 = 9, so B's t0 = 8 window goes.
  WindowOptions strided = EthOptions();
  strided.stride = 2;
  EXPECT_EQ(BuildWindows(ToyEth(), strided).size(), 3u);
}

TEST(SceneWindows, RobotStateGoalAndFuture) {
  const std::vector<SceneWindow> windows = BuildWindows(ToyEth(), EthOptions());
  const RobotObservation& a = windows[0].observation.robots[0];
  ExpectNear(a.position, {2.8, 0.0});
  ExpectNear(a.velocity, {1.0, 0.0});  // (2.8 - 2.4) / 0.4
  EXPECT_NEAR(a.heading, 0.0, 1e-12);
  ExpectNear(a.goal, {7.6, 0.0});  // p^12 = step 19
  EXPECT_EQ(a.geometry, Eigen::Vector2d::Zero()) << "point data";
  for (int i = 0; i < kObsSteps; ++i) {
    EXPECT_TRUE(a.valid[i]);
    ExpectNear(a.history[i], {0.4 * i, 0.0});  // steps 0..7
  }
  ASSERT_EQ(windows[0].truth.robot_future.size(), 1u);
  for (int s = 1; s <= kPredSteps; ++s) {
    ExpectNear(windows[0].truth.robot_future[0][s - 1], {0.4 * (7 + s), 0.0});
  }
  EXPECT_EQ(windows[0].robot_roles, std::vector<Role>{Role::kPha});  // 1 m/s

  // B walks west: heading pi. D stands still: velocity 0 and heading 0.
  const RobotObservation& b = windows[3].observation.robots[0];
  EXPECT_NEAR(std::fabs(b.heading), M_PI, 1e-12);
  ExpectNear(b.velocity, {-1.0, 0.0});
  const RobotObservation& d = windows[2].observation.robots[0];
  EXPECT_EQ(d.velocity, Eigen::Vector2d::Zero());
  EXPECT_EQ(d.heading, 0.0);
  ExpectNear(d.goal, {10.0, 10.0});
}

TEST(SceneWindows, NeighboursNearestFirstWithPaddedHistories) {
  const std::vector<SceneWindow> windows = BuildWindows(ToyEth(), EthOptions());
  // Robot A at (2.8, 0) at t0 = 7: C (2.8, 1) at 1.0, B (5.2, 3) at 3.84, D (10, 10) at 12.3.
  const SceneWindow& w = windows[0];
  ASSERT_EQ(EntityIds(w), (std::vector<int>{3, 2, 4}));
  const EntityObservation& c = w.observation.entities[0];
  // C was first recorded at step 5: history steps 0..4 (indices 0..4) are padding, masked false
  // and holding C's earliest position (0.4, 1).
  const bool expected_valid[kObsSteps] = {false, false, false, false, false, true, true, true};
  for (int i = 0; i < kObsSteps; ++i) {
    EXPECT_EQ(c.valid[i], expected_valid[i]) << i;
    ExpectNear(c.history[i],
               i < 5 ? Eigen::Vector2d(0.4, 1.0) : Eigen::Vector2d(2.8 + 1.2 * (i - 7), 1.0));
  }
  ExpectNear(c.position(), {2.8, 1.0});
  EXPECT_EQ(c.role, Role::kHnaa);  // 3 m/s over its two observed displacements
  EXPECT_EQ(c.geometry, Eigen::Vector2d::Zero());
  // C's future: steps 8..15 recorded (s = 1..8), 16..19 not: masked, holding step 15 (12.4, 1).
  const FutureMask& mask = w.truth.entity_future_valid[0];
  for (int s = 1; s <= kPredSteps; ++s) {
    EXPECT_EQ(mask[s - 1], s <= 8) << s;
    ExpectNear(w.truth.entity_future[0][s - 1],
               s <= 8 ? Eigen::Vector2d(2.8 + 1.2 * s, 1.0) : Eigen::Vector2d(12.4, 1.0));
  }
  // B and D: full histories and futures; pedestrians by speed (1 m/s, 0 m/s).
  for (int e = 1; e < 3; ++e) {
    for (bool v : w.observation.entities[e].valid) EXPECT_TRUE(v);
    for (bool v : w.truth.entity_future_valid[e]) EXPECT_TRUE(v);
    EXPECT_EQ(w.observation.entities[e].role, Role::kPha);
  }

  // Robot B at (4.8, 3) at t0 = 8: C (4, 1) at 2.15, A (3.2, 0) at 3.4, D at 8.7. A ends at step
  // 19, so its last future step (20) is masked and holds (7.6, 0); C's history has 4 valid steps.
  const SceneWindow& wb = windows[3];
  ASSERT_EQ(EntityIds(wb), (std::vector<int>{3, 1, 4}));
  EXPECT_EQ(wb.observation.entities[0].valid[3], false);
  EXPECT_EQ(wb.observation.entities[0].valid[4], true);
  ExpectNear(wb.observation.entities[0].history[0], {0.4, 1.0});
  for (int s = 1; s <= kPredSteps; ++s) EXPECT_EQ(wb.truth.entity_future_valid[1][s - 1], s <= 11);
  ExpectNear(wb.truth.entity_future[1][11], {7.6, 0.0});
}

TEST(SceneWindows, NeighbourCountAndRangeLimits) {
  WindowOptions one = EthOptions();
  one.max_entities = 1;
  EXPECT_EQ(EntityIds(BuildWindows(ToyEth(), one)[0]), std::vector<int>{3});
  WindowOptions none = EthOptions();
  none.max_entities = 0;
  EXPECT_TRUE(BuildWindows(ToyEth(), none)[0].observation.entities.empty());
  WindowOptions ranged = EthOptions();
  ranged.entity_range = 3.5;  // keeps C (1.0) but not B (3.84) around A; C, A around B
  const std::vector<SceneWindow> windows = BuildWindows(ToyEth(), ranged);
  EXPECT_EQ(EntityIds(windows[0]), std::vector<int>{3});
  EXPECT_EQ(EntityIds(windows[3]), (std::vector<int>{3, 1}));
  for (const SceneWindow& w : windows) {
    EXPECT_EQ(w.truth.entity_future.size(), w.observation.entities.size());
    EXPECT_EQ(w.truth.entity_future_valid.size(), w.observation.entities.size());
  }
}

TEST(SceneWindows, PseudoRoleStrategiesChangeEntityRoles) {
  // Track mean speeds A 1, B 1, C 3, D 0: p90 = 2.4, p98 = 2.88 -> C is SSAA by quantile.
  const std::vector<SceneWindow> quantile =
      BuildWindows(ToyEth(PseudoRoleStrategy::kSpeedQuantile), EthOptions());
  EXPECT_EQ(quantile[0].observation.entities[0].role, Role::kSsaa);
  EXPECT_EQ(quantile[0].observation.entities[1].role, Role::kPha);
  const std::vector<SceneWindow> all_pha =
      BuildWindows(ToyEth(PseudoRoleStrategy::kAllPha), EthOptions());
  for (const SceneWindow& w : all_pha) {
    for (const EntityObservation& e : w.observation.entities) EXPECT_EQ(e.role, Role::kPha);
  }
}

// sdd/from_raw/toy_video0.csv (12 frames per step, pixels / 50):
//   1 Pedestrian steps 0..19 (box 40 x 100 px listed)          -> t0 = 7         1 window
//   2 Biker      steps 0..24 without step 10 (lost)            -> runs 10 and 14 0 windows
//   3 Car        steps 0..30                                   -> t0 = 7..18    12 windows
//   4 Skater     steps 3..8                                                      0 windows
// 13 windows: (t0 = 7: 1, 3), then 3 alone at t0 = 8..18.
Recording ToySdd() {
  const SddBoxSizes boxes = SddBoxSizes::Load(FixturePath("sdd/from_raw/track_box_sizes.csv"));
  return LoadSddRecording(FixturePath("sdd/from_raw/toy_video0.csv"), "toy0", SddProtocol::kRaw,
                          boxes);
}

WindowOptions SddOptions() {
  WindowOptions options;
  options.profile = *ProfileByName("sdd");
  options.max_entities = 12;
  return options;
}

TEST(SceneWindows, ToySddCountsRolesGeometryAndGaps) {
  const std::vector<SceneWindow> windows = BuildWindows(ToySdd(), SddOptions());
  ASSERT_EQ(windows.size(), 13u);
  EXPECT_EQ(windows[0].robot_track_ids, std::vector<int>{1});
  EXPECT_EQ(windows[1].robot_track_ids, std::vector<int>{3});
  EXPECT_EQ(windows[12].frame, 18 * 12.0);

  const SceneWindow& w = windows[0];  // robot 1 at (170, 200) px = (3.4, 4) at t0 = 7
  EXPECT_EQ(w.observation.profile.name, "sdd");
  const RobotObservation& robot = w.observation.robots[0];
  ExpectNear(robot.position, {3.4, 4.0});
  ExpectNear(robot.velocity, {0.5, 0.0});                           // 10 px = 0.2 units per 0.4 s
  EXPECT_TRUE(robot.geometry.isApprox(Eigen::Vector2d(2.0, 0.8)));  // its own box
  EXPECT_EQ(w.robot_roles, std::vector<Role>{Role::kPha});
  EXPECT_EQ(windows[1].robot_roles, std::vector<Role>{Role::kSsaa});
  // Biker (3.2, 10) at 6.00, Skater (8, 8.7) at 6.58, Car (4.5, 16) at 12.05.
  ASSERT_EQ(EntityIds(w), (std::vector<int>{2, 4, 3}));
  EXPECT_EQ(w.observation.entities[0].role, Role::kHnaa);
  EXPECT_EQ(w.observation.entities[1].role, Role::kHnaa);
  EXPECT_EQ(w.observation.entities[2].role, Role::kSsaa);
  EXPECT_TRUE(w.observation.entities[0].geometry.isApprox(Eigen::Vector2d(1.48, 0.94)));
  EXPECT_TRUE(w.observation.entities[2].geometry.isApprox(Eigen::Vector2d(2.24, 1.18)));
  // The Biker's future misses step 10 (s = 3): masked and held at step 9 (120 px -> 2.4, 10).
  const FutureMask& biker_mask = w.truth.entity_future_valid[0];
  for (int s = 1; s <= kPredSteps; ++s) EXPECT_EQ(biker_mask[s - 1], s != 3) << s;
  ExpectNear(w.truth.entity_future[0][2], {2.4, 10.0});
  ExpectNear(w.truth.entity_future[0][3], {(300.0 - 220.0) / 50, 10.0});
  // The Skater (steps 3..8): history indices 3..7 valid, future only s = 1 (step 8).
  const EntityObservation& skater = w.observation.entities[1];
  for (int i = 0; i < kObsSteps; ++i) EXPECT_EQ(skater.valid[i], i >= 3) << i;
  ExpectNear(skater.history[0], {8.0, 415.0 / 50});
  for (int s = 1; s <= kPredSteps; ++s) {
    EXPECT_EQ(w.truth.entity_future_valid[1][s - 1], s == 1);
    ExpectNear(w.truth.entity_future[1][s - 1], {8.0, 440.0 / 50});
  }

  // Robot 3 at (7.5, 16) at t0 = 13 (window 7): Biker (0.8, 10) at 8.99, Pedestrian (4.6, 4) at
  // 12.35. The Biker's history steps 6..13 lack step 10, so only its unbroken run 11..13 counts;
  // indices 0..4 are masked and hold step 11 (80 px -> 1.6, 10).
  const SceneWindow& late = windows[7];
  ASSERT_EQ(late.frame, 13 * 12.0);
  ASSERT_EQ(EntityIds(late), (std::vector<int>{2, 1}));
  const EntityObservation& biker = late.observation.entities[0];
  for (int i = 0; i < kObsSteps; ++i) {
    EXPECT_EQ(biker.valid[i], i >= 5) << i;
    if (i < 5) ExpectNear(biker.history[i], {1.6, 10.0});
  }
  for (int s = 1; s <= kPredSteps; ++s)
    EXPECT_EQ(late.truth.entity_future_valid[0][s - 1], s <= 11);
}

TEST(SceneWindows, EligibleRobotsNeedTwentyRecordedSteps) {
  const Recording rec = ToySdd();
  EXPECT_EQ(EligibleRobots(rec, 7), (std::vector<int>{0, 2}));  // tracks 1 and 3
  EXPECT_EQ(EligibleRobots(rec, 18), std::vector<int>{2});
  EXPECT_TRUE(EligibleRobots(rec, 19).empty());
  EXPECT_TRUE(EligibleRobots(rec, 6).empty());
}

}  // namespace
}  // namespace sage
