#include "harness/recording/offscreen_renderer.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "harness/recording/camera.h"
#include "harness/recording/recording_error.h"
#include "tests/recording/recording_test_util.h"

namespace sage {
namespace {

using testing_util::ColourCosine;
using testing_util::MeanColour;
using testing_util::ProjectTopDown;
using testing_util::Rgb;

constexpr int kWidth = 640;
constexpr int kHeight = 480;

class OffscreenRendererTest : public ::testing::Test {
 protected:
  OffscreenRendererTest()
      : model_(testing_util::LoadFixture()), data_(testing_util::MakeForwardData(model_.get())) {}

  RenderSettings Fast() const {
    RenderSettings settings;
    settings.width = kWidth;
    settings.height = kHeight;
    settings.shadows = false;
    settings.multisamples = 0;
    return settings;
  }

  mjvCamera Overview() const {
    return OverviewCamera(ArenaBoundsFromWalls(model_.get()), 0.5, model_->vis.global.fovy,
                          static_cast<double>(kWidth) / kHeight);
  }

  Eigen::Vector2d Pixel(const Eigen::Vector3d& point) const {
    return ProjectTopDown(Overview(), model_->vis.global.fovy, kWidth, kHeight, point);
  }

  Eigen::Vector3d ColourAt(const std::vector<unsigned char>& rgb,
                           const Eigen::Vector3d& point) const {
    const Eigen::Vector2d pixel = Pixel(point);
    return MeanColour(rgb, kWidth, kHeight, pixel.x(), pixel.y());
  }

  std::vector<unsigned char> Draw(OffscreenRenderer& renderer, const OverlayFrame& frame,
                                  const OverlaySwitches& switches = {}) {
    renderer.Render(data_.get(), Overview(), frame, switches, OverlayStyle{});
    std::vector<unsigned char> rgb;
    renderer.ReadPixels(&rgb);
    return rgb;
  }

  EglContext gl_;
  testing_util::ModelPtr model_;
  testing_util::DataPtr data_;
};

// With the model's full quality (shadows, 4x multisampling): the frame has content, and the
// robots' chassis colour is where the pinhole model puts them; the floor is not that colour.
TEST_F(OffscreenRendererTest, RobotsAppearWhereTheOverviewProjectsThem) {
  RenderSettings settings;
  settings.width = kWidth;
  settings.height = kHeight;
  settings.shadows = RenderSettings::kModelValue;
  settings.multisamples = RenderSettings::kModelValue;
  settings.shadow_size = RenderSettings::kModelValue;
  settings.reflections = RenderSettings::kModelValue;
  OffscreenRenderer renderer(gl_, model_.get(), settings);
  EXPECT_TRUE(renderer.shadows());
  const std::vector<unsigned char> rgb = Draw(renderer, OverlayFrame{});
  ASSERT_EQ(rgb.size(), 3u * kWidth * kHeight);
  EXPECT_GT(testing_util::PixelVariance(rgb), 100.0);

  const Eigen::Vector3d robot = Rgb({0.15f, 0.45f, 0.95f, 1.0f});  // the fixture's material
  // Chassis tops (z = 0.23) of robot0 at (-3, 1), robot1 at (2.5, -2) and robot2 at (4, 2.5).
  for (const Eigen::Vector3d& top : {Eigen::Vector3d(-3, 1, 0.23), Eigen::Vector3d(2.5, -2, 0.23),
                                     Eigen::Vector3d(4, 2.5, 0.23)}) {
    const Eigen::Vector3d colour = ColourAt(rgb, top);
    EXPECT_GT(ColourCosine(colour, robot), 0.98)
        << "robot at " << top.transpose() << " looks " << colour.transpose();
  }
  const Eigen::Vector3d floor = ColourAt(rgb, {-1, -2, 0});
  EXPECT_LT(ColourCosine(floor, robot), 0.92) << floor.transpose();
  // The view is top-down: the pixel of (-3, 1) is left of and above that of (2.5, -2).
  EXPECT_LT(Pixel({-3, 1, 0}).x(), Pixel({2.5, -2, 0}).x());
  EXPECT_LT(Pixel({-3, 1, 0}).y(), Pixel({2.5, -2, 0}).y());
}

// The fixture asks for 4 samples and a 2048 shadow map.
TEST_F(OffscreenRendererTest, QualitySettingsResolveAgainstTheModelAndTheRenderer) {
  RenderSettings settings = Fast();
  settings.shadows = RenderSettings::kModelValue;
  settings.multisamples = RenderSettings::kModelValue;
  settings.shadow_size = RenderSettings::kModelValue;
  settings.reflections = RenderSettings::kModelValue;
  {
    OffscreenRenderer renderer(gl_, model_.get(), settings);
    EXPECT_TRUE(renderer.shadows());
    EXPECT_EQ(renderer.multisamples(), 4);
    EXPECT_EQ(renderer.shadow_size(), 2048);
    EXPECT_TRUE(renderer.reflections());
  }
  settings.multisamples = 0;  // drivers may round other counts up (Mesa makes 2 into 4)
  settings.shadow_size = 512;
  settings.reflections = 0;
  settings.shadows = 0;
  {
    OffscreenRenderer renderer(gl_, model_.get(), settings);
    EXPECT_FALSE(renderer.shadows());
    EXPECT_EQ(renderer.multisamples(), 0);
    EXPECT_EQ(renderer.shadow_size(), 512);
    EXPECT_FALSE(renderer.reflections());
  }
  settings.multisamples = RenderSettings::kAuto;
  settings.shadow_size = RenderSettings::kAuto;
  settings.reflections = RenderSettings::kAuto;
  settings.shadows = RenderSettings::kAuto;
  {
    OffscreenRenderer renderer(gl_, model_.get(), settings);
    EXPECT_EQ(renderer.shadows(), !gl_.IsSoftware());
    EXPECT_EQ(renderer.multisamples(), gl_.IsSoftware() ? 0 : 4);
    EXPECT_EQ(renderer.shadow_size(), gl_.IsSoftware() ? 1024 : 2048);
    EXPECT_EQ(renderer.reflections(), !gl_.IsSoftware());
  }
  settings.multisamples = -5;
  EXPECT_THROW(OffscreenRenderer(gl_, model_.get(), settings), RecordingError);
  settings.multisamples = 0;
  settings.reflections = -3;
  EXPECT_THROW(OffscreenRenderer(gl_, model_.get(), settings), RecordingError);
  settings.reflections = 0;
  settings.shadows = -4;
  EXPECT_THROW(OffscreenRenderer(gl_, model_.get(), settings), RecordingError);
}

TEST_F(OffscreenRendererTest, SceneCameraIsTheOneOfTheTestsPinholeModel) {
  OffscreenRenderer renderer(gl_, model_.get(), Fast());
  Draw(renderer, OverlayFrame{});
  const mjvCamera camera = Overview();
  // The two eyes sit ipd/2 either side; a mono render uses their average.
  const mjvGLCamera gl_camera =
      mjv_averageCamera(&renderer.scene().camera[0], &renderer.scene().camera[1]);
  EXPECT_NEAR(gl_camera.pos[0], camera.lookat[0], 1e-4);
  EXPECT_NEAR(gl_camera.pos[1], camera.lookat[1], 1e-4);
  EXPECT_NEAR(gl_camera.pos[2], camera.lookat[2] + camera.distance, 1e-4);
  EXPECT_NEAR(gl_camera.forward[2], -1.0, 1e-6);
  EXPECT_NEAR(gl_camera.up[1], 1.0, 1e-6);  // image up = +y
  // Vertical field of view: top / near = tan(fovy / 2).
  EXPECT_NEAR(gl_camera.frustum_top / gl_camera.frustum_near,
              std::tan(0.5 * model_->vis.global.fovy * M_PI / 180.0), 1e-5);
}

TEST_F(OffscreenRendererTest, FollowCameraKeepsTheRobotInTheMiddle) {
  OffscreenRenderer renderer(gl_, model_.get(), Fast());
  CameraSpec spec;
  spec.mode = CameraSpec::Mode::kFollowRobot;
  spec.robot_index = 2;
  const mjvCamera camera =
      FollowCamera(model_.get(), data_.get(), FollowedBodyId(model_.get(), spec), spec);
  OverlaySwitches no_text;
  no_text.text = false;
  renderer.Render(data_.get(), camera, OverlayFrame{}, no_text, OverlayStyle{});
  std::vector<unsigned char> rgb;
  renderer.ReadPixels(&rgb);
  const Eigen::Vector3d centre = MeanColour(rgb, kWidth, kHeight, kWidth / 2.0, kHeight / 2.0);
  EXPECT_GT(ColourCosine(centre, Rgb({0.15f, 0.45f, 0.95f, 1.0f})), 0.98) << centre.transpose();
}

TEST_F(OffscreenRendererTest, GuidedPlansAreGreenAndUnguidedRed) {
  OffscreenRenderer renderer(gl_, model_.get(), Fast());
  OverlayFrame frame;
  frame.guided_plans.push_back({{{-5.0, -0.5}, {-2.0, -0.5}}, std::nullopt});
  frame.unguided_plans.push_back({{{-5.0, -1.5}, {-2.0, -1.5}}, std::nullopt});
  const std::vector<unsigned char> without = Draw(renderer, OverlayFrame{});
  const std::vector<unsigned char> with = Draw(renderer, frame);
  const Eigen::Vector3d floor = ColourAt(without, {-3.5, -0.5, 0});
  const Eigen::Vector3d guided = ColourAt(with, {-3.5, -0.5, 0.045});
  const Eigen::Vector3d unguided = ColourAt(with, {-3.5, -1.5, 0.045});
  EXPECT_LT((floor - Eigen::Vector3d::Constant(floor.mean())).norm(), 0.05) << "grey floor";
  EXPECT_GT(guided.y(), guided.x() + 0.3) << guided.transpose();
  EXPECT_GT(guided.y(), guided.z() + 0.3) << guided.transpose();
  EXPECT_GT(unguided.x(), unguided.y() + 0.3) << unguided.transpose();
  EXPECT_GT(unguided.x(), unguided.z() + 0.3) << unguided.transpose();
}

// entity1 stands at (-1, 2.5) facing -y: its PHA ellipse (2 m x 1 m) tints the floor in front
// of it (y = 1.6) and leaves the floor behind it (y = 3.4) as it was.
TEST_F(OffscreenRendererTest, SocialEllipseTintsOnlyTheFloorInFront) {
  OffscreenRenderer renderer(gl_, model_.get(), Fast());
  OverlayFrame frame;
  frame.ellipses.push_back({{-1.0, 2.5}, -M_PI / 2, 2.0, 1.0, Role::kPha});
  const std::vector<unsigned char> without = Draw(renderer, OverlayFrame{});
  const std::vector<unsigned char> with = Draw(renderer, frame);
  const Eigen::Vector3d front_before = ColourAt(without, {-1.0, 1.6, 0});
  const Eigen::Vector3d front_after = ColourAt(with, {-1.0, 1.6, 0});
  const Eigen::Vector3d pha = Rgb(TraitsOf(Role::kPha).rgba);
  EXPECT_GT(ColourCosine(front_after, pha), ColourCosine(front_before, pha) + 0.03)
      << front_before.transpose() << " -> " << front_after.transpose();
  EXPECT_LT(front_after.z(), front_before.z() - 0.1);  // orange over grey: less blue
  const Eigen::Vector3d behind_before = ColourAt(without, {-1.0, 3.4, 0});
  const Eigen::Vector3d behind_after = ColourAt(with, {-1.0, 3.4, 0});
  EXPECT_LT((behind_after - behind_before).cwiseAbs().maxCoeff(), 2.5 / 255);
}

TEST_F(OffscreenRendererTest, TextOverlayIsDrawnTopLeftAndCanBeSwitchedOff) {
  OffscreenRenderer renderer(gl_, model_.get(), Fast());
  OverlayFrame frame;
  frame.time = 12.4;
  frame.planner = "SAGE (guided)";
  frame.text = {{"contacts", "2"}, {"margin breaches", "5"}};
  OverlaySwitches off;
  off.text = false;
  const std::vector<unsigned char> with = Draw(renderer, frame);
  const std::vector<unsigned char> without = Draw(renderer, frame, off);
  int changed_top_left = 0, changed_elsewhere = 0;
  for (int row = 0; row < kHeight; ++row) {
    for (int column = 0; column < kWidth; ++column) {
      const size_t at = 3 * (static_cast<size_t>(row) * kWidth + column);
      if (std::memcmp(&with[at], &without[at], 3) == 0) continue;
      (row < kHeight / 3 && column < kWidth / 2 ? changed_top_left : changed_elsewhere)++;
    }
  }
  EXPECT_GT(changed_top_left, 500);
  EXPECT_EQ(changed_elsewhere, 0);
}

// With the side panel the scene is drawn in the square beside a 160-pixel strip: a robot marker
// (cyan) and a goal (gold) appear where the pinhole model of the scene's viewport puts them, the
// text and the legend change only the panel, and the panel is dark where nothing is written.
TEST_F(OffscreenRendererTest, SidePanelHoldsTextAndLegendBesideTheScene) {
  RenderSettings settings = Fast();
  settings.side_panel = true;
  OffscreenRenderer renderer(gl_, model_.get(), settings);
  const FrameLayout& layout = renderer.layout();
  ASSERT_EQ(layout.panel.width, 160);
  ASSERT_EQ(layout.scene.left, 160);
  ASSERT_EQ(layout.scene.width, 480);
  const int scene_width = layout.scene.width;
  const mjvCamera camera =
      OverviewCamera(ArenaBoundsFromWalls(model_.get()), 0.5, model_->vis.global.fovy,
                     static_cast<double>(scene_width) / kHeight);
  OverlayFrame frame;
  frame.time = 3.2;
  frame.planner = "SAGE";
  frame.text = {{"contacts", "2"}, {"plan", "lowest energy J=13.3 of 20 guided samples"}};
  frame.robots = {{-1.5, -3.0}};  // free floor, as the goal
  frame.goals = {{1.5, -3.0}};
  OverlaySwitches plain;
  plain.text = plain.legend = false;
  const auto draw = [&](const OverlaySwitches& switches) {
    renderer.Render(data_.get(), camera, frame, switches, OverlayStyle{});
    std::vector<unsigned char> rgb;
    renderer.ReadPixels(&rgb);
    return rgb;
  };
  const std::vector<unsigned char> with = draw(OverlaySwitches{}), without = draw(plain);
  const auto colour_at = [&](const std::vector<unsigned char>& rgb, const Eigen::Vector3d& p) {
    const Eigen::Vector2d pixel =
        ProjectTopDown(camera, model_->vis.global.fovy, scene_width, kHeight, p);
    return MeanColour(rgb, kWidth, kHeight, layout.scene.left + pixel.x(), pixel.y(), 1);
  };
  const Eigen::Vector3d marker = colour_at(without, {-1.5 - 0.3, -3.0 - 0.2, 0.008});
  EXPECT_GT(marker.z(), marker.x() + 0.3) << marker.transpose();  // cyan: blue and green
  EXPECT_GT(marker.y(), marker.x() + 0.2) << marker.transpose();
  const Eigen::Vector3d goal = colour_at(
      without, {1.5 - 0.12, -3.0 - 0.12, 0.01});  // below left: the label G0 is above right
  EXPECT_GT(goal.x(), goal.z() + 0.3) << goal.transpose();  // gold: red and green
  int changed_panel = 0, changed_scene = 0;
  for (int row = 0; row < kHeight; ++row) {
    for (int column = 0; column < kWidth; ++column) {
      const size_t at = 3 * (static_cast<size_t>(row) * kWidth + column);
      if (std::memcmp(&with[at], &without[at], 3) == 0) continue;
      (column < layout.panel.width ? changed_panel : changed_scene)++;
    }
  }
  EXPECT_GT(changed_panel, 1000);
  EXPECT_EQ(changed_scene, 0);
  const Eigen::Vector3d empty = MeanColour(without, kWidth, kHeight, 80, 240, 3);
  EXPECT_LT(empty.maxCoeff(), 0.2) << empty.transpose();
}

TEST_F(OffscreenRendererTest, RenderingOnlyReadsTheSimulationState) {
  OffscreenRenderer renderer(gl_, model_.get(), Fast());
  mj_step(model_.get(), data_.get());
  const std::vector<unsigned char> buffer(
      static_cast<unsigned char*>(data_->buffer),
      static_cast<unsigned char*>(data_->buffer) + data_->nbuffer);
  const std::vector<mjtNum> stack(data_->stack, data_->stack + data_->nstack);
  const int pstack = data_->pstack, maxuse = data_->maxuse_stack;
  OverlayFrame frame;
  frame.goals = {{1, 1}};
  Draw(renderer, frame);
  EXPECT_EQ(std::memcmp(buffer.data(), data_->buffer, buffer.size()), 0);
  EXPECT_EQ(std::memcmp(stack.data(), data_->stack, stack.size() * sizeof(mjtNum)), 0);
  EXPECT_EQ(data_->pstack, pstack);
  EXPECT_EQ(data_->maxuse_stack, maxuse);
}

TEST_F(OffscreenRendererTest, TooSmallOffscreenBufferIsAClearError) {
  RenderSettings settings;
  settings.width = 1920;
  settings.height = 1080;
  try {
    OffscreenRenderer renderer(gl_, model_.get(), settings);
    FAIL() << "no error";
  } catch (const RecordingError& error) {
    EXPECT_STREQ(error.what(),
                 "recording: the model's offscreen buffer is 1280x720 but a 1920x1080 frame was "
                 "requested: set <visual><global offwidth=\"1920\" offheight=\"1080\"/> (or "
                 "larger) in the MJCF");
  }
}

TEST_F(OffscreenRendererTest, ScenesLargerThanMaxgeomDropOverlaysInsteadOfOverflowing) {
  RenderSettings settings = Fast();
  settings.max_overlay_geoms = 0;
  OffscreenRenderer renderer(gl_, model_.get(), settings);
  OverlayFrame frame;
  for (int i = 0; i < 1000; ++i) frame.sampled_plans.push_back({{{0, 0}, {1, 0.001 * i}}, {}});
  const OverlayGeomCount count =
      renderer.Render(data_.get(), Overview(), frame, OverlaySwitches{}, OverlayStyle{});
  EXPECT_GT(count.dropped, 0);
  EXPECT_EQ(count.added + count.dropped, 1000);
  EXPECT_EQ(renderer.scene().ngeom, renderer.scene().maxgeom);
}

}  // namespace
}  // namespace sage
