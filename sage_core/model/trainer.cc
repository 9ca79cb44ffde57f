#include "sage_core/model/trainer.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <random>
#include <sstream>

#include "common/atomic_file.h"
#include "common/duration_text.h"
#include "common/hash.h"
#include "common/json_reader.h"
#include "common/split_mix64.h"
#include "sage_core/model/checkpoint.h"
#include "sage_core/model/model_error.h"
#include "sage_core/model/scene_batch.h"

namespace sage {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Keeps the log records up to `step` (a resumed run rewrites what came after its checkpoint).
void TruncateLog(const std::string& path, int64_t step) {
  std::ifstream in(path);
  if (!in) return;
  std::string line, kept;
  while (std::getline(in, line)) {
    try {
      const nlohmann::json j = nlohmann::json::parse(line);
      if (j.value("step", int64_t{0}) <= step) kept += line + "\n";
    } catch (const nlohmann::json::exception&) {
      break;  // a torn last line of an interrupted run
    }
  }
  in.close();
  WriteFileAtomically(path, kept);
}

}  // namespace

nlohmann::json ToJson(const TrainConfig& c) {
  nlohmann::json json = {{"name", c.name},
                         {"model", ToJson(c.model)},
                         {"data", ToJson(c.data)},
                         {"epochs", c.epochs},
                         {"batch_size", c.batch_size},
                         {"learning_rate", c.learning_rate},
                         {"weight_decay", c.weight_decay},
                         {"grad_clip", c.grad_clip},
                         {"seed", c.seed},
                         {"augment_rotation", c.augment_rotation},
                         {"normalise_from_data", c.normalise_from_data},
                         {"checkpoint_every", c.checkpoint_every},
                         {"log_every", c.log_every},
                         {"float16_export", c.float16_export}};
  // Written only when set, so that the runs and checkpoints from before it still resume.
  if (c.robot_loss_weight != 1.0) json["robot_loss_weight"] = c.robot_loss_weight;
  if (c.augment_frame != "random") json["augment_frame"] = c.augment_frame;
  if (!c.init_checkpoint.empty()) json["init_checkpoint"] = c.init_checkpoint;
  return json;
}

TrainConfig TrainConfigFromJson(const nlohmann::json& json, const std::string& what) {
  TrainConfig c;
  JsonFields f(json, what, "");
  f.String("name", c.name);
  if (const auto& m = f.Object("model"); !m.is_null()) c.model = ModelConfigFromJson(m, what);
  c.data = DataConfigFromJson(f.Object("data", true), what);
  f.Int("epochs", c.epochs, 1, 1000000, true);
  f.Int("batch_size", c.batch_size, 1, 1000000);
  f.Double("learning_rate", c.learning_rate, 0.0, 10.0);
  f.Double("weight_decay", c.weight_decay, 0.0, 10.0);
  f.Double("grad_clip", c.grad_clip, 0.0, 1e9);
  f.UInt64("seed", c.seed);
  f.Bool("augment_rotation", c.augment_rotation);
  f.String("augment_frame", c.augment_frame);
  if (c.augment_frame != "random" && c.augment_frame != "goal") {
    f.Fail("augment_frame", "unknown frame '" + c.augment_frame + "' (known: random, goal)");
  }
  f.String("init_checkpoint", c.init_checkpoint);
  f.Double("robot_loss_weight", c.robot_loss_weight, 1e-3, 1e3);
  f.Bool("normalise_from_data", c.normalise_from_data);
  f.Int64("checkpoint_every", c.checkpoint_every, 1, INT64_MAX);
  f.Int64("log_every", c.log_every, 1, INT64_MAX);
  f.Bool("float16_export", c.float16_export);
  f.Accept("comment");
  f.RejectUnknown();
  return c;
}

VelocityStatistics ComputeVelocityStatistics(const std::vector<SceneWindow>& windows,
                                             const ModelConfig& config) {
  ModelConfig unit = config;
  unit.norm.velocity_scale = 1.0;
  VelocityStatistics stats;
  double sum_sq = 0.0;
  const size_t chunk = 512;
  for (size_t begin = 0; begin < windows.size(); begin += chunk) {
    std::vector<const SceneWindow*> part;
    for (size_t i = begin; i < std::min(windows.size(), begin + chunk); ++i) {
      part.push_back(&windows[i]);
    }
    const SceneBatch batch = BuildSceneBatch(part, unit);
    const torch::Tensor mask = batch.target_mask.unsqueeze(-1).expand_as(batch.target);
    const torch::Tensor values = batch.target.masked_select(mask).to(torch::kFloat64);
    sum_sq += values.square().sum().item<double>();
    stats.count += values.numel();
    if (values.numel() > 0)
      stats.max_abs = std::max(stats.max_abs, values.abs().max().item<double>());
  }
  stats.rms = stats.count > 0 ? std::sqrt(sum_sq / static_cast<double>(stats.count)) : 0.0;
  return stats;
}

std::vector<double> AugmentationAngles(const std::vector<const SceneWindow*>& windows,
                                       const TrainConfig& config, uint64_t step_seed) {
  std::vector<double> angles;
  if (!config.augment_rotation) return angles;
  std::mt19937_64 rng(SplitMix64(step_seed ^ 0xA11CEULL));
  std::uniform_real_distribution<double> uniform(0.0, 2.0 * std::acos(-1.0));
  for (const SceneWindow* w : windows) {
    if (config.augment_frame == "goal") {
      const std::vector<double> frames = GoalFrameAngles(w->observation);
      std::uniform_int_distribution<size_t> robot(0, frames.size() - 1);
      angles.push_back(frames[robot(rng)]);
    } else {
      angles.push_back(uniform(rng));
    }
  }
  return angles;
}

std::vector<int64_t> Trainer::EpochOrder(int64_t n, uint64_t seed, int64_t epoch) {
  std::vector<int64_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(SplitMix64(seed ^ SplitMix64(static_cast<uint64_t>(epoch) + 0x51ULL)));
  std::shuffle(order.begin(), order.end(), rng);
  return order;
}

uint64_t Trainer::StepSeed(uint64_t seed, int64_t step) {
  return SplitMix64(seed ^ SplitMix64(static_cast<uint64_t>(step) + 0xD1FFULL));
}

Trainer::Trainer(TrainConfig config, const TrainingData& data, std::string out_dir)
    : config_(std::move(config)), data_(data), out_dir_(std::move(out_dir)) {
  if (data_.windows.empty()) throw ModelError("training: no windows");
  model_config_ = config_.model;
  if (!config_.init_checkpoint.empty()) {
    LoadedCheckpoint init = LoadCheckpoint(config_.init_checkpoint);
    init_model_ = init.model;
    init_sha256_ = Sha256File(config_.init_checkpoint);
    model_config_ = init.config;
  } else if (config_.normalise_from_data) {
    const VelocityStatistics stats = ComputeVelocityStatistics(data_.windows, config_.model);
    if (!(stats.rms > 0.0)) throw ModelError("training: the data has no valid future velocity");
    model_config_.norm.velocity_scale = stats.rms;
    model_config_.norm.sample_clip = std::clamp(1.25 * stats.max_abs / stats.rms, 4.0, 20.0);
  }
  ValidateModelConfig(model_config_, "training config");
  std::error_code error;
  fs::create_directories(out_dir_, error);
  if (error) throw ModelError(out_dir_ + ": cannot create directory: " + error.message());
}

std::string Trainer::checkpoint_path() const {
  return (fs::path(out_dir_) / "checkpoint.ckpt").string();
}
std::string Trainer::log_path() const { return (fs::path(out_dir_) / "train_log.jsonl").string(); }
std::string Trainer::model_path() const { return (fs::path(out_dir_) / "model.ckpt").string(); }

TrainSummary Trainer::Run(const TrainRunOptions& options) {
  const torch::Device device = torch::cuda::is_available() ? torch::kCUDA : torch::kCPU;
  const int64_t n = static_cast<int64_t>(data_.windows.size());
  const int64_t batches_per_epoch = (n + config_.batch_size - 1) / config_.batch_size;
  const int64_t total_steps = batches_per_epoch * config_.epochs;
  nlohmann::json run_config = ToJson(config_);
  run_config["model"] = ToJson(model_config_);
  if (!init_sha256_.empty()) run_config["init_checkpoint_sha256"] = init_sha256_;

  TrainSummary summary;
  int64_t step = 0, epoch = 0, batch_in_epoch = 0;
  std::unique_ptr<torch::optim::AdamW> optimizer;
  const std::string ckpt = checkpoint_path();
  if (options.resume && fs::exists(ckpt)) {
    LoadedCheckpoint loaded = LoadCheckpoint(ckpt);
    if (loaded.meta.data_hash != data_.hash) {
      throw ModelError("checkpoint " + ckpt + ": data_hash: " + loaded.meta.data_hash +
                       ", but this run's data hashes to " + data_.hash);
    }
    // Only `epochs` may change: the learning rate is constant and the data order depends on
    // (seed, epoch) alone, so a run extended to more epochs equals one configured with them.
    nlohmann::json stored = loaded.meta.training.value("config", nlohmann::json());
    nlohmann::json current = run_config;
    stored.erase("epochs");
    current.erase("epochs");
    const std::string diff = FirstConfigDifference(stored, current);
    if (!diff.empty()) {
      throw ModelError("checkpoint " + ckpt + ": training.run.config." + diff +
                       ": differs from this run's config");
    }
    model_ = loaded.model;
    model_->to(device);
    optimizer = std::make_unique<torch::optim::AdamW>(
        model_->parameters(),
        torch::optim::AdamWOptions(config_.learning_rate).weight_decay(config_.weight_decay));
    RestoreOptimizer(loaded, ckpt, *optimizer);
    step = loaded.meta.step;
    epoch = loaded.meta.epoch;
    batch_in_epoch = loaded.meta.batch_in_epoch;
    summary.resumed = true;
    TruncateLog(log_path(), step);
  } else {
    torch::manual_seed(config_.seed);
    model_ = init_model_ ? init_model_ : SageModel(model_config_);
    model_->to(device);
    optimizer = std::make_unique<torch::optim::AdamW>(
        model_->parameters(),
        torch::optim::AdamWOptions(config_.learning_rate).weight_decay(config_.weight_decay));
    WriteFileAtomically(log_path(), "");
  }
  std::ofstream log(log_path(), std::ios::app);
  if (!log) throw ModelError(log_path() + ": cannot open the training log");

  auto save = [&](int64_t at_epoch, int64_t at_batch) {
    if (at_batch >= batches_per_epoch) {
      ++at_epoch;
      at_batch = 0;
    }
    CheckpointMeta meta;
    meta.data_hash = data_.hash;
    meta.data_description = data_.description;
    meta.step = step;
    meta.epoch = at_epoch;
    meta.batch_in_epoch = at_batch;
    meta.training = {{"config", run_config}, {"total_steps", total_steps}};
    CheckpointWriteOptions write;
    write.optimizer = optimizer.get();
    SaveCheckpoint(ckpt, model_, meta, write);
  };

  model_->train();
  const Clock::time_point run_start = Clock::now();
  double busy_seconds = 0.0, interval_loss = 0.0;
  int64_t interval_steps = 0, interval_windows = 0, run_windows = 0;
  Clock::time_point interval_start = Clock::now();
  bool stopped = false;
  for (; epoch < config_.epochs; ++epoch, batch_in_epoch = 0) {
    const std::vector<int64_t> order = EpochOrder(n, config_.seed, epoch);
    for (; batch_in_epoch < batches_per_epoch; ++batch_in_epoch) {
      if (options.stop_after_steps >= 0 && step >= options.stop_after_steps) {
        save(epoch, batch_in_epoch);
        stopped = true;
        break;
      }
      const Clock::time_point step_start = Clock::now();
      const int64_t begin = batch_in_epoch * config_.batch_size;
      const int64_t end = std::min(n, begin + config_.batch_size);
      std::vector<const SceneWindow*> windows;
      for (int64_t i = begin; i < end; ++i) windows.push_back(&data_.windows[order[i]]);
      const uint64_t step_seed = StepSeed(config_.seed, step);
      SceneBatchOptions batch_options;
      batch_options.rotations = AugmentationAngles(windows, config_, step_seed);
      SceneBatch batch = BuildSceneBatch(windows, model_config_, batch_options);
      if (device != torch::kCPU) {
        for (torch::Tensor* t :
             {&batch.robot_state, &batch.robot_goal, &batch.robot_geometry, &batch.robot_mask,
              &batch.entity_history, &batch.entity_geometry, &batch.entity_role, &batch.entity_mask,
              &batch.agent_role, &batch.agent_mask, &batch.target, &batch.target_mask}) {
          *t = t->to(device);
        }
      }
      torch::Generator generator = at::detail::createCPUGenerator(step_seed);
      const torch::Tensor loss = model_->DiffusionLoss(batch, generator, config_.robot_loss_weight);
      optimizer->zero_grad();
      loss.backward();
      if (config_.grad_clip > 0.0) {
        torch::nn::utils::clip_grad_norm_(model_->parameters(), config_.grad_clip);
      }
      optimizer->step();
      const double loss_value = loss.item<double>();
      if (!std::isfinite(loss_value)) {
        throw ModelError("training: the loss is not finite at step " + std::to_string(step));
      }
      ++step;
      ++summary.steps_this_run;
      interval_loss += loss_value;
      ++interval_steps;
      interval_windows += end - begin;
      run_windows += end - begin;
      busy_seconds += std::chrono::duration<double>(Clock::now() - step_start).count();

      if (step % config_.log_every == 0 || step == total_steps) {
        const double seconds = std::chrono::duration<double>(Clock::now() - interval_start).count();
        const double wps = interval_windows / std::max(seconds, 1e-9);
        summary.last_loss = interval_loss / interval_steps;
        nlohmann::json record = {{"step", step},
                                 {"epoch", epoch},
                                 {"loss", summary.last_loss},
                                 {"lr", config_.learning_rate},
                                 {"windows_per_s", wps}};
        log << record.dump() << "\n";
        log.flush();
        if (options.progress != nullptr) {
          const double per_step = busy_seconds / std::max<int64_t>(summary.steps_this_run, 1);
          *options.progress << "[" << config_.name << "] epoch " << epoch + 1 << "/"
                            << config_.epochs << " step " << step << "/" << total_steps << " loss "
                            << std::fixed << std::setprecision(4) << summary.last_loss
                            << std::setprecision(1) << "  " << wps << " windows/s  ETA "
                            << DurationText(per_step * (total_steps - step)) << std::endl;
          options.progress->unsetf(std::ios::floatfield);
        }
        interval_loss = 0.0;
        interval_steps = 0;
        interval_windows = 0;
        interval_start = Clock::now();
      }
      if (step % config_.checkpoint_every == 0) {
        save(epoch, batch_in_epoch + 1);
        interval_start = Clock::now();  // checkpoint writes do not count against throughput
      }
    }
    if (stopped) break;
  }
  summary.steps = step;
  summary.finished = !stopped && epoch >= config_.epochs;
  summary.checkpoint_path = ckpt;
  summary.windows_per_second = run_windows / std::max(busy_seconds, 1e-9);
  if (summary.finished) {
    save(config_.epochs, 0);
    CheckpointMeta meta;
    meta.data_hash = data_.hash;
    meta.data_description = data_.description;
    meta.step = step;
    meta.epoch = config_.epochs;
    meta.training = {{"config", run_config},
                     {"total_steps", total_steps},
                     {"final_loss", summary.last_loss},
                     {"windows_per_s", summary.windows_per_second},
                     {"seconds", std::chrono::duration<double>(Clock::now() - run_start).count()}};
    CheckpointWriteOptions write;
    write.float16 = config_.float16_export;
    SaveCheckpoint(model_path(), model_, meta, write);
    summary.model_path = model_path();
  }
  return summary;
}

}  // namespace sage
