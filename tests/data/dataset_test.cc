// Dataset specs and assembly: source names, file lists, splits from the SDD index, protocols
// kept apart, counts on the fixture data root and on one small real split.
#include "sage_core/data/dataset.h"

#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "sage_core/data/dataset_spec.h"
#include "sage_core/data/dataset_stats.h"
#include "tests/data/data_test_support.h"

namespace sage {
namespace {

using testing_support::DataErrorMessage;
using testing_support::FixtureRoot;

TEST(DatasetSpec, ParsesSourcesAndRejectsBadOnes) {
  const DatasetSpec eth = ParseDatasetSource("eth_ucy/zara1/test");
  EXPECT_EQ(eth.family, DatasetFamily::kEthUcy);
  EXPECT_EQ(eth.scene, "zara1");
  EXPECT_EQ(eth.split, "test");
  EXPECT_EQ(SourceName(eth), "eth_ucy/zara1/test");
  const DatasetSpec sdd = ParseDatasetSource("sdd/multiclass/val");
  EXPECT_EQ(sdd.family, DatasetFamily::kSdd);
  EXPECT_EQ(sdd.protocol, SddProtocol::kMulticlass);
  EXPECT_EQ(SourceName(sdd), "sdd/multiclass/val");
  EXPECT_EQ(DataErrorMessage([] { ParseDatasetSource("sdd/raw"); }),
            "dataset source 'sdd/raw' is not eth_ucy/<scene>/<split> or "
            "sdd/<raw|multiclass>/<split>");
  EXPECT_EQ(DataErrorMessage([] { ParseDatasetSource("sdd/lost/test"); }),
            "dataset source 'sdd/lost/test': SDD protocol must be raw or multiclass");
  EXPECT_EQ(DataErrorMessage([] { ParseDatasetSource("eth_ucy/eth/dev"); }),
            "dataset source 'eth_ucy/eth/dev': split must be train, val or test");
  EXPECT_EQ(DataErrorMessage([] { ParseDatasetSource("eth_ucy/../test"); }),
            "dataset source 'eth_ucy/../test': bad scene name");
  DatasetSpec bad = eth;
  bad.stride = 0;
  EXPECT_EQ(DataErrorMessage([&] { ValidateSpec(bad); }),
            "eth_ucy/zara1/test: stride must be at least 1");
}

TEST(DatasetSpec, DefaultsPerDatasetAndCanonicalText) {
  DatasetSpec eth = ParseDatasetSource("eth_ucy/eth/train");
  DatasetSpec sdd = ParseDatasetSource("sdd/raw/train");
  EXPECT_EQ(WindowOptionsFor(eth).max_entities, 8);
  EXPECT_EQ(WindowOptionsFor(sdd).max_entities, 12);
  EXPECT_EQ(WindowOptionsFor(eth).profile.name, "eth_ucy");
  EXPECT_EQ(WindowOptionsFor(sdd).profile.name, "sdd");
  EXPECT_EQ(CanonicalSpec(eth),
            "source=eth_ucy/eth/train roles=speed_threshold num_robots=1 max_entities=8 "
            "entity_range=0 stride=1");
  EXPECT_EQ(CanonicalSpec(sdd),
            "source=sdd/raw/train roles=labels num_robots=1 max_entities=12 entity_range=0 "
            "stride=1");
  eth.max_entities = 8;  // the same as the default: the same dataset
  EXPECT_EQ(CanonicalSpec(eth), CanonicalSpec(ParseDatasetSource("eth_ucy/eth/train")));
  sdd.roles = PseudoRoleStrategy::kAllPha;  // SDD roles come from labels: no difference
  EXPECT_EQ(CanonicalSpec(sdd), CanonicalSpec(ParseDatasetSource("sdd/raw/train")));
}

TEST(Dataset, ListsFilesPerSplitAndProtocol) {
  const DatasetFiles eth = ListDatasetFiles(ParseDatasetSource("eth_ucy/toy/train"), FixtureRoot());
  EXPECT_EQ(eth.recordings, (std::vector<std::string>{"eth_ucy/toy/train/one_track.txt",
                                                      "eth_ucy/toy/train/short_track.txt"}));
  EXPECT_TRUE(eth.auxiliary.empty());
  const DatasetFiles raw = ListDatasetFiles(ParseDatasetSource("sdd/raw/test"), FixtureRoot());
  EXPECT_EQ(raw.recordings, std::vector<std::string>{"sdd/from_raw/toy_video0.csv"});
  EXPECT_EQ(raw.auxiliary,
            (std::vector<std::string>{"sdd/index.csv", "sdd/from_raw/track_box_sizes.csv"}));
  const DatasetFiles mc =
      ListDatasetFiles(ParseDatasetSource("sdd/multiclass/test"), FixtureRoot());
  EXPECT_EQ(mc.recordings, std::vector<std::string>{"sdd/from_multiclass_sgcn/toy_video0.csv"});
  EXPECT_EQ(DataErrorMessage([] {
              ListDatasetFiles(ParseDatasetSource("eth_ucy/nowhere/test"), FixtureRoot());
            }),
            FixtureRoot() + "/eth_ucy/nowhere/test: no such directory (ETH/UCY scene 'nowhere')");
  EXPECT_EQ(DataErrorMessage(
                [] { ListDatasetFiles(ParseDatasetSource("sdd/multiclass/val"), FixtureRoot()); }),
            FixtureRoot() + "/sdd/index.csv: no multiclass_sgcn files in split val");
}

TEST(Dataset, FixtureWindowCountsByHand) {
  // eth_ucy/toy/train: one_track.txt has one pedestrian over steps 3..27 (25 steps), so t0 =
  // 10..15: 6 windows; short_track.txt has 19 steps: none.
  EXPECT_EQ(BuildDataset(ParseDatasetSource("eth_ucy/toy/train"), FixtureRoot()).size(), 6u);
  // eth_ucy/toy/test: 4 windows (see scene_windows_test.cc).
  EXPECT_EQ(BuildDataset(ParseDatasetSource("eth_ucy/toy/test"), FixtureRoot()).size(), 4u);
  // sdd raw test = toy_video0: 13; raw train = toy_video1: the standing Bus (20 steps, t0 = 7)
  // and a pedestrian over 22 steps (t0 = 7, 8, 9): 4.
  const std::vector<SceneWindow> raw_test =
      BuildDataset(ParseDatasetSource("sdd/raw/test"), FixtureRoot());
  EXPECT_EQ(raw_test.size(), 13u);
  const std::vector<SceneWindow> raw_train =
      BuildDataset(ParseDatasetSource("sdd/raw/train"), FixtureRoot());
  ASSERT_EQ(raw_train.size(), 4u);
  EXPECT_EQ(raw_train[0].robot_track_ids, std::vector<int>{5});
  EXPECT_TRUE(raw_train[0].observation.robots[0].geometry.isApprox(Eigen::Vector2d(3.0, 1.2)));
  EXPECT_EQ(raw_train[0].observation.robots[0].heading, 0.0);  // a standing bus
  // multiclass test = the 3 fps toy_video0: the pedestrian has a gap (no 20-step run); the Cart
  // covers frames 0..300 = 26 grid steps, t0 = 7..13: 7 windows.
  const std::vector<SceneWindow> mc =
      BuildDataset(ParseDatasetSource("sdd/multiclass/test"), FixtureRoot());
  ASSERT_EQ(mc.size(), 7u);
  for (const SceneWindow& w : mc) {
    EXPECT_EQ(w.source, "sdd/from_multiclass_sgcn/toy_video0.csv") << "protocols never mix";
    EXPECT_EQ(w.robot_track_ids, std::vector<int>{2});
    EXPECT_EQ(w.robot_roles, std::vector<Role>{Role::kHnaa});
  }
  for (const SceneWindow& w : raw_test) EXPECT_EQ(w.source, "sdd/from_raw/toy_video0.csv");
}

// The fixture's box-size file lists track 1 of toy_video0 and track 5 of toy_video1 only.
TEST(Dataset, TracksMissingFromTheBoxSizeFileAreCountedInOneWarning) {
  std::ostringstream warnings;
  const std::vector<SceneWindow> test =
      BuildDataset(ParseDatasetSource("sdd/raw/test"), FixtureRoot(), &warnings);
  EXPECT_EQ(test.size(), 13u) << "the warning changes nothing else";
  EXPECT_EQ(warnings.str(),
            "warning: 3 of 4 SDD tracks (in 1 of 1 files) are not in "
            "sdd/from_raw/track_box_sizes.csv: they get their label's median box\n");
  std::ostringstream eth;
  BuildDataset(ParseDatasetSource("eth_ucy/toy/test"), FixtureRoot(), &eth);
  EXPECT_EQ(eth.str(), "") << "ETH/UCY has no box sizes to miss";
  const std::vector<Recording> real =
      LoadRecordings(ParseDatasetSource("sdd/raw/test"), testing_support::RealDataRoot());
  EXPECT_EQ(GeometryFallbackWarning(real), "") << "the shipped file lists every shipped track";
}

TEST(Dataset, StatsCountRolesAndPadding) {
  const std::vector<SceneWindow> windows =
      BuildDataset(ParseDatasetSource("sdd/raw/test"), FixtureRoot());
  const DatasetStats stats = ComputeStats(windows);
  EXPECT_EQ(stats.windows, 13u);
  EXPECT_EQ(stats.sources, 1u);
  EXPECT_EQ(stats.robots, 13u);
  EXPECT_EQ(stats.robots_by_role[RoleId(Role::kPha)], 1u);
  EXPECT_EQ(stats.robots_by_role[RoleId(Role::kSsaa)], 12u);
  // Entities: t0 = 7: robot 1 sees 2, 3, 4 and robot 3 sees 1, 2, 4 (6). Robot 3 alone at
  // t0 = 8..18: the Pedestrian through step 19 (11 windows), the Biker through step 24 but not
  // at step 10 (10 windows), the Skater at step 8 (1 window): 22. Total 28.
  EXPECT_EQ(stats.entities, 28u);
  EXPECT_EQ(stats.entities_by_role[RoleId(Role::kPha)], 1u + 11u);
  EXPECT_EQ(stats.entities_by_role[RoleId(Role::kHnaa)], 4u + 11u);
  EXPECT_EQ(stats.entities_by_role[RoleId(Role::kSsaa)], 1u);
  EXPECT_EQ(stats.entity_history_steps, 28u * 8);
  EXPECT_EQ(stats.entity_future_steps, 28u * 12);
  EXPECT_LT(stats.entity_history_valid, stats.entity_history_steps);
}

TEST(Dataset, RealEthUcyTestSplitHasPointAgentsAndItsProfile) {
  const std::vector<SceneWindow> windows =
      BuildDataset(ParseDatasetSource("eth_ucy/zara1/test"), testing_support::RealDataRoot());
  ASSERT_FALSE(windows.empty());
  std::set<std::string> sources;
  for (const SceneWindow& w : windows) {
    sources.insert(w.source);
    ASSERT_EQ(w.observation.robots.size(), 1u);
    EXPECT_EQ(w.observation.robots[0].geometry, Eigen::Vector2d::Zero());
    EXPECT_LE(w.observation.entities.size(), 8u);
    for (const EntityObservation& e : w.observation.entities) {
      EXPECT_EQ(e.geometry, Eigen::Vector2d::Zero());
      EXPECT_TRUE(e.valid[kObsSteps - 1]) << "an entity is present at t = 0";
    }
    EXPECT_EQ(w.observation.profile.name, "eth_ucy");
  }
  EXPECT_EQ(sources, std::set<std::string>{"eth_ucy/zara1/test/crowds_zara01.txt"});
}

}  // namespace
}  // namespace sage
