// The recorder on a scene built by mjcf/scene_builder from an example scenario: the overview
// fits the layout and shows every robot and entity in its colour where it stands.
#include <gtest/gtest.h>

#include <cmath>

#include "harness/recording/camera.h"
#include "harness/recording/offscreen_renderer.h"
#include "mjcf/scene_builder.h"
#include "mjcf/scene_names.h"
#include "tests/recording/recording_test_util.h"
#include "world/layout.h"
#include "world/scenario.h"

namespace sage {
namespace {

using testing_util::ColourCosine;
using testing_util::MeanColour;
using testing_util::ProjectTopDown;
using testing_util::Rgb;

constexpr int kWidth = 1280;
constexpr int kHeight = 720;

class BuiltSceneTest : public ::testing::Test {
 protected:
  BuiltSceneTest()
      : scenario_(LoadScenario(std::string(SAGE_SOURCE_DIR) + "/scenarios/crossing.json")),
        model_(testing_util::LoadModelFromText(BuildSceneMjcf(scenario_), "crossing")),
        data_(testing_util::MakeForwardData(model_.get())) {}

  mjvCamera Overview() const {
    return OverviewCamera(ArenaBoundsFromWalls(model_.get()), 0.5, model_->vis.global.fovy,
                          static_cast<double>(kWidth) / kHeight);
  }

  Scenario scenario_;
  testing_util::ModelPtr model_;
  testing_util::DataPtr data_;
};

TEST_F(BuiltSceneTest, WallBoundsEncloseTheWalkableArenaAndAllCornersAreInView) {
  const Layout layout = MakeLayout(scenario_.layout);
  const ArenaBounds bounds = ArenaBoundsFromWalls(model_.get());
  EXPECT_LE(bounds.min.x(), layout.min_corner.x());
  EXPECT_LE(bounds.min.y(), layout.min_corner.y());
  EXPECT_GE(bounds.max.x(), layout.max_corner.x());
  EXPECT_GE(bounds.max.y(), layout.max_corner.y());
  EXPECT_GT(bounds.top, 0.0);
  const mjvCamera camera = Overview();
  for (const double x : {bounds.min.x(), bounds.max.x()}) {
    for (const double y : {bounds.min.y(), bounds.max.y()}) {
      const Eigen::Vector2d pixel = ProjectTopDown(camera, model_->vis.global.fovy, kWidth, kHeight,
                                                   Eigen::Vector3d(x, y, bounds.top));
      EXPECT_GT(pixel.x(), 0.0);
      EXPECT_LT(pixel.x(), kWidth);
      EXPECT_GT(pixel.y(), 0.0);
      EXPECT_LT(pixel.y(), kHeight);
    }
  }
}

TEST_F(BuiltSceneTest, OverviewShowsRobotsAndEntitiesInTheirColoursWhereTheyStand) {
  EglContext gl;
  RenderSettings settings;
  settings.width = kWidth;
  settings.height = kHeight;
  settings.shadows = false;
  settings.multisamples = 0;
  OffscreenRenderer renderer(gl, model_.get(), settings);
  OverlaySwitches no_text;
  no_text.text = false;
  const mjvCamera camera = Overview();
  renderer.Render(data_.get(), camera, OverlayFrame{}, no_text, OverlayStyle{});
  std::vector<unsigned char> rgb;
  renderer.ReadPixels(&rgb);
  EXPECT_GT(testing_util::PixelVariance(rgb), 100.0);
  const auto colour_at = [&](const Eigen::Vector3d& point) {
    const Eigen::Vector2d pixel =
        ProjectTopDown(camera, model_->vis.global.fovy, kWidth, kHeight, point);
    return MeanColour(rgb, kWidth, kHeight, pixel.x(), pixel.y(), 1);
  };

  for (size_t i = 0; i < scenario_.robots.size(); ++i) {
    const int chassis =
        mj_name2id(model_.get(), mjOBJ_GEOM, RobotChassisGeomName(static_cast<int>(i)).c_str());
    ASSERT_GE(chassis, 0);
    const mjtNum* centre = data_->geom_xpos + 3 * chassis;
    const double top = centre[2] + model_->geom_size[3 * chassis + 2];
    // 0.22 m ahead of the centre: on the chassis, clear of the marker disc on its top.
    const double yaw = scenario_.robots[i].yaw;
    const Eigen::Vector3d probe(centre[0] + 0.22 * std::cos(yaw), centre[1] + 0.22 * std::sin(yaw),
                                top);
    EXPECT_NEAR(centre[0], scenario_.robots[i].start.x(), 1e-6);
    EXPECT_NEAR(centre[1], scenario_.robots[i].start.y(), 1e-6);
    const Eigen::Vector3d colour = colour_at(probe);
    EXPECT_GT(ColourCosine(colour, Rgb(TraitsOf(Role::kRobot).rgba)), 0.98)
        << "robot " << i << " looks " << colour.transpose();
  }
  for (size_t k = 0; k < scenario_.entities.size(); ++k) {
    const EntitySpec& entity = scenario_.entities[k];
    const EntityPose pose = EntityInitialPose(entity);
    const Eigen::Vector3d colour =
        colour_at({pose.position.x(), pose.position.y(), EntityHeight(entity.role)});
    EXPECT_GT(ColourCosine(colour, Rgb(TraitsOf(entity.role).rgba)), 0.98)
        << entity.name << " looks " << colour.transpose();
  }
}

}  // namespace
}  // namespace sage
