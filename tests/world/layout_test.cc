#include "world/layout.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace sage {
namespace {

Obstacle MakeBox(double cx, double cy, double hx, double hy, double yaw = 0.0) {
  Obstacle box;
  box.center = Eigen::Vector2d(cx, cy);
  box.half_extents = Eigen::Vector2d(hx, hy);
  box.yaw = yaw;
  return box;
}

Obstacle MakeCylinder(double cx, double cy, double r) {
  Obstacle c;
  c.shape = Obstacle::Shape::kCylinder;
  c.center = Eigen::Vector2d(cx, cy);
  c.radius = r;
  return c;
}

Layout Make(LayoutType type) {
  LayoutSpec spec;
  spec.type = type;
  return MakeLayout(spec);
}

TEST(SignedDistanceTest, AxisAlignedBoxOutsideInsideAndOnTheBoundary) {
  const Obstacle box = MakeBox(0.0, 0.0, 2.0, 1.0);
  EXPECT_DOUBLE_EQ(SignedDistance(box, {3.0, 0.0}), 1.0);             // off the +x face
  EXPECT_DOUBLE_EQ(SignedDistance(box, {0.0, -2.5}), 1.5);            // off the -y face
  EXPECT_DOUBLE_EQ(SignedDistance(box, {3.0, 2.0}), std::sqrt(2.0));  // off the corner
  EXPECT_DOUBLE_EQ(SignedDistance(box, {0.0, 0.0}), -1.0);            // centre: nearest face y
  EXPECT_DOUBLE_EQ(SignedDistance(box, {1.5, 0.5}), -0.5);
  EXPECT_DOUBLE_EQ(SignedDistance(box, {0.0, 1.0}), 0.0);
}

TEST(SignedDistanceTest, RotatedBoxUsesItsOwnFrame) {
  // A 4 x 1 box at (1, 1) turned by 90 degrees stands along y.
  const Obstacle box = MakeBox(1.0, 1.0, 2.0, 0.5, M_PI / 2);
  EXPECT_NEAR(SignedDistance(box, {1.0, 3.5}), 0.5, 1e-12);
  EXPECT_NEAR(SignedDistance(box, {2.0, 1.0}), 0.5, 1e-12);
  EXPECT_NEAR(SignedDistance(box, {1.0, 2.5}), -0.5, 1e-12);
  // A unit square turned by 45 degrees has its corner at x = sqrt(2).
  const Obstacle diamond = MakeBox(0.0, 0.0, 1.0, 1.0, M_PI / 4);
  EXPECT_NEAR(SignedDistance(diamond, {std::sqrt(2.0) + 0.5, 0.0}), 0.5, 1e-12);
  EXPECT_NEAR(SignedDistance(diamond, {0.0, 0.0}), -1.0, 1e-12);
}

// An axis-aligned box skips the rotation into its frame: the distances are those of the rotation
// by -0 (cosine 1, sine -0) to the last bit.
TEST(SignedDistanceTest, AxisAlignedBoxesGiveTheRotatedFramesDistancesExactly) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  for (int i = 0; i < 2000; ++i) {
    const Obstacle box = MakeBox(u(rng), u(rng), 0.1 + std::abs(u(rng)), 0.1 + std::abs(u(rng)));
    const Eigen::Vector2d p(u(rng), u(rng));
    const Eigen::Vector2d local = Eigen::Rotation2Dd(-0.0) * (p - box.center);
    const Eigen::Vector2d excess = local.cwiseAbs() - box.half_extents;
    const double expected = excess.cwiseMax(0.0).norm() + std::min(excess.maxCoeff(), 0.0);
    EXPECT_EQ(SignedDistance(box, p), expected) << i;
  }
}

TEST(SignedDistanceTest, Cylinder) {
  const Obstacle c = MakeCylinder(2.0, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(SignedDistance(c, {0.0, 0.0}), 1.0);
  EXPECT_DOUBLE_EQ(SignedDistance(c, {2.0, 0.5}), -0.5);
  EXPECT_DOUBLE_EQ(SignedDistance(c, {2.0, 4.0}), 3.0);
}

TEST(LayoutNamesTest, NineLayoutsRoundTripThroughTheirNames) {
  const std::vector<std::string> expected = {"open",       "crossing",     "corridor",
                                             "bottleneck", "intersection", "doorway",
                                             "hallway",    "roundabout",   "open-crowd"};
  ASSERT_EQ(AllLayouts().size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(LayoutName(AllLayouts()[i]), expected[i]);
    EXPECT_EQ(ParseLayout(expected[i]), AllLayouts()[i]);
  }
  EXPECT_FALSE(ParseLayout("maze").has_value());
  EXPECT_FALSE(ParseLayout("Open").has_value());
}

TEST(LayoutTest, DefaultSizesAreCentredOnTheOrigin) {
  const struct {
    LayoutType type;
    double x, y;
  } cases[] = {
      {LayoutType::kOpen, 20, 20},         {LayoutType::kCrossing, 20, 20},
      {LayoutType::kCorridor, 24, 4},      {LayoutType::kBottleneck, 20, 12},
      {LayoutType::kIntersection, 20, 20}, {LayoutType::kDoorway, 20, 10},
      {LayoutType::kHallway, 20, 3},       {LayoutType::kRoundabout, 20, 20},
      {LayoutType::kOpenCrowd, 24, 24},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string(LayoutName(c.type)));
    const Layout layout = Make(c.type);
    EXPECT_EQ(layout.spec.size, Eigen::Vector2d(c.x, c.y));
    EXPECT_EQ(layout.min_corner, Eigen::Vector2d(-c.x / 2, -c.y / 2));
    EXPECT_EQ(layout.max_corner, Eigen::Vector2d(c.x / 2, c.y / 2));
  }
}

// Every point 0.1 m beyond the arena boundary, corners included, lies inside a wall, and every
// wall is 0.2 m thick and 1 m high.
TEST(LayoutTest, EveryLayoutIsEnclosedByWalls) {
  for (const LayoutType type : AllLayouts()) {
    SCOPED_TRACE(std::string(LayoutName(type)));
    const Layout layout = Make(type);
    const Eigen::Vector2d lo = layout.min_corner, hi = layout.max_corner;
    for (int i = 0; i <= 200; ++i) {
      const double s = i / 200.0;
      const double x = lo.x() - 0.1 + s * (hi.x() - lo.x() + 0.2);
      const double y = lo.y() - 0.1 + s * (hi.y() - lo.y() + 0.2);
      for (const Eigen::Vector2d& p :
           {Eigen::Vector2d(x, lo.y() - 0.1), Eigen::Vector2d(x, hi.y() + 0.1),
            Eigen::Vector2d(lo.x() - 0.1, y), Eigen::Vector2d(hi.x() + 0.1, y)}) {
        ASSERT_LT(layout.Clearance(p), 0.0) << p.transpose();
      }
    }
    for (const Obstacle& o : layout.obstacles) {
      EXPECT_DOUBLE_EQ(o.height, 1.0);
      if (o.shape == Obstacle::Shape::kBox && o.half_extents.minCoeff() < 0.5) {
        EXPECT_DOUBLE_EQ(o.half_extents.minCoeff(), 0.1);
      }
    }
  }
}

TEST(LayoutTest, ClearanceOfHandPickedPoints) {
  const Layout open = Make(LayoutType::kOpen);
  EXPECT_DOUBLE_EQ(open.Clearance({0.0, 0.0}), 10.0);
  EXPECT_DOUBLE_EQ(open.Clearance({9.0, 2.0}), 1.0);
  EXPECT_DOUBLE_EQ(open.Clearance({0.0, 10.1}), -0.1);  // in the middle of the north wall

  const Layout corridor = Make(LayoutType::kCorridor);
  EXPECT_DOUBLE_EQ(corridor.Clearance({0.0, 1.5}), 0.5);
  EXPECT_DOUBLE_EQ(corridor.Clearance({11.0, 0.0}), 1.0);

  const Layout bottleneck = Make(LayoutType::kBottleneck);
  EXPECT_DOUBLE_EQ(bottleneck.Clearance({0.0, 0.0}), 0.8);   // half the 1.6 m gap
  EXPECT_DOUBLE_EQ(bottleneck.Clearance({0.0, 3.0}), -0.1);  // inside the dividing wall
  EXPECT_DOUBLE_EQ(bottleneck.Clearance({-3.0, 2.0}), 2.9);  // to the wall face at x = -0.1
  EXPECT_DOUBLE_EQ(bottleneck.Clearance({-3.0, 0.0}), std::hypot(2.9, 0.8));  // to a gap edge

  const Layout intersection = Make(LayoutType::kIntersection);
  EXPECT_DOUBLE_EQ(intersection.Clearance({0.0, 0.0}), std::sqrt(8.0));  // corners at (+-2, +-2)
  EXPECT_DOUBLE_EQ(intersection.Clearance({5.0, 5.0}), -3.0);            // deep in a corner block
  EXPECT_DOUBLE_EQ(intersection.Clearance({8.0, 0.0}), 2.0);  // on the road between blocks

  const Layout doorway = Make(LayoutType::kDoorway);
  EXPECT_DOUBLE_EQ(doorway.Clearance({0.0, 0.0}), 0.6);
  EXPECT_DOUBLE_EQ(doorway.Clearance({0.0, 2.0}), -0.1);
  EXPECT_DOUBLE_EQ(doorway.Clearance({-5.0, 4.0}), 1.0);

  const Layout hallway = Make(LayoutType::kHallway);
  EXPECT_DOUBLE_EQ(hallway.Clearance({0.0, 1.0}), 0.5);

  const Layout roundabout = Make(LayoutType::kRoundabout);
  EXPECT_DOUBLE_EQ(roundabout.Clearance({0.0, 0.0}), -3.0);
  EXPECT_DOUBLE_EQ(roundabout.Clearance({5.0, 0.0}), 2.0);
  EXPECT_DOUBLE_EQ(roundabout.Clearance({9.0, 0.0}), 1.0);

  const Layout crowd = Make(LayoutType::kOpenCrowd);
  EXPECT_DOUBLE_EQ(crowd.Clearance({11.0, 0.0}), 1.0);
}

TEST(LayoutTest, FreeWidthAcrossTellsTheDoorFromTheRoom) {
  const Layout doorway = Make(LayoutType::kDoorway);  // a 1.2 m door in the wall at x = 0
  const Eigen::Vector2d up(0.0, 1.0);
  EXPECT_NEAR(FreeWidthAcross(doorway.obstacles, {0.0, 0.0}, up, 5.0), 1.2, 2e-3);
  EXPECT_NEAR(FreeWidthAcross(doorway.obstacles, {0.05, 0.3}, up, 5.0), 1.2, 2e-3);
  EXPECT_NEAR(FreeWidthAcross(doorway.obstacles, {-3.0, 0.0}, up, 10.0), 10.0, 2e-3);  // room
  EXPECT_DOUBLE_EQ(FreeWidthAcross(doorway.obstacles, {-3.0, 0.0}, up, 2.0), 4.0);     // capped
  EXPECT_DOUBLE_EQ(FreeWidthAcross(doorway.obstacles, {0.0, 2.0}, up, 5.0), 0.0);  // in the wall
  // Across the door's axis the width runs from wall to wall of the arena, capped.
  EXPECT_DOUBLE_EQ(FreeWidthAcross(doorway.obstacles, {0.0, 0.0}, {1.0, 0.0}, 3.0), 6.0);

  const Layout hallway = Make(LayoutType::kHallway);
  EXPECT_NEAR(FreeWidthAcross(hallway.obstacles, {2.0, 1.0}, up, 5.0), 3.0, 2e-3);
  const Eigen::Vector2d diagonal = Eigen::Vector2d(1.0, 1.0).normalized();
  EXPECT_NEAR(FreeWidthAcross(hallway.obstacles, {2.0, 0.0}, diagonal, 5.0), 3.0 * std::sqrt(2.0),
              3e-3);
  EXPECT_DOUBLE_EQ(FreeWidthAcross({}, {0.0, 0.0}, up, 1.5), 3.0);  // nothing to hit
}

TEST(LayoutTest, PassageWidthIsTheNarrowestChord) {
  const Layout doorway = Make(LayoutType::kDoorway);
  // Anywhere in the door, whatever the line two robots meet along (a tilted chord through the
  // 0.2 m thick wall's edge can miss it).
  EXPECT_NEAR(PassageWidth(doorway.obstacles, {0.0, 0.0}, 5.0), 1.2, 2e-3);
  EXPECT_NEAR(PassageWidth(doorway.obstacles, {-0.08, 0.5}, 5.0), 1.2, 2e-3);
  EXPECT_DOUBLE_EQ(PassageWidth(doorway.obstacles, {-5.0, 0.0}, 2.0), 4.0);  // mid-room, capped
  EXPECT_DOUBLE_EQ(PassageWidth(doorway.obstacles, {0.0, 3.0}, 2.0), 0.0);   // in the wall
  const Layout hallway = Make(LayoutType::kHallway);
  EXPECT_NEAR(PassageWidth(hallway.obstacles, {2.0, 0.7}, 5.0), 3.0, 2e-3);
  const Layout corridor = Make(LayoutType::kCorridor);
  EXPECT_NEAR(PassageWidth(corridor.obstacles, {0.0, 0.0}, 5.0), 4.0, 2e-3);
}

TEST(LayoutTest, IsFreeNeedsTheWholeDiscInsideTheArenaAndClearOfWalls) {
  const Layout bottleneck = Make(LayoutType::kBottleneck);
  EXPECT_TRUE(bottleneck.IsFree({0.0, 0.0}, 0.7));    // fits through the 1.6 m gap
  EXPECT_FALSE(bottleneck.IsFree({0.0, 0.0}, 0.9));   // does not
  EXPECT_FALSE(bottleneck.IsFree({0.0, 3.0}, 0.0));   // inside the wall
  EXPECT_TRUE(bottleneck.IsFree({-9.5, 5.5}, 0.49));  // corner of the room, just fits
  EXPECT_FALSE(bottleneck.IsFree({-9.5, 5.5}, 0.51));

  const Layout open = Make(LayoutType::kOpen);
  // Beyond the wall the clearance is positive again, but the point is outside the arena.
  EXPECT_GT(open.Clearance({11.0, 0.0}), 0.0);
  EXPECT_FALSE(open.IsFree({11.0, 0.0}, 0.1));
  EXPECT_FALSE(open.IsFree({std::nan(""), 0.0}, 0.1));

  const Layout roundabout = Make(LayoutType::kRoundabout);
  EXPECT_TRUE(roundabout.IsFree({4.0, 0.0}, 0.9));
  EXPECT_FALSE(roundabout.IsFree({4.0, 0.0}, 1.1));
}

TEST(LayoutTest, OverridesChangeTheGeometry) {
  LayoutSpec spec;
  spec.type = LayoutType::kBottleneck;
  spec.passage_width = 2.0;
  spec.size = Eigen::Vector2d(30.0, 0.0);  // y keeps its default
  Layout layout = MakeLayout(spec);
  EXPECT_EQ(layout.spec.size, Eigen::Vector2d(30.0, 12.0));
  EXPECT_DOUBLE_EQ(layout.Clearance({0.0, 0.0}), 1.0);
  EXPECT_DOUBLE_EQ(layout.Clearance({-14.0, 0.0}), 1.0);

  spec = LayoutSpec{};
  spec.type = LayoutType::kCorridor;
  spec.passage_width = 3.0;
  layout = MakeLayout(spec);
  EXPECT_EQ(layout.spec.size, Eigen::Vector2d(24.0, 3.0));
  EXPECT_DOUBLE_EQ(layout.Clearance({0.0, 0.0}), 1.5);

  spec = LayoutSpec{};
  spec.type = LayoutType::kRoundabout;
  spec.island_radius = 4.0;
  layout = MakeLayout(spec);
  EXPECT_DOUBLE_EQ(layout.Clearance({5.0, 0.0}), 1.0);

  spec = LayoutSpec{};
  spec.type = LayoutType::kIntersection;
  spec.passage_width = 6.0;
  layout = MakeLayout(spec);
  EXPECT_DOUBLE_EQ(layout.Clearance({0.0, 0.0}), std::sqrt(18.0));
}

TEST(LayoutTest, ImpossibleSpecsNameTheField) {
  const auto message = [](LayoutSpec spec) {
    try {
      MakeLayout(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  LayoutSpec spec;
  spec.type = LayoutType::kBottleneck;
  spec.passage_width = 13.0;  // wider than the 12 m room
  EXPECT_EQ(message(spec).rfind("passage_width: ", 0), 0u) << message(spec);
  spec = LayoutSpec{};
  spec.passage_width = 2.0;  // the open layout has no passage
  EXPECT_EQ(message(spec).rfind("passage_width: ", 0), 0u) << message(spec);
  spec = LayoutSpec{};
  spec.type = LayoutType::kRoundabout;
  spec.island_radius = 9.5;
  EXPECT_EQ(message(spec).rfind("island_radius: ", 0), 0u) << message(spec);
  spec = LayoutSpec{};
  spec.size = Eigen::Vector2d(-1.0, 5.0);
  EXPECT_EQ(message(spec).rfind("size: ", 0), 0u) << message(spec);
  spec = LayoutSpec{};
  spec.type = LayoutType::kHallway;
  spec.size = Eigen::Vector2d(20.0, 3.0);
  spec.passage_width = 2.0;  // contradicts size[1]
  EXPECT_EQ(message(spec).rfind("passage_width: ", 0), 0u) << message(spec);
}

}  // namespace
}  // namespace sage
