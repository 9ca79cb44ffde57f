#include "harness/recording/overlay_geoms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/recording/recording_test_util.h"

namespace sage {
namespace {

// An empty abstract scene with room for `maxgeom` geoms.
class Scene {
 public:
  explicit Scene(int maxgeom) : model_(testing_util::LoadFixture()) {
    mjv_defaultScene(&scene_);
    mjv_makeScene(model_.get(), &scene_, maxgeom);
  }
  ~Scene() { mjv_freeScene(&scene_); }
  mjvScene* get() { return &scene_; }
  const mjvGeom& geom(int i) const { return scene_.geoms[i]; }
  int ngeom() const { return scene_.ngeom; }

 private:
  testing_util::ModelPtr model_;
  mjvScene scene_;
};

OverlaySwitches Only(bool OverlaySwitches::*layer) {
  OverlaySwitches none{false, false, false, false, false, false, false,
                       false, false, false, false, false, false};
  none.*layer = true;
  return none;
}

void ExpectRgba(const mjvGeom& geom, const Rgba& rgba) {
  for (int k = 0; k < 4; ++k) EXPECT_FLOAT_EQ(geom.rgba[k], rgba[k]) << "channel " << k;
}

TEST(OverlayGeoms, ExecutedPlanIsOneCapsulePerStepAndSkipsRepeatedPoints) {
  Scene scene(100);
  OverlayFrame frame;
  frame.executed_plans.push_back({{{0, 0}, {1, 0}, {1, 1}, {1, 1}}, std::nullopt});
  const OverlayStyle style;
  const OverlayGeomCount count =
      AppendOverlayGeoms(frame, Only(&OverlaySwitches::executed_plans), style, scene.get());
  ASSERT_EQ(count.added, 2);
  EXPECT_EQ(count.dropped, 0);
  ASSERT_EQ(scene.ngeom(), 2);
  const mjvGeom& first = scene.geom(0);
  EXPECT_EQ(first.type, mjGEOM_CAPSULE);
  EXPECT_EQ(first.category, mjCAT_DECOR);
  EXPECT_NEAR(first.pos[0], 0.5, 1e-6);
  EXPECT_NEAR(first.pos[1], 0.0, 1e-6);
  EXPECT_GT(first.pos[2], 0.0);  // above the floor
  EXPECT_NEAR(first.size[0], style.executed_width, 1e-6);
  EXPECT_NEAR(first.size[2], 0.5, 1e-6);  // half length
  ExpectRgba(first, style.executed_rgba);
  EXPECT_NEAR(scene.geom(1).pos[0], 1.0, 1e-6);
  EXPECT_NEAR(scene.geom(1).pos[1], 0.5, 1e-6);
}

TEST(OverlayGeoms, DenseTrailIsMergedIntoStepsOfAtLeastMinSegment) {
  Scene scene(1000);
  Polyline trail;
  for (int i = 0; i <= 100; ++i) trail.points.emplace_back(0.01 * i, 0.0);  // 1 m in 1 cm steps
  OverlayFrame frame;
  frame.robot_trails.push_back(trail);
  OverlayStyle style;
  style.trail_min_segment = 0.045;  // below the 5 cm that five 1 cm steps add up to
  const OverlayGeomCount count =
      AppendOverlayGeoms(frame, Only(&OverlaySwitches::robot_trails), style, scene.get());
  EXPECT_EQ(count.added, 20);
  double covered = 0.0;
  for (int i = 0; i < scene.ngeom(); ++i) {
    EXPECT_EQ(scene.geom(i).type, mjGEOM_LINE);
    EXPECT_NEAR(scene.geom(i).pos[0], 0.05 * i, 1e-5);  // a line starts at its first point
    covered += scene.geom(i).size[2];                   // and is that long
  }
  EXPECT_NEAR(covered, 1.0, 1e-5);
}

TEST(OverlayGeoms, EllipseOutlineBarsOverlapToHideTheirJoints) {
  Scene scene(100);
  OverlayFrame frame;
  frame.ellipses.push_back({{0, 0}, 0.0, 2.0, 1.0, Role::kPha});
  OverlayStyle style;
  style.ellipse_steps = 1;  // one strip, then two outline bars: (0,-1)-(2,0) and (2,0)-(0,1)
  AppendOverlayGeoms(frame, Only(&OverlaySwitches::ellipses), style, scene.get());
  ASSERT_EQ(scene.ngeom(), 3);
  const mjvGeom& bar = scene.geom(1);
  EXPECT_EQ(bar.type, mjGEOM_BOX);
  EXPECT_NEAR(bar.pos[0], 1.0, 1e-6);
  EXPECT_NEAR(bar.pos[1], -0.5, 1e-6);
  EXPECT_NEAR(bar.size[0], 0.5 * std::sqrt(5.0) + style.ellipse_edge_width, 1e-6);
  EXPECT_NEAR(bar.size[1], style.ellipse_edge_width, 1e-6);
}

TEST(OverlayGeoms, NonFinitePointsAreSkipped) {
  Scene scene(100);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  OverlayFrame frame;
  frame.guided_plans.push_back({{{0, 0}, {nan, 0}, {2, 0}}, std::nullopt});
  frame.goals = {{nan, 1.0}};
  frame.ellipses.push_back({{0, 0}, nan, 2.0, 1.0, Role::kPha});
  OverlaySwitches all;
  const OverlayGeomCount count = AppendOverlayGeoms(frame, all, OverlayStyle{}, scene.get());
  ASSERT_EQ(count.added, 1);
  EXPECT_NEAR(scene.geom(0).pos[0], 1.0, 1e-6);
  EXPECT_NEAR(scene.geom(0).size[2], 1.0, 1e-6);
}

TEST(OverlayGeoms, GuidedIsGreenAndUnguidedRedUnlessAColourIsGiven) {
  Scene scene(100);
  OverlayFrame frame;
  frame.guided_plans.push_back({{{0, 0}, {1, 0}}, std::nullopt});
  frame.unguided_plans.push_back({{{0, 1}, {1, 1}}, std::nullopt});
  const Rgba own = {0.1f, 0.2f, 0.3f, 1.0f};
  frame.unguided_plans.push_back({{{0, 2}, {1, 2}}, own});
  const OverlayStyle style;
  AppendOverlayGeoms(frame, OverlaySwitches{}, style, scene.get());
  ASSERT_EQ(scene.ngeom(), 3);
  ExpectRgba(scene.geom(0), style.guided_rgba);
  ExpectRgba(scene.geom(1), style.unguided_rgba);
  ExpectRgba(scene.geom(2), own);
  EXPECT_GT(style.guided_rgba[1], style.guided_rgba[0]);      // green
  EXPECT_GT(style.unguided_rgba[0], style.unguided_rgba[1]);  // red
}

// The strips of a forward half-ellipse lie in front of the entity, inside the lateral extent,
// and their area is that of the half ellipse, pi * lon * lat / 2.
TEST(OverlayGeoms, SocialEllipseFillsTheForwardHalfOnly) {
  for (const double heading : {0.0, M_PI / 2}) {
    Scene scene(200);
    OverlayFrame frame;
    const Eigen::Vector2d center(1.0, 2.0);
    frame.ellipses.push_back({center, heading, 2.6, 1.2, Role::kHnaa});
    OverlayStyle style;
    style.ellipse_steps = 8;
    const OverlayGeomCount count =
        AppendOverlayGeoms(frame, Only(&OverlaySwitches::ellipses), style, scene.get());
    const int strips = 2 * style.ellipse_steps - 1;
    ASSERT_EQ(count.added, strips + 2 * style.ellipse_steps);
    const Eigen::Vector2d forward(std::cos(heading), std::sin(heading));
    const Eigen::Vector2d left(-forward.y(), forward.x());
    double area = 0.0;
    for (int i = 0; i < strips; ++i) {
      const mjvGeom& strip = scene.geom(i);
      ASSERT_EQ(strip.type, mjGEOM_BOX);
      const Eigen::Vector2d offset = Eigen::Vector2d(strip.pos[0], strip.pos[1]) - center;
      const double lon = offset.dot(forward), lat = offset.dot(left);
      EXPECT_NEAR(lon - strip.size[0], 0.0, 1e-5) << "strip " << i << " starts at the entity";
      EXPECT_LE(lon + strip.size[0], 2.6 + 1e-5);
      EXPECT_LE(std::abs(lat) + strip.size[1], 1.2 + 1e-5);
      // The box's first axis is the heading.
      EXPECT_NEAR(strip.mat[0], forward.x(), 1e-6);
      EXPECT_NEAR(strip.mat[3], forward.y(), 1e-6);
      const auto& role = TraitsOf(Role::kHnaa).rgba;
      ExpectRgba(strip, {role[0], role[1], role[2], style.ellipse_alpha});
      area += 4.0 * strip.size[0] * strip.size[1];
    }
    EXPECT_NEAR(area, M_PI * 2.6 * 1.2 / 2, 0.02 * M_PI * 2.6 * 1.2 / 2) << heading;
  }
}

TEST(OverlayGeoms, FullSceneKeepsTheMostImportantLayersAndCountsTheRest) {
  Scene scene(5);
  OverlayFrame frame;
  for (int i = 0; i < 10; ++i) frame.sampled_plans.push_back({{{0, 0.1 * i}, {1, 0}}, {}});
  frame.goals = {{4, 4}};
  frame.highlights = {{Highlight::Kind::kContact, {1, 1}, 0.0},
                      {Highlight::Kind::kMarginBreach, {2, 1}, 0.0},
                      {Highlight::Kind::kIntrusion, {3, 1}, 0.7}};
  const OverlayStyle style;
  const OverlayGeomCount count = AppendOverlayGeoms(frame, OverlaySwitches{}, style, scene.get());
  // 3 highlights + goal (disc and a cross of two bars) + 10 sampled lines = 16 wanted.
  EXPECT_EQ(count.added, 5);
  EXPECT_EQ(count.dropped, 11);
  EXPECT_EQ(scene.ngeom(), 5);
  ExpectRgba(scene.geom(0), style.contact_rgba);
  EXPECT_NEAR(scene.geom(0).size[0], style.contact_radius, 1e-6);
  ExpectRgba(scene.geom(1), style.breach_rgba);
  EXPECT_NEAR(scene.geom(1).size[0], style.breach_radius, 1e-6);
  ExpectRgba(scene.geom(2), style.intrusion_rgba);
  EXPECT_NEAR(scene.geom(2).size[0], 0.7, 1e-6);  // its own radius
  ExpectRgba(scene.geom(3), style.goal_rgba);
  EXPECT_NEAR(scene.geom(3).pos[0], 4.0, 1e-6);
}

TEST(OverlayGeoms, SampledPlansAreLinesAndSwitchesTurnLayersOff) {
  Scene scene(100);
  OverlayFrame frame;
  frame.sampled_plans.push_back({{{0, 0}, {1, 0}, {2, 0}}, {}});
  frame.entity_trails.push_back({{{0, 1}, {1, 1}}, {}});
  OverlaySwitches switches;
  switches.entity_trails = false;
  const OverlayGeomCount count = AppendOverlayGeoms(frame, switches, OverlayStyle{}, scene.get());
  ASSERT_EQ(count.added, 2);
  EXPECT_EQ(scene.geom(0).type, mjGEOM_LINE);
  EXPECT_EQ(scene.geom(1).type, mjGEOM_LINE);
}

}  // namespace
}  // namespace sage
