// SDD 3 fps -> 0.4 s resampling: exact linear interpolation inside runs, nothing in a gap.
#include "sage_core/data/resample.h"

#include <gtest/gtest.h>

#include "sage_core/data/sdd_reader.h"

namespace sage {
namespace {

TrackSeries Series(const std::vector<double>& frames) {
  TrackSeries s;
  s.id = 9;
  for (double f : frames) {
    s.frames.push_back(f);
    s.positions.emplace_back(f * f, -f);  // curved in x, so the bracket matters
    s.lines.push_back(static_cast<std::size_t>(f));
  }
  return s;
}

TEST(Resample, InterpolatesOnTheTwelveFrameGridWithinRuns) {
  // Runs: 0..40 (10 apart) | gap of 30 | 70..90.
  const TrackSeries in = Series({0, 10, 20, 30, 40, 70, 80, 90});
  const TrackSeries out = ResampleSeries(in, kSddFramesPerStep, kSddMulticlassMaxGap);
  EXPECT_EQ(out.id, 9);
  // Grid frames inside [0, 40]: 0, 12, 24, 36; inside [70, 90]: 72, 84. 48 and 60 are in the gap.
  ASSERT_EQ(out.frames, (std::vector<double>{0, 12, 24, 36, 72, 84}));
  // x: linear between the bracketing samples of f^2, not f^2 itself.
  EXPECT_DOUBLE_EQ(out.positions[0].x(), 0.0);                               // on the sample
  EXPECT_DOUBLE_EQ(out.positions[1].x(), 100.0 + 0.2 * (400.0 - 100.0));     // 160
  EXPECT_DOUBLE_EQ(out.positions[2].x(), 400.0 + 0.4 * (900.0 - 400.0));     // 600
  EXPECT_DOUBLE_EQ(out.positions[3].x(), 900.0 + 0.6 * (1600.0 - 900.0));    // 1320
  EXPECT_DOUBLE_EQ(out.positions[4].x(), 4900.0 + 0.2 * (6400.0 - 4900.0));  // 5200
  EXPECT_DOUBLE_EQ(out.positions[5].x(), 6400.0 + 0.4 * (8100.0 - 6400.0));  // 7080
  // y = -f is linear, so the interpolation reproduces it.
  EXPECT_DOUBLE_EQ(out.positions[1].y(), -12.0);
  EXPECT_DOUBLE_EQ(out.positions[4].y(), -72.0);
  for (std::size_t line : out.lines) EXPECT_EQ(line, 0u);
}

TEST(Resample, NeverFillsAGapEvenBetweenNearbyGridFrames) {
  // 10 -> 30 is 20 frames apart: a gap, though grid frames 12 and 24 lie between them.
  const TrackSeries out =
      ResampleSeries(Series({0, 10, 30, 40}), kSddFramesPerStep, kSddMulticlassMaxGap);
  ASSERT_EQ(out.frames, (std::vector<double>{0, 36}));
  EXPECT_DOUBLE_EQ(out.positions[1].x(), 900.0 + 0.6 * (1600.0 - 900.0));
  // A single sample yields a grid value only when it sits on the grid (60 does, 50 does not).
  EXPECT_EQ(ResampleSeries(Series({60}), 12, 10).frames, (std::vector<double>{60}));
  EXPECT_TRUE(ResampleSeries(Series({50}), 12, 10).frames.empty());
  EXPECT_TRUE(ResampleSeries(Series({}), 12, 10).frames.empty());
}

TEST(Resample, SamplesOnCommonMultiplesAreCopiedBitForBit) {
  TrackSeries in;
  in.frames = {50, 60, 70};
  in.positions = {{0.1, 0.2}, {0.3 + 1e-17, 1.0 / 3.0}, {0.9, 0.7}};
  in.lines = {1, 2, 3};
  const TrackSeries out = ResampleSeries(in, 12, 10);
  ASSERT_EQ(out.frames, (std::vector<double>{60}));
  EXPECT_EQ(out.positions[0], in.positions[1]);
}

}  // namespace
}  // namespace sage
