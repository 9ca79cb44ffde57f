#include "sage_core/model/trainer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "model_test_util.h"
#include "sage_core/data/dataset.h"
#include "sage_core/data/dataset_spec.h"
#include "sage_core/model/checkpoint.h"
#include "sage_core/model/model_error.h"

namespace sage {
namespace {

namespace fs = std::filesystem;
using testing::SmallConfig;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("sage_train_" + name);
  fs::remove_all(dir);
  return dir;
}

TrainConfig SmallTraining() {
  TrainConfig c;
  c.model = SmallConfig();
  c.data.source = "synthetic";
  c.data.synthetic_windows = 40;
  c.epochs = 2;
  c.batch_size = 8;  // 5 batches per epoch
  c.checkpoint_every = 4;
  c.log_every = 2;
  c.augment_rotation = true;
  c.seed = 77;
  return c;
}

TEST(TrainerTest, ResumedRunEqualsUninterruptedRunBitForBit) {
  const TrainConfig config = SmallTraining();
  const TrainingData data = LoadTrainingData(config.data);
  const fs::path straight = TempDir("straight"), resumed = TempDir("resumed");
  Trainer a(config, data, straight.string());
  const TrainSummary sa = a.Run();
  EXPECT_TRUE(sa.finished);
  EXPECT_EQ(sa.steps, 10);

  {
    Trainer first(config, data, resumed.string());
    TrainRunOptions stop;
    stop.stop_after_steps = 7;  // interrupted mid-epoch, between checkpoints
    const TrainSummary s = first.Run(stop);
    EXPECT_FALSE(s.finished);
    EXPECT_EQ(s.steps, 7);
  }
  Trainer second(config, data, resumed.string());
  const TrainSummary sb = second.Run();
  EXPECT_TRUE(sb.resumed);
  EXPECT_TRUE(sb.finished);
  EXPECT_EQ(sb.steps_this_run, 3);
  for (const auto& p : a.model()->named_parameters()) {
    EXPECT_TRUE(torch::equal(p.value(), second.model()->named_parameters()[p.key()])) << p.key();
  }
  // The resumed log has each step once, as the uninterrupted one.
  auto steps = [](const fs::path& dir) {
    std::ifstream in(dir / "train_log.jsonl");
    std::vector<int64_t> s;
    for (std::string line; std::getline(in, line);)
      s.push_back(nlohmann::json::parse(line)["step"]);
    return s;
  };
  EXPECT_EQ(steps(straight), steps(resumed));
  EXPECT_EQ(steps(straight), (std::vector<int64_t>{2, 4, 6, 8, 10}));
  const LoadedCheckpoint model = LoadCheckpoint((straight / "model.ckpt").string());
  EXPECT_EQ(model.meta.step, 10);
  EXPECT_EQ(model.meta.data_hash, data.hash);
  EXPECT_TRUE(model.optimizer_blob.empty());
  fs::remove_all(straight);
  fs::remove_all(resumed);
}

TEST(TrainerTest, AFinishedRunExtendedToMoreEpochsEqualsTheLongerRun) {
  TrainConfig config = SmallTraining();
  const TrainingData data = LoadTrainingData(config.data);
  const fs::path straight = TempDir("long"), extended = TempDir("extended");
  Trainer a(config, data, straight.string());
  a.Run();
  config.epochs = 1;
  EXPECT_EQ(Trainer(config, data, extended.string()).Run().steps, 5);
  config.epochs = 2;
  Trainer b(config, data, extended.string());
  const TrainSummary sb = b.Run();
  EXPECT_TRUE(sb.resumed);
  EXPECT_EQ(sb.steps_this_run, 5);
  for (const auto& p : a.model()->named_parameters()) {
    EXPECT_TRUE(torch::equal(p.value(), b.model()->named_parameters()[p.key()])) << p.key();
  }
  fs::remove_all(straight);
  fs::remove_all(extended);
}

TEST(TrainerTest, ResumeWithAnotherConfigNamesTheField) {
  TrainConfig config = SmallTraining();
  const TrainingData data = LoadTrainingData(config.data);
  const fs::path dir = TempDir("mismatch");
  TrainRunOptions stop;
  stop.stop_after_steps = 2;
  Trainer(config, data, dir.string()).Run(stop);
  config.learning_rate = 1e-3;
  try {
    Trainer(config, data, dir.string()).Run();
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("training.run.config.learning_rate: differs"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(TrainerTest, NormalisationComesFromTheData) {
  const TrainConfig config = SmallTraining();
  const TrainingData data = LoadTrainingData(config.data);
  const VelocityStatistics stats = ComputeVelocityStatistics(data.windows, config.model);
  // Synthetic agents walk at 1.2 m/s * [0.6, 1.4]: per-component RMS near 1.2 / sqrt(2).
  EXPECT_GT(stats.rms, 0.6);
  EXPECT_LT(stats.rms, 1.1);
  const Trainer t(config, data, TempDir("norm").string());
  EXPECT_DOUBLE_EQ(t.model_config().norm.velocity_scale, stats.rms);
  fs::remove_all(TempDir("norm"));
}

// A few hundred steps on real ETH/UCY windows (zara1 validation recordings, the first 256
// windows): the loss on a fixed evaluation batch (fixed levels and noise) must fall below 0.7x
// its initial value.
TEST(TrainerTest, TrainingOnRealEthUcyWindowsLowersTheLoss) {
  const DatasetSpec spec = ParseDatasetSource("eth_ucy/zara1/val");
  std::vector<SceneWindow> all = BuildDataset(spec, std::string(SAGE_SOURCE_DIR) + "/data");
  ASSERT_GT(all.size(), 300u);
  TrainingData data;
  data.windows.assign(all.begin(), all.begin() + 256);
  data.hash = HashWindows(data.windows);
  data.description = "zara1 val, first 256 windows";
  TrainConfig config = SmallTraining();
  config.epochs = 25;
  config.batch_size = 32;  // 8 batches per epoch, 200 steps
  config.learning_rate = 1e-3;
  config.checkpoint_every = 1000;
  config.log_every = 50;
  config.augment_rotation = false;
  const fs::path dir = TempDir("real");
  Trainer trainer(config, data, dir.string());

  std::vector<const SceneWindow*> eval;
  for (int i = 0; i < 64; ++i) eval.push_back(&data.windows[i * 4]);
  const SceneBatch batch = BuildSceneBatch(eval, trainer.model_config());
  torch::manual_seed(123);
  const torch::Tensor level = torch::randint(1, 101, {64}, torch::kInt64);
  const torch::Tensor noise = torch::randn(batch.target.sizes());
  auto eval_loss = [&](SageModel& model) {
    torch::NoGradGuard no_grad;
    model->eval();
    return model->DiffusionLoss(batch, level, noise).item<double>();
  };
  TrainRunOptions stop;
  stop.stop_after_steps = 0;
  trainer.Run(stop);  // builds the initial model (checkpointed at step 0)
  const double initial = eval_loss(trainer.model());
  const TrainSummary summary = trainer.Run();
  EXPECT_EQ(summary.steps, 200);
  const double final_loss = eval_loss(trainer.model());
  RecordProperty("initial_loss", std::to_string(initial));
  RecordProperty("final_loss", std::to_string(final_loss));
  EXPECT_LT(final_loss, 0.7 * initial) << "initial " << initial << " final " << final_loss;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sage
