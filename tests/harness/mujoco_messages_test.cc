// MuJoCo's errors and warnings through the project: an error is an exception, not exit(); a
// warning writes no MUJOCO_LOG.TXT; an unstable state ends the episode as failed, logged.
#include "harness/mujoco_messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "harness/episode.h"
#include "harness/mujoco_handles.h"
#include "harness_test_util.h"
#include "sage_core/planners/constant_velocity.h"

namespace sage {
namespace {

namespace fs = std::filesystem;
using testing::OpenScenario;
using testing::ReadJsonLines;
using testing::TempDir;

TEST(MujocoMessagesTest, AnErrorThrowsAndAWarningWritesNoFileInTheWorkingDirectory) {
  RouteMujocoMessages();
  const fs::path dir = TempDir("mujoco_messages_cwd");
  fs::create_directories(dir);
  const fs::path before = fs::current_path();
  fs::current_path(dir);
  try {
    mju_error("an injected error");
    ADD_FAILURE() << "mju_error returned";
  } catch (const MujocoError& e) {
    EXPECT_STREQ(e.what(), "MuJoCo: an injected error");
  }
  ::testing::internal::CaptureStderr();
  mju_warning("an injected warning");
  const std::string printed = ::testing::internal::GetCapturedStderr();
  fs::current_path(before);
  EXPECT_EQ(printed, "MuJoCo warning: an injected warning\n");
  EXPECT_FALSE(fs::exists(dir / "MUJOCO_LOG.TXT"));
  EXPECT_TRUE(fs::is_empty(dir));
}

// A free box pushed by 1e20 N: the acceleration is beyond MuJoCo's mjMAXVAL, so mj_step warns
// BADQACC and resets the state.
TEST(PhysicsWarningMonitorTest, ReportsEachRiseOnceAndMarksStateResetsFatal) {
  RouteMujocoMessages();
  const fs::path dir = TempDir("mujoco_messages_box");
  fs::create_directories(dir);
  const std::string path = (dir / "box.xml").string();
  {
    std::ofstream out(path);
    out << R"(<mujoco><worldbody><body><freejoint/><geom type="box" size=".1 .1 .1"/></body>
              </worldbody></mujoco>)";
  }
  const MjModelPtr model = LoadMjcf(path);
  MjDataPtr data = MakeData(*model);
  PhysicsWarningMonitor monitor;
  mj_step(model.get(), data.get());
  EXPECT_TRUE(monitor.Poll(*data).empty());
  data->xfrc_applied[6 + 0] = 1e20;  // body 1, force along x
  ::testing::internal::CaptureStderr();
  mj_step(model.get(), data.get());
  ::testing::internal::GetCapturedStderr();
  const std::vector<PhysicsWarning> risen = monitor.Poll(*data);
  ASSERT_EQ(risen.size(), 1u);
  EXPECT_EQ(risen[0].name, "BADQACC");
  EXPECT_EQ(risen[0].count, 1);
  EXPECT_TRUE(risen[0].fatal);
  EXPECT_TRUE(monitor.Poll(*data).empty()) << "a warning is reported once per rise";
  EXPECT_EQ(PhysicsWarningName(mjWARN_CONTACTFULL), "CONTACTFULL");
}

// A hook that corrupts a robot's velocity (fault injection: hooks get a const mjData) stands in
// for a diverging simulation. The episode ends as failed with the reason, the warning is an
// event, and every log line is still valid JSON.
class CorruptingHook : public EpisodeHook {
 public:
  explicit CorruptingHook(double at) : at_(at) {}
  void OnStart(const mjModel&, const Scenario&, const Layout&) override {}
  void OnTick(const mjModel&, const mjData& data, const EpisodeFrame& frame) override {
    if (frame.tick->time >= at_) const_cast<mjData&>(data).qvel[0] = std::nan("");
  }
  void OnFinish(const EpisodeResult&) override {}

 private:
  double at_;
};

TEST(MujocoMessagesTest, AnUnstableStateEndsTheEpisodeAsFailedAndIsLogged) {
  const Scenario scenario = OpenScenario();
  ConstantVelocityOptions options;
  options.mode = ConstantVelocityOptions::Mode::kTowardGoal;
  ConstantVelocityPlanner planner(options);
  CorruptingHook hook(1.0);
  const std::string out = TempDir("mujoco_messages_episode");
  ::testing::internal::CaptureStderr();
  const EpisodeResult r = RunEpisode(scenario, planner, {}, out, &hook);
  ::testing::internal::GetCapturedStderr();
  ASSERT_TRUE(r.failed);
  EXPECT_NE(r.failure.find("physics: MuJoCo warning BADQVEL at t = 1.000 s"), std::string::npos)
      << r.failure;
  EXPECT_NEAR(r.sim_time, 1.0, 1e-9);
  bool logged = false;
  for (const nlohmann::json& e : ReadJsonLines(out + "/events.jsonl")) {
    if (e.at("kind") == "physics_warning") {
      logged = true;
      EXPECT_EQ(e.at("warning"), "BADQVEL");
      EXPECT_EQ(e.at("fatal"), true);
    }
  }
  EXPECT_TRUE(logged);
  const std::vector<nlohmann::json> ticks = ReadJsonLines(out + "/log.jsonl");
  ASSERT_FALSE(ticks.empty());
  EXPECT_FALSE(fs::exists(fs::current_path() / "MUJOCO_LOG.TXT"));
}

}  // namespace
}  // namespace sage
