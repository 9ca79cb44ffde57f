// Multi-robot proxy windows: the deterministic robot groups and the windows built from them.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "sage_core/data/robot_groups.h"
#include "sage_core/data/scene_windows.h"
#include "sage_core/data/sdd_box_sizes.h"
#include "sage_core/data/sdd_reader.h"
#include "tests/data/data_test_support.h"

namespace sage {
namespace {

using testing_support::FixturePath;

TEST(RobotGroups, SeedsInIdOrderWithNearestNeighboursAndNoDuplicates) {
  // Two clusters on a line: indices 0, 1, 2 near x = 0 and 3, 4 near x = 10.
  const std::vector<Eigen::Vector2d> p = {{0, 0}, {1, 0}, {2.5, 0}, {10, 0}, {11, 0}};
  // Seeds: 0 -> {0,1,2}; 1 -> {1,0,2} (same set, skipped); 2 -> {2,1,0} (skipped);
  // 3 -> {3,4} + nearest of 0,1,2 to x=10 is 2 -> {2,3,4}; 4 -> {4,3,2} (skipped).
  EXPECT_EQ(ChooseRobotGroups(p, 3), (std::vector<std::vector<int>>{{0, 1, 2}, {2, 3, 4}}));
  // Pairs: 0 -> {0,1}; 1 -> {0,1} again; 2 -> {1,2} (1.5 away vs 2.5); 3 -> {3,4}; 4 -> {3,4}.
  EXPECT_EQ(ChooseRobotGroups(p, 2), (std::vector<std::vector<int>>{{0, 1}, {1, 2}, {3, 4}}));
  EXPECT_EQ(ChooseRobotGroups(p, 5), (std::vector<std::vector<int>>{{0, 1, 2, 3, 4}}));
  EXPECT_TRUE(ChooseRobotGroups(p, 6).empty());
  EXPECT_EQ(ChooseRobotGroups(p, 1).size(), 5u);
}

TEST(RobotGroups, TiesGoToTheLowerIndex) {
  // 1 and 2 are both 1.0 from seed 0: the lower index joins.
  const std::vector<Eigen::Vector2d> p = {{0, 0}, {1, 0}, {-1, 0}};
  EXPECT_EQ(ChooseRobotGroups(p, 2).front(), (std::vector<int>{0, 1}));
  // Coincident agents: the seed itself always belongs to its group.
  const std::vector<Eigen::Vector2d> same = {{0, 0}, {0, 0}, {0, 0}};
  EXPECT_EQ(ChooseRobotGroups(same, 2), (std::vector<std::vector<int>>{{0, 1}, {0, 2}}));
}

TEST(MultiRobotWindows, ToySddPairAtTheOnlySharedInstant) {
  // In toy_video0 only tracks 1 and 3 are eligible together (t0 = 7); later only 3 is.
  const SddBoxSizes boxes = SddBoxSizes::Load(FixturePath("sdd/from_raw/track_box_sizes.csv"));
  const Recording rec = LoadSddRecording(FixturePath("sdd/from_raw/toy_video0.csv"), "toy0",
                                         SddProtocol::kRaw, boxes);
  WindowOptions options;
  options.profile = *ProfileByName("sdd");
  options.max_entities = 12;
  options.num_robots = 2;
  const std::vector<SceneWindow> windows = BuildWindows(rec, options);
  ASSERT_EQ(windows.size(), 1u);
  const SceneWindow& w = windows[0];
  EXPECT_EQ(w.frame, 84.0);
  EXPECT_EQ(w.robot_track_ids, (std::vector<int>{1, 3}));
  EXPECT_EQ(w.robot_roles, (std::vector<Role>{Role::kPha, Role::kSsaa}));
  ASSERT_EQ(w.observation.robots.size(), 2u);
  ASSERT_EQ(w.truth.robot_future.size(), 2u);
  // Each robot's goal is its own recorded endpoint p^12 (step 19): track 1 at (290, 200) px,
  // track 3 at (525, 800) px.
  EXPECT_TRUE(w.observation.robots[0].goal.isApprox(Eigen::Vector2d(5.8, 4.0)));
  EXPECT_TRUE(w.observation.robots[1].goal.isApprox(Eigen::Vector2d(10.5, 16.0)));
  EXPECT_TRUE(w.truth.robot_future[1][11].isApprox(Eigen::Vector2d(10.5, 16.0)));
  // Entities: the others present at t0, nearest to any robot first: Biker 6.00 (to robot 1),
  // Skater 6.58 (to robot 1).
  ASSERT_EQ(w.observation.entities.size(), 2u);
  EXPECT_EQ(w.observation.entities[0].id, 2);
  EXPECT_EQ(w.observation.entities[1].id, 4);
  options.max_entities = 1;
  EXPECT_EQ(BuildWindows(rec, options)[0].observation.entities.size(), 1u);
  options.num_robots = 3;
  EXPECT_TRUE(BuildWindows(rec, options).empty());
}

TEST(MultiRobotWindows, EveryGroupIsEligibleAndDistinctOnRealData) {
  // quad_video1 (raw, 17 tracks): a small real file with several simultaneous agents.
  const SddBoxSizes boxes =
      SddBoxSizes::Load(testing_support::RealDataPath("sdd/from_raw/track_box_sizes.csv"));
  const Recording rec =
      LoadSddRecording(testing_support::RealDataPath("sdd/from_raw/quad_video1.csv"), "q1",
                       SddProtocol::kRaw, boxes);
  WindowOptions options;
  options.profile = *ProfileByName("sdd");
  options.max_entities = 12;
  options.num_robots = 3;
  const std::vector<SceneWindow> windows = BuildWindows(rec, options);
  ASSERT_FALSE(windows.empty());
  std::set<std::pair<double, std::vector<int>>> seen;
  for (const SceneWindow& w : windows) {
    ASSERT_EQ(w.robot_track_ids.size(), 3u);
    EXPECT_TRUE(std::is_sorted(w.robot_track_ids.begin(), w.robot_track_ids.end()));
    EXPECT_TRUE(seen.insert({w.frame, w.robot_track_ids}).second) << "duplicate group";
    const int t0 = static_cast<int>(w.frame / 12);
    for (int id : w.robot_track_ids) {
      for (const EntityObservation& e : w.observation.entities) EXPECT_NE(e.id, id);
      const auto it = std::find_if(rec.tracks.begin(), rec.tracks.end(),
                                   [&](const AgentTrack& t) { return t.id == id; });
      ASSERT_NE(it, rec.tracks.end());
      EXPECT_GE(it->RunEndingAt(t0 + kPredSteps), kWindowSteps);
    }
    EXPECT_LE(w.observation.entities.size(), 12u);
  }
}

}  // namespace
}  // namespace sage
