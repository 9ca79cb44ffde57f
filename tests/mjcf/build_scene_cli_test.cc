// sage_build_scene end to end: writes a scene MuJoCo loads; bad input gives one line and exit 2.
// The program is built with the experiments (it links the whole project); where a build of only
// the mjcf suite lacks it, these tests are skipped.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "mjcf/scene_names.h"
#include "tests/mjcf/mjcf_test_util.h"

namespace sage {
namespace {

using testing::Id;
using testing::LoadMjcf;
using testing::ModelPtr;
using testing::ReadText;
using testing::ScratchDir;
using testing::WriteText;

const std::string kProgram = std::string(SAGE_BINARY_DIR) + "/tools/sage_build_scene";
const std::string kCrossing = std::string(SAGE_SOURCE_DIR) + "/scenarios/crossing.json";

struct ProgramRun {
  int exit_code;
  std::string err;
};

// Runs the program with `args` (already shell-quoted), capturing stderr.
ProgramRun RunProgram(const ScratchDir& dir, const std::string& args) {
  const std::string err_path = dir.File("stderr.txt");
  const int status =
      std::system((kProgram + " " + args + " >/dev/null 2>'" + err_path + "'").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadText(err_path)};
}

class BuildSceneCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kProgram)) GTEST_SKIP() << kProgram << " is not built";
  }
  ScratchDir dir_;
};

TEST_F(BuildSceneCliTest, WritesASceneWithTheRequestedOffscreenSize) {
  const std::string out = dir_.File("scene.xml");
  const ProgramRun run =
      RunProgram(dir_, "'" + kCrossing + "' -o '" + out + "' --offscreen 800x600");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const ModelPtr m = LoadMjcf(ReadText(out));
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->vis.global.offwidth, 800);
  EXPECT_EQ(m->vis.global.offheight, 600);
  EXPECT_EQ(m->nu, 6);  // three robots
  EXPECT_GE(Id(m.get(), mjOBJ_SITE, RobotGoalSiteName(2)), 0);
}

TEST_F(BuildSceneCliTest, RobotModelMatchesTheCommittedFile) {
  const std::string out = dir_.File("robot.xml");
  const ProgramRun run = RunProgram(dir_, "--robot-model -o '" + out + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(ReadText(out), ReadText(std::string(SAGE_SOURCE_DIR) + "/mjcf/robot.xml"));
}

TEST_F(BuildSceneCliTest, BadScenarioIsOneLineNamingFileAndField) {
  const std::string bad = dir_.File("bad.json");
  std::string text = ReadText(kCrossing);
  text.replace(text.find("\"goal\": [8.0, 1.0]"), 18, "\"goal\": [8.0, 1e999]");
  WriteText(bad, text);
  const ProgramRun run = RunProgram(dir_, "'" + bad + "' -o '" + dir_.File("x.xml") + "'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err.rfind(bad + ": robots[0].goal[1]: ", 0), 0u) << run.err;
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir_.File("x.xml")));
}

TEST_F(BuildSceneCliTest, BadCommandLinesExitWithTwo) {
  const std::string out = dir_.File("x.xml");
  EXPECT_EQ(RunProgram(dir_, "'" + kCrossing + "'").exit_code, 2);  // no -o
  EXPECT_EQ(RunProgram(dir_, "'" + kCrossing + "' -o '" + out + "' --offscreen 800").exit_code, 2);
  EXPECT_EQ(RunProgram(dir_, "-o '" + out + "'").exit_code, 2);  // neither scenario nor model
  EXPECT_EQ(RunProgram(dir_, "'" + dir_.File("absent.json") + "' -o '" + out + "'").exit_code, 2);
  EXPECT_EQ(RunProgram(dir_, "--help").exit_code, 0);
}

TEST_F(BuildSceneCliTest, MakesTheOutputFolderAndRefusesAnUnwritableOne) {
  const std::string nested = dir_.File("new/folder/scene.xml");
  EXPECT_EQ(RunProgram(dir_, "'" + kCrossing + "' -o '" + nested + "'").exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(nested));
  // A file where the folder should be: exit 2, one line naming it.
  const std::string blocked = dir_.File("new/folder/scene.xml/inside.xml");
  const auto run = RunProgram(dir_, "'" + kCrossing + "' -o '" + blocked + "'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("new/folder/scene.xml"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
}

}  // namespace
}  // namespace sage
