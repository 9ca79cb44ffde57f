// Bad input to any program, table-driven: a pipe, a device, a duplicate key, a value out of range
// or an output path that is a file exits 2 at once (no data generated first, no hang) with the
// reason on the last line of stderr, nothing on stdout and no output folder left behind.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace sage {
namespace {

namespace fs = std::filesystem;

struct BadInputCase {
  const char* program;   // under the build folder
  std::string args;      // {dir} is a scratch folder with pipe, dup.json, file.txt in it
  const char* expected;  // in the last line of stderr
};

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Expand(std::string text, const std::string& dir) {
  for (size_t at; (at = text.find("{dir}")) != std::string::npos;) text.replace(at, 5, dir);
  return text;
}

TEST(BadInputTest, EveryProgramRejectsBadInputAtOnceWithTheReason) {
  const std::string src = SAGE_SOURCE_DIR;
  const std::string ckpt = src + "/checkpoints/sage_sim_controlled.ckpt";
  const std::string obs = src + "/tests/fuzz/corpus/observation/moving.json";
  const std::string plan = "--checkpoint " + ckpt + " --scene " + obs;
  const std::string tables =
      "--config-dir " + src + "/experiments/configs/tables --data-root " + src + "/data";
  const std::string train = "--config " + src + "/experiments/configs/train_sim.json";
  const std::string smoke = "--config " + src + "/experiments/configs/embodied_smoke.json";
  const std::vector<BadInputCase> cases = {
      {"tools/sage_plan", "--checkpoint {dir}/pipe --scene " + obs, "named pipe"},
      {"tools/sage_plan", "--checkpoint /dev/zero --scene " + obs, "device"},
      {"tools/sage_plan", "--checkpoint " + ckpt + " --scene {dir}/dup.json", "duplicate key"},
      {"tools/sage_plan", plan + " --samples 0", "num_samples"},
      {"tools/sage_plan", plan + " --stride -3", "stride"},
      {"tools/sage_plan", plan + " --lambda nan", "--lambda"},
      {"tools/sage_plan", plan + " --out {dir}", "cannot write"},
      {"tools/sage_plan", plan + " --precision fp8", "--precision"},
      {"tools/sage_plan", plan + " --sampler euler", "--sampler"},
      {"tools/sage_train", "--config {dir}/pipe --out {dir}/out", "named pipe"},
      {"tools/sage_train", "--config {dir}/dup.json --out {dir}/out", "duplicate key"},
      {"tools/sage_train", train + " --out {dir}/out --epochs 0", "--epochs"},
      {"tools/sage_train", train + " --out {dir}/out --stop-after-steps -5", "--stop-after-steps"},
      {"tools/sage_train", train + " --out {dir}/file.txt", "not a directory"},
      {"tools/sage_data", "--source eth_ucy/nope/test", "nope"},
      {"tools/sage_data", "--source eth_ucy/eth/test --stride 0", "stride"},
      {"tools/sage_data", "--source eth_ucy/eth/test --range nan", "entity_range"},
      {"tools/sage_data", "--source eth_ucy/eth/test --cache-dir {dir}/file.txt", "cache"},
      {"tools/sage_generate", "--out {dir}/out --robots 5-2", "robots"},
      {"tools/sage_generate", "--out {dir}/out --role-mix 0.5,nan,0.5", "role_mix"},
      {"tools/sage_generate", "--out {dir}/file.txt --episodes 2", "not a directory"},
      {"tools/sage_build_scene", "{dir}/pipe -o {dir}/out/scene.xml", "named pipe"},
      {"tools/sage_build_scene",
       src + "/scenarios/crossing.json -o {dir}/out/s.xml --offscreen 0x0", "--offscreen"},
      {"experiments/sage_tables", tables + " --table nope --out {dir}/out", "nope.json"},
      {"experiments/sage_tables", tables + " --table main --out {dir}/out --subset -1", "--subset"},
      {"experiments/sage_tables", tables + " --table main --out {dir}/out --samples 0",
       "--samples"},
      {"experiments/sage_tables", tables + " --table main --out {dir}/out --shard 3/2", "--shard"},
      {"experiments/sage_tables", tables + " --table main --out {dir}/out --precision fp8",
       "--precision"},
      {"experiments/sage_tables", tables + " --table main --out {dir}/out --stride 0", "--stride"},
      {"experiments/sage_tables", tables + " --table main --out {dir}/out --checkpoint X",
       "KEY=PATH"},
      {"experiments/sage_tables", tables + " --table {dir}/dup.json --out {dir}/out",
       "duplicate key"},
      {"experiments/sage_embodied", "--config {dir}/pipe --out {dir}/out", "named pipe"},
      {"experiments/sage_embodied", "--config {dir}/dup.json --out {dir}/out", "duplicate key"},
      {"experiments/sage_embodied", smoke + " --out {dir}/out --shard 0/0", "--shard"},
  };
  const fs::path dir = fs::temp_directory_path() / ("bad_input_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0600), 0);
  std::ofstream(dir / "dup.json") << "{\"name\": \"a\", \"name\": \"b\"}\n";
  std::ofstream(dir / "file.txt") << "not a folder\n";
  for (const BadInputCase& c : cases) {
    const std::string args = Expand(c.args, dir.string());
    SCOPED_TRACE(std::string(c.program) + " " + args);
    // timeout: a program that blocks on the pipe or starts its work fails the test, not the suite.
    const std::string command = "cd '" + dir.string() + "' && timeout 60 " SAGE_BINARY_DIR "/" +
                                c.program + " " + args + " > stdout 2> stderr < /dev/null";
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2);
    const std::string out = Slurp(dir / "stdout"), err = Slurp(dir / "stderr");
    EXPECT_TRUE(out.empty()) << out;
    ASSERT_FALSE(err.empty());
    ASSERT_EQ(err.back(), '\n');
    const std::string last = err.substr(err.rfind('\n', err.size() - 2) + 1);
    EXPECT_NE(last.find(c.expected), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir / "out")) << "an output folder was left behind";
    fs::remove_all(dir / "out");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sage
