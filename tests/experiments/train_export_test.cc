// sage_train --export: a run stopped before its last epoch ships what it has seen, with the
// step and epoch in the header, without its optimizer state.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "sage_core/model/checkpoint.h"

namespace sage {
namespace {

namespace fs = std::filesystem;

int Train(const std::string& args, const fs::path& dir) {
  const std::string command = std::string(SAGE_BINARY_DIR "/tools/sage_train --config ") +
                              SAGE_SOURCE_DIR "/experiments/configs/train_smoke.json --threads 1 " +
                              args + " 2> '" + (dir / "stderr").string() + "'";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(TrainExportTest, AStoppedRunExportsItsWeightsSoFar) {
  const fs::path dir = fs::temp_directory_path() / ("train_export_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string run = (dir / "run").string(), shipped = (dir / "shipped.ckpt").string();
  // Nothing to export yet: a one-line error naming the missing checkpoint.
  EXPECT_EQ(Train("--out '" + run + "' --export '" + shipped + "'", dir), 2);
  EXPECT_FALSE(fs::exists(shipped));

  ASSERT_EQ(Train("--out '" + run + "' --stop-after-steps 4", dir), 0);
  ASSERT_EQ(Train("--out '" + run + "' --export '" + shipped + "'", dir), 0);
  const LoadedCheckpoint from_run = LoadCheckpoint(run + "/checkpoint.ckpt");
  const LoadedCheckpoint exported = LoadCheckpoint(shipped);
  EXPECT_EQ(exported.meta.step, 4);
  EXPECT_EQ(exported.meta.step, from_run.meta.step);
  EXPECT_EQ(exported.meta.data_hash, from_run.meta.data_hash);
  EXPECT_EQ(exported.meta.git_revision, from_run.meta.git_revision);
  EXPECT_TRUE(exported.optimizer_blob.empty());
  EXPECT_FALSE(from_run.optimizer_blob.empty());
  for (const auto& p : from_run.model->named_parameters()) {
    EXPECT_TRUE(torch::equal(p.value(), exported.model->named_parameters()[p.key()])) << p.key();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sage
