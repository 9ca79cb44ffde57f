#include "sage_core/model/trainer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/hash.h"
#include "model_test_util.h"
#include "sage_core/data/dataset.h"
#include "sage_core/data/dataset_spec.h"
#include "sage_core/model/checkpoint.h"
#include "sage_core/model/model_error.h"
#include "sage_core/model/scene_batch.h"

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

TEST(TrainerTest, GoalFrameAugmentationTurnsEachSceneIntoOneOfItsRobotsGoalFrames) {
  TrainConfig config = SmallTraining();
  config.augment_frame = "goal";
  const TrainingData data = LoadTrainingData(config.data);
  std::vector<const SceneWindow*> windows;
  for (const SceneWindow& w : data.windows) windows.push_back(&w);
  const std::vector<double> angles = AugmentationAngles(windows, config, 5);
  ASSERT_EQ(angles.size(), windows.size());
  SceneBatchOptions options;
  options.rotations = angles;
  const SceneBatch batch = BuildSceneBatch(windows, config.model, options);
  for (size_t b = 0; b < windows.size(); ++b) {
    // One robot's goal offset lies along +x after the turn: that robot's goal frame.
    const std::vector<double> frames = GoalFrameAngles(windows[b]->observation);
    int along_x = 0;
    for (size_t j = 0; j < frames.size(); ++j) {
      const double gx = batch.robot_goal[b][j][0].item<double>();
      const double gy = batch.robot_goal[b][j][1].item<double>();
      along_x += std::abs(gy) < 1e-5 * (1.0 + std::abs(gx)) && gx > 0.0 ? 1 : 0;
    }
    EXPECT_GE(along_x, 1) << "window " << b;
    EXPECT_NE(std::find(frames.begin(), frames.end(), angles[b]), frames.end()) << "window " << b;
  }
  EXPECT_EQ(AugmentationAngles(windows, config, 5), angles);  // seeded by the step
  config.augment_frame = "random";
  EXPECT_NE(AugmentationAngles(windows, config, 5), angles);
  config.augment_rotation = false;
  EXPECT_TRUE(AugmentationAngles(windows, config, 5).empty());
  nlohmann::json bad = ToJson(SmallTraining());
  bad["augment_frame"] = "robot";
  try {
    TrainConfigFromJson(bad, "train.json");
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_EQ(std::string(e.what()),
              "train.json: augment_frame: unknown frame 'robot' (known: random, goal)");
  }
  EXPECT_FALSE(ToJson(SmallTraining()).contains("augment_frame"));  // old runs still resume
}

TEST(TrainerTest, InitCheckpointStartsFromItsWeightsAndRecordsItsHash) {
  TrainConfig config = SmallTraining();
  config.epochs = 1;
  const TrainingData data = LoadTrainingData(config.data);
  const fs::path first = TempDir("init_first"), second = TempDir("init_second");
  Trainer(config, data, first.string()).Run();
  const std::string init = (first / "model.ckpt").string();
  // A zero learning rate (and so zero weight decay) leaves the weights as they start.
  config.init_checkpoint = init;
  config.learning_rate = 0.0;
  config.model.denoiser.layers += 1;  // replaced by the checkpoint's model config
  Trainer tuned(config, data, second.string());
  EXPECT_EQ(tuned.model_config().denoiser.layers, SmallTraining().model.denoiser.layers);
  tuned.Run();
  const LoadedCheckpoint start = LoadCheckpoint(init);
  const LoadedCheckpoint end = LoadCheckpoint((second / "model.ckpt").string());
  for (const auto& p : start.model->named_parameters()) {
    EXPECT_TRUE(torch::equal(p.value(), end.model->named_parameters()[p.key()])) << p.key();
  }
  EXPECT_EQ(end.meta.training["config"]["init_checkpoint_sha256"], Sha256File(init));
  config.init_checkpoint = (first / "missing.ckpt").string();
  EXPECT_THROW(Trainer(config, data, second.string()), ModelError);
  fs::remove_all(first);
  fs::remove_all(second);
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
