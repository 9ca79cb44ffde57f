// The ETH/UCY and SDD loaders on the fixtures (hand-checked values) and on the real files
// (row and track counts of data/README.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "sage_core/data/eth_ucy_reader.h"
#include "sage_core/data/sdd_box_sizes.h"
#include "sage_core/data/sdd_index.h"
#include "sage_core/data/sdd_labels.h"
#include "sage_core/data/sdd_reader.h"
#include "tests/data/data_test_support.h"

namespace sage {
namespace {

using testing_support::FixturePath;
using testing_support::RealDataPath;

std::set<int> TrackIds(const std::vector<TrackPoint>& rows) {
  std::set<int> ids;
  for (const TrackPoint& p : rows) ids.insert(p.track_id);
  return ids;
}

TEST(EthUcyLoader, ParsesIntegerAndDecimalFramesAlike) {
  // toy.txt writes ped 1 as "70\t1\t2.8\t0.0" and the others as "70.0\t2.0\t...".
  const Recording rec =
      LoadEthUcyRecording(FixturePath("eth_ucy/toy/test/toy.txt"), "eth_ucy/toy/test/toy.txt");
  ASSERT_EQ(rec.tracks.size(), 4u);
  EXPECT_EQ(rec.source, "eth_ucy/toy/test/toy.txt");
  EXPECT_EQ(rec.frames_per_step, 10.0);
  EXPECT_EQ(rec.tracks[0].id, 1);
  EXPECT_EQ(rec.tracks[0].first_step, 0);
  EXPECT_EQ(rec.tracks[0].last_step(), 19);
  EXPECT_EQ(rec.tracks[0].At(7), Eigen::Vector2d(2.8, 0.0));
  EXPECT_EQ(rec.tracks[2].id, 3);
  EXPECT_EQ(rec.tracks[2].first_step, 5);  // frames 50..150
  EXPECT_EQ(rec.tracks[2].last_step(), 15);
  // 20 + 21 + 11 + 20 rows.
  EXPECT_EQ(rec.NumSamples(), 72u);
  for (const AgentTrack& t : rec.tracks) {
    EXPECT_EQ(t.geometry, Eigen::Vector2d::Zero()) << "ETH/UCY agents are points";
    EXPECT_FALSE(t.role.has_value()) << "pseudo-roles come later";
  }
}

// data/README.md section 1.3: rows and ped ids of the test recordings.
TEST(EthUcyLoader, RealRowCountsMatchTheReadme) {
  const struct {
    const char* file;
    std::size_t rows;
    std::size_t ids;
  } cases[] = {
      {"eth_ucy/eth/test/biwi_eth.txt", 5492, 360},         // integer frame ids
      {"eth_ucy/hotel/test/biwi_hotel.txt", 6543, 389},     // integer frame ids
      {"eth_ucy/zara1/test/crowds_zara01.txt", 5153, 148},  // "780.0" frame ids
  };
  for (const auto& c : cases) {
    const std::vector<TrackPoint> rows = ReadEthUcyRows(RealDataPath(c.file));
    EXPECT_EQ(rows.size(), c.rows) << c.file;
    EXPECT_EQ(TrackIds(rows).size(), c.ids) << c.file;
  }
  // biwi_eth covers frames 780-12380 (README 1.3), steps 78..1238 on the 10-frame grid.
  const Recording eth = LoadEthUcyRecording(RealDataPath("eth_ucy/eth/test/biwi_eth.txt"), "e");
  EXPECT_EQ(eth.FirstStep(), 78);
  EXPECT_EQ(eth.LastStep(), 1238);
  EXPECT_EQ(eth.NumSamples(), 5492u);
}

TEST(SddLabels, RolesOfSpecSection2) {
  EXPECT_EQ(RoleOfSddLabel("Pedestrian"), Role::kPha);
  EXPECT_EQ(RoleOfSddLabel("Biker"), Role::kHnaa);
  EXPECT_EQ(RoleOfSddLabel("Skater"), Role::kHnaa);
  EXPECT_EQ(RoleOfSddLabel("Cart"), Role::kHnaa);
  EXPECT_EQ(RoleOfSddLabel("Car"), Role::kSsaa);
  EXPECT_EQ(RoleOfSddLabel("Bus"), Role::kSsaa);
  EXPECT_FALSE(RoleOfSddLabel("pedestrian").has_value());
  EXPECT_FALSE(RoleOfSddLabel("Dog").has_value());
}

TEST(SddGeometry, LongerBoxSideIsTheLengthInPixelsOverFifty) {
  EXPECT_TRUE(GeometryFromBoxPx({40.0, 100.0}).isApprox(Eigen::Vector2d(2.0, 0.8)));
  EXPECT_TRUE(GeometryFromBoxPx({134.0, 99.0}).isApprox(Eigen::Vector2d(2.68, 1.98)));
  const SddBoxSizes boxes = SddBoxSizes::Load(FixturePath("sdd/from_raw/track_box_sizes.csv"));
  EXPECT_EQ(boxes.size(), 2u);
  // Listed track: its own box. Unlisted: the label's median (Car 59 x 112 px, README 2.4).
  EXPECT_TRUE(
      SddTrackGeometry(boxes, "toy", 0, 1, "Pedestrian").isApprox(Eigen::Vector2d(2.0, 0.8)));
  EXPECT_TRUE(SddTrackGeometry(boxes, "toy", 0, 3, "Car").isApprox(Eigen::Vector2d(2.24, 1.18)));
  EXPECT_TRUE(SddTrackGeometry(boxes, "toy", 1, 1, "Pedestrian")
                  .isApprox(Eigen::Vector2d(57.5 / 50, 36.0 / 50)));
}

TEST(SddLoader, RawFixtureInSageUnitsWithRolesAndGeometry) {
  const SddBoxSizes boxes = SddBoxSizes::Load(FixturePath("sdd/from_raw/track_box_sizes.csv"));
  const Recording rec = LoadSddRecording(FixturePath("sdd/from_raw/toy_video0.csv"), "raw0",
                                         SddProtocol::kRaw, boxes);
  ASSERT_EQ(rec.tracks.size(), 4u);
  EXPECT_EQ(rec.frames_per_step, 12.0);
  EXPECT_EQ(rec.NumSamples(), 81u);  // 20 + 24 + 31 + 6 rows
  const AgentTrack& ped = rec.tracks[0];
  // Row "84,1,170.0,200.0,Pedestrian": step 7 at (170, 200) px = (3.4, 4.0).
  EXPECT_TRUE(ped.At(7).isApprox(Eigen::Vector2d(3.4, 4.0)));
  EXPECT_EQ(ped.role, Role::kPha);
  EXPECT_TRUE(ped.geometry.isApprox(Eigen::Vector2d(2.0, 0.8)));
  const AgentTrack& biker = rec.tracks[1];
  EXPECT_EQ(biker.label, "Biker");
  EXPECT_EQ(biker.role, Role::kHnaa);
  EXPECT_TRUE(biker.geometry.isApprox(Eigen::Vector2d(74.0 / 50, 47.0 / 50)));
  EXPECT_FALSE(biker.Has(10)) << "frame 120 was lost";
  EXPECT_EQ(biker.RunEndingAt(9), 10);
  EXPECT_EQ(biker.RunEndingAt(13), 3);
  EXPECT_EQ(rec.tracks[2].role, Role::kSsaa);
  EXPECT_EQ(rec.tracks[3].role, Role::kHnaa);  // Skater
}

TEST(SddLoader, MulticlassFixtureIsResampledWithinRuns) {
  const SddBoxSizes boxes;
  const Recording rec = LoadSddRecording(FixturePath("sdd/from_multiclass_sgcn/toy_video0.csv"),
                                         "mc0", SddProtocol::kMulticlass, boxes);
  ASSERT_EQ(rec.tracks.size(), 2u);
  const AgentTrack& ped = rec.tracks[0];
  // Samples at frames 0..100 and 130..250 (x = frame px, y = 1000 - 2 frame px). The 12-frame
  // grid gives 0..96 (steps 0..8) and 132..240 (steps 11..20); 108 and 120 fall in the gap.
  EXPECT_EQ(ped.first_step, 0);
  EXPECT_EQ(ped.last_step(), 20);
  EXPECT_EQ(ped.NumSamples(), 19u);
  EXPECT_FALSE(ped.Has(9));
  EXPECT_FALSE(ped.Has(10));
  EXPECT_NEAR(ped.At(1).x(), 12.0 / 50, 1e-12);  // between frames 10 and 20
  EXPECT_NEAR(ped.At(1).y(), 976.0 / 50, 1e-12);
  EXPECT_NEAR(ped.At(11).x(), 132.0 / 50, 1e-12);
  EXPECT_NEAR(ped.At(11).y(), 736.0 / 50, 1e-12);
  EXPECT_TRUE(ped.geometry.isApprox(Eigen::Vector2d(57.5 / 50, 36.0 / 50)));  // label median
  const AgentTrack& cart = rec.tracks[1];
  EXPECT_EQ(cart.NumSamples(), 26u);  // frames 0..300 -> grid 0, 12, ..., 300
  EXPECT_NEAR(cart.At(1).y(), 56.0 / 50, 1e-12);
}

// data/README.md section 2.6, per-file table of sdd/from_raw. The README's "Totals" line
// (38,378 rows, 1,054 tracks) also counts a video that is not in data/ (its table lists 22 files
// summing to 36,333 rows and 997 tracks, which is what the folder holds).
TEST(SddLoader, RealFromRawCountsMatchTheReadmeTable) {
  const std::string folder = RealDataPath("sdd/from_raw");
  std::size_t rows = 0;
  std::size_t tracks = 0;
  std::size_t files = 0;
  std::map<std::string, std::size_t> rows_per_label;
  std::map<std::string, std::size_t> tracks_per_label;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name == "track_box_sizes.csv") continue;
    const SddRows file = ReadSddRows(entry.path().string());
    ++files;
    rows += file.points.size();
    tracks += file.labels.size();
    for (const TrackPoint& p : file.points) ++rows_per_label[file.labels.at(p.track_id)];
    for (const auto& [id, label] : file.labels) ++tracks_per_label[label];
    if (name == "gates_video2.csv") {  // README: 4724 rows, 124 tracks
      EXPECT_EQ(file.points.size(), 4724u);
      EXPECT_EQ(file.labels.size(), 124u);
    }
  }
  EXPECT_EQ(files, 22u);
  EXPECT_EQ(rows, 36333u);
  EXPECT_EQ(tracks, 997u);
  // Column sums of the README table (Ped/Biker/Skater/Cart/Car/Bus).
  EXPECT_EQ(rows_per_label["Pedestrian"], 24763u);
  EXPECT_EQ(rows_per_label["Biker"], 8128u);
  EXPECT_EQ(rows_per_label["Skater"], 533u);
  EXPECT_EQ(rows_per_label["Cart"], 550u);
  EXPECT_EQ(rows_per_label["Car"], 1887u);
  EXPECT_EQ(rows_per_label["Bus"], 472u);
  EXPECT_EQ(tracks_per_label["Pedestrian"], 568u);
  EXPECT_EQ(tracks_per_label["Biker"], 322u);
  EXPECT_EQ(tracks_per_label["Bus"], 9u);
  // Every track has its median box.
  EXPECT_EQ(SddBoxSizes::Load(folder + "/track_box_sizes.csv").size(), 997u);
}

TEST(SddLoader, RealIndexSplitsBothProtocols) {
  const std::vector<SddIndexEntry> index = ReadSddIndex(RealDataPath("sdd/index.csv"));
  std::map<std::string, int> per_source;
  for (const SddIndexEntry& e : index) ++per_source[e.source + "/" + e.split];
  // README 2.6: the 22 raw videos' splits (train 11, val 4, test 7); 56 multiclass videos.
  EXPECT_EQ(per_source["raw/train"], 11);
  EXPECT_EQ(per_source["raw/val"], 4);
  EXPECT_EQ(per_source["raw/test"], 7);
  EXPECT_EQ(per_source["multiclass_sgcn/train"] + per_source["multiclass_sgcn/val"] +
                per_source["multiclass_sgcn/test"],
            56);
  // quad_video0 (test) exists in both; Multiclass-SGCN has 142 rows and 5 tracks of it.
  const SddRows quad = ReadSddRows(RealDataPath("sdd/from_multiclass_sgcn/quad_video0.csv"));
  EXPECT_EQ(quad.points.size(), 142u);
  EXPECT_EQ(quad.labels.size(), 5u);
}

}  // namespace
}  // namespace sage
