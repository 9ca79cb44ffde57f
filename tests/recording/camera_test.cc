#include "harness/recording/camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "harness/recording/recording_error.h"
#include "tests/recording/recording_test_util.h"

namespace sage {
namespace {

using testing_util::LoadFixture;
using testing_util::LoadModelFromText;
using testing_util::ProjectTopDown;

TEST(ArenaBounds, AreTheOuterFacesOfTheFixtureWalls) {
  const auto model = LoadFixture();
  const ArenaBounds bounds = ArenaBoundsFromWalls(model.get());
  // wall0/1: y = +-4.05, half thickness 0.05, half length 6.1; wall2/3: x = +-6.05.
  EXPECT_NEAR(bounds.min.x(), -6.1, 1e-9);
  EXPECT_NEAR(bounds.max.x(), 6.1, 1e-9);
  EXPECT_NEAR(bounds.min.y(), -4.1, 1e-9);
  EXPECT_NEAR(bounds.max.y(), 4.1, 1e-9);
  EXPECT_NEAR(bounds.top, 1.0, 1e-9);
}

TEST(ArenaBounds, RotatedBoxAndCylinderWallsCountByTheirExtent) {
  // A 2 x 0.2 box turned by 90 degrees spans y in [-1, 1] and x in [2.9, 3.1]; the cylinder
  // of radius 0.5 at (-2, 0) reaches x = -2.5 and is 1.6 m tall. "robot" geoms are ignored.
  const auto model = LoadModelFromText(R"(
<mujoco><worldbody>
  <geom name="wall_a" type="box" pos="3 0 0.4" size="1 0.1 0.4" euler="0 0 90"/>
  <geom name="wall_island" type="cylinder" pos="-2 0 0.8" size="0.5 0.8"/>
  <geom name="robot_marker" type="sphere" pos="10 10 0" size="0.2"/>
</worldbody></mujoco>)",
                                       "rotated_walls");
  const ArenaBounds bounds = ArenaBoundsFromWalls(model.get());
  EXPECT_NEAR(bounds.min.x(), -2.5, 1e-9);
  EXPECT_NEAR(bounds.max.x(), 3.1, 1e-9);
  EXPECT_NEAR(bounds.min.y(), -1.0, 1e-9);
  EXPECT_NEAR(bounds.max.y(), 1.0, 1e-9);
  EXPECT_NEAR(bounds.top, 1.6, 1e-9);
}

TEST(ArenaBounds, ModelWithoutWallsIsAClearError) {
  const auto model = LoadModelFromText(
      "<mujoco><worldbody><geom name=\"floor\" type=\"plane\" size=\"5 5 0.1\"/></worldbody>"
      "</mujoco>",
      "no_walls");
  try {
    ArenaBoundsFromWalls(model.get());
    FAIL() << "no error";
  } catch (const RecordingError& error) {
    EXPECT_NE(std::string(error.what()).find("no world geom named \"wall*\""), std::string::npos)
        << error.what();
  }
}

TEST(OverviewCamera, SeesAllFourArenaCornersAndFillsTheFrame) {
  const auto model = LoadFixture();
  const ArenaBounds bounds = ArenaBoundsFromWalls(model.get());
  for (const auto& [width, height] : {std::pair{640, 480}, {1280, 720}, {480, 640}}) {
    const double fovy = model->vis.global.fovy;
    const mjvCamera camera = OverviewCamera(bounds, 0.5, fovy, static_cast<double>(width) / height);
    EXPECT_EQ(camera.type, mjCAMERA_FREE);
    EXPECT_DOUBLE_EQ(camera.elevation, -90.0);
    double min_u = width, max_u = 0, min_v = height, max_v = 0;
    for (const double x : {bounds.min.x(), bounds.max.x()}) {
      for (const double y : {bounds.min.y(), bounds.max.y()}) {
        for (const double z : {0.0, bounds.top}) {  // floor corners and wall-top corners
          const Eigen::Vector2d pixel =
              ProjectTopDown(camera, fovy, width, height, Eigen::Vector3d(x, y, z));
          EXPECT_GT(pixel.x(), 0.0) << width << "x" << height << " corner " << x << "," << y;
          EXPECT_LT(pixel.x(), width);
          EXPECT_GT(pixel.y(), 0.0);
          EXPECT_LT(pixel.y(), height);
          min_u = std::min(min_u, pixel.x()), max_u = std::max(max_u, pixel.x());
          min_v = std::min(min_v, pixel.y()), max_v = std::max(max_v, pixel.y());
        }
      }
    }
    // Fitted, not merely far away: the tighter direction spans most of the frame.
    EXPECT_GT(std::max((max_u - min_u) / width, (max_v - min_v) / height), 0.8)
        << width << "x" << height;
    // +x to the right and +y up in the image.
    const Eigen::Vector2d right = ProjectTopDown(camera, fovy, width, height, {1, 0, 0});
    const Eigen::Vector2d up = ProjectTopDown(camera, fovy, width, height, {0, 1, 0});
    const Eigen::Vector2d origin = ProjectTopDown(camera, fovy, width, height, {0, 0, 0});
    EXPECT_GT(right.x(), origin.x());
    EXPECT_LT(up.y(), origin.y());
  }
}

TEST(FollowCamera, LooksAtTheRobotAlongItsHeading) {
  const auto model = LoadFixture();
  const auto data = testing_util::MakeForwardData(model.get());
  CameraSpec spec;
  spec.mode = CameraSpec::Mode::kFollowRobot;
  spec.robot_index = 1;  // at (2.5, -2), yaw 90 degrees
  const int body = FollowedBodyId(model.get(), spec);
  EXPECT_EQ(body, mj_name2id(model.get(), mjOBJ_BODY, "robot1"));
  const mjvCamera camera = FollowCamera(model.get(), data.get(), body, spec);
  EXPECT_NEAR(camera.lookat[0], 2.5, 1e-9);
  EXPECT_NEAR(camera.lookat[1], -2.0, 1e-9);
  EXPECT_NEAR(camera.azimuth, 90.0, 1e-6);
  EXPECT_DOUBLE_EQ(camera.distance, spec.follow_distance);
  EXPECT_DOUBLE_EQ(camera.elevation, spec.follow_elevation_deg);

  spec.robot_body = "robot2";  // yaw 180 degrees
  const mjvCamera other =
      FollowCamera(model.get(), data.get(), FollowedBodyId(model.get(), spec), spec);
  EXPECT_NEAR(std::abs(other.azimuth), 180.0, 1e-6);
}

TEST(FollowCamera, UnknownRobotIsAClearError) {
  const auto model = LoadFixture();
  CameraSpec spec;
  spec.mode = CameraSpec::Mode::kFollowRobot;
  spec.robot_index = 7;
  try {
    FollowedBodyId(model.get(), spec);
    FAIL() << "no error";
  } catch (const RecordingError& error) {
    EXPECT_STREQ(error.what(), "recording: follow camera: the model has no body \"robot7\"");
  }
}

}  // namespace
}  // namespace sage
