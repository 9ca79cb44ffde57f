// The SAGE training loop (SPEC section 5): AdamW on the masked noise-prediction loss over
// batches of scene windows, seeded data order and noise, JSON-lines log, periodic checkpoints,
// and resumption that continues an interrupted run bit for bit (on CPU, same thread count).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "sage_core/model/model_config.h"
#include "sage_core/model/sage_model.h"
#include "sage_core/model/training_data.h"

namespace sage {

struct TrainConfig {
  std::string name = "sage";
  ModelConfig model;
  DataConfig data;
  int epochs = 1;
  int batch_size = 128;
  double learning_rate = 3e-4;  // constant
  double weight_decay = 1e-4;
  double grad_clip = 1.0;         // global L2 norm bound of the gradient; 0 disables
  uint64_t seed = 1;              // model init, data order (seed, epoch), noise (seed, step)
  bool augment_rotation = false;  // rotate each training scene about its origin at random
  // How augment_rotation turns a scene: "random" (a uniform angle) or "goal" (into the goal frame
  // of one of its robots, chosen at random: the frames SagePlannerConfig::frame "goal" samples
  // in, so that a model trained so is used as it was trained).
  std::string augment_frame = "random";
  // Weights to start from (fine-tuning) instead of a seeded initialisation. Its model config,
  // normalisation included, replaces `model`; the optimizer starts afresh.
  std::string init_checkpoint;
  // Weight of a robot's loss entries against an entity's (SageModelImpl::DiffusionLoss); 1 is
  // the paper's plain mean.
  double robot_loss_weight = 1.0;
  // Set model.norm.velocity_scale to the RMS of the training targets' velocity components and
  // model.norm.sample_clip to clamp(1.25 max |component| / scale, 4, 20).
  bool normalise_from_data = true;
  int64_t checkpoint_every = 500;  // steps
  int64_t log_every = 20;          // steps per log record and progress line
  bool float16_export = false;     // model.ckpt weights in float16
};

nlohmann::json ToJson(const TrainConfig& config);
// `what` names the config file in errors.
TrainConfig TrainConfigFromJson(const nlohmann::json& json, const std::string& what);

// The angles (rad) by which the training batch of `windows` at the step with seed `step_seed` is
// rotated: empty without augment_rotation.
std::vector<double> AugmentationAngles(const std::vector<const SceneWindow*>& windows,
                                       const TrainConfig& config, uint64_t step_seed);

struct VelocityStatistics {
  double rms = 0.0;      // over every valid future velocity component (m/s)
  double max_abs = 0.0;  // largest |component| (m/s)
  int64_t count = 0;     // components
};
VelocityStatistics ComputeVelocityStatistics(const std::vector<SceneWindow>& windows,
                                             const ModelConfig& config);

struct TrainRunOptions {
  bool resume = true;             // continue from <out_dir>/checkpoint.ckpt when it exists
  int64_t stop_after_steps = -1;  // stop (checkpointed) once this many steps are done
  std::ostream* progress = nullptr;
};

struct TrainSummary {
  int64_t steps = 0;  // total optimizer steps done
  int64_t steps_this_run = 0;
  bool resumed = false;
  bool finished = false;            // all epochs done
  double last_loss = 0.0;           // mean loss of the last log interval
  double windows_per_second = 0.0;  // this run, excluding checkpoint writes
  std::string checkpoint_path;
  std::string model_path;  // when finished
};

class Trainer {
 public:
  // `data` must outlive the trainer. Writes into out_dir (created).
  Trainer(TrainConfig config, const TrainingData& data, std::string out_dir);

  TrainSummary Run(const TrainRunOptions& options = {});

  SageModel& model() { return model_; }
  // The model config in use (normalisation from data or the checkpoint).
  const ModelConfig& model_config() const { return model_config_; }
  std::string checkpoint_path() const;
  std::string log_path() const;
  std::string model_path() const;

  // Batch order of an epoch: a permutation of 0..n-1 by (seed, epoch).
  static std::vector<int64_t> EpochOrder(int64_t n, uint64_t seed, int64_t epoch);
  static uint64_t StepSeed(uint64_t seed, int64_t step);

 private:
  TrainConfig config_;
  const TrainingData& data_;
  std::string out_dir_;
  ModelConfig model_config_;
  SageModel model_{nullptr};
  SageModel init_model_{nullptr};  // TrainConfig::init_checkpoint's weights, when set
  std::string init_sha256_;
};

}  // namespace sage
