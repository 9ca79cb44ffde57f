// Every program keeps the exit-code contract on its own command line: --help exits 0 with the
// usage on stdout, an unknown option or a missing value exits 2 with one line on stderr.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sage {
namespace {

struct ProgramRun {
  int exit_code = -1;
  std::string out, err;
};

std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ProgramRun RunProgram(const std::string& program, const std::string& args) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("program_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path out = dir / "stdout", err = dir / "stderr";
  const std::string command = std::string(SAGE_BINARY_DIR "/") + program + " " + args + " > '" +
                              out.string() + "' 2> '" + err.string() + "' < /dev/null";
  const int status = std::system(command.c_str());
  ProgramRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  std::filesystem::remove_all(dir);
  return r;
}

class ProgramCliTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ProgramCliTest, HelpExitsZero) {
  const ProgramRun r = RunProgram(GetParam(), "--help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Usage:"), std::string::npos) << r.out;
}

TEST_P(ProgramCliTest, UnknownOptionIsBadInputOnOneLine) {
  const std::string name = std::filesystem::path(GetParam()).filename().string();
  // Required options are left out too: whichever error the parser meets first, it names an option.
  const ProgramRun r = RunProgram(GetParam(), "--no-such-option");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind(name + ": ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
  EXPECT_NE(r.err.find("--"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(AllPrograms, ProgramCliTest,
                         ::testing::Values("tools/sage_run", "tools/sage_plan", "tools/sage_train",
                                           "tools/sage_data", "tools/sage_generate",
                                           "tools/sage_build_scene", "experiments/sage_tables",
                                           "experiments/sage_embodied"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return std::filesystem::path(info.param).filename().string();
                         });

// A suite naming SDD data that is not there is bad input before any cell runs (it used to exit
// 0 with the cells tabled as "without a scene").
TEST(EmbodiedCliTest, ASuiteNamingAMissingDataFileIsBadInput) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("embodied_cli_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string config =
      Slurp(std::string(SAGE_SOURCE_DIR) + "/experiments/configs/embodied_smoke.json");
  const std::string file = "sdd/from_raw/gates_video2.csv";
  ASSERT_NE(config.find(file), std::string::npos);
  config.replace(config.find(file), file.size(), "sdd/from_raw/nope_video9.csv");
  {
    std::ofstream out(dir / "suite.json");
    out << config;
  }
  const std::filesystem::path out = dir / "out";
  const ProgramRun r =
      RunProgram("experiments/sage_embodied",
                 "--config '" + (dir / "suite.json").string() + "' --out '" + out.string() +
                     "' --checkpoint '" SAGE_SOURCE_DIR "/checkpoints/sage_sim_controlled.ckpt'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("suite.json: sdd.files[0]: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nope_video9.csv"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << "nothing is written";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sage
