// sage_train: trains SAGE (HGT encoder + joint denoiser) from a JSON config on synthetic,
// ETH/UCY/SDD or controlled-simulation windows; resumes an interrupted run from its last
// checkpoint. Usage: sage_train --config experiments/configs/train_eth_ucy_zara1.json --out DIR
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <optional>

#include "common/command_line.h"
#include "common/git_revision.h"
#include "common/json_reader.h"
#include "common/output_folder.h"
#include "sage_core/model/checkpoint.h"
#include "sage_core/model/model_error.h"
#include "sage_core/model/trainer.h"
#include "sage_core/runtime.h"

#if __has_include("sage_core/sim/episode_generator.h") && \
                  __has_include("sage_core/sim/scenario_windows.h")
#include "sage_core/sim/episode_generator.h"
#include "sage_core/sim/scenario_windows.h"
#define SAGE_TRAIN_HAS_SIM 1
#endif

namespace {

#ifdef SAGE_TRAIN_HAS_SIM
// Episodes 0 .. episodes-1 of the controlled-simulation generator, cut into windows.
std::vector<sage::SceneWindow> SimWindows(const sage::DataConfig& c, std::string& description) {
  sage::EpisodeGeneratorConfig episodes;
  const auto set = sage::ParseEpisodeSet(c.episode_set);
  if (!set) throw sage::ModelError("data.episode_set: unknown set '" + c.episode_set + "'");
  const auto split = sage::ParseEpisodeSplit(c.episode_split);
  if (!split) throw sage::ModelError("data.episode_split: unknown split '" + c.episode_split + "'");
  episodes.set = *set;
  episodes.split = *split;
  episodes.seed = c.episode_seed;
  episodes.min_robots = c.min_robots;
  episodes.max_robots = c.max_robots;
  episodes.entities = c.entities;
  episodes.steps = c.episode_steps;
  sage::ValidateEpisodeGeneratorConfig(episodes);
  const sage::EpisodeGenerator generator(episodes);
  sage::ScenarioWindowOptions options;
  options.stride = c.window_stride;
  options.first_step = c.window_first_step;
  options.max_entities = c.window_max_entities;
  std::vector<sage::SceneWindow> windows;
  for (int i = 0; i < c.episodes; ++i) {
    for (sage::SceneWindow& w : sage::ScenarioWindows(generator.Generate(i), options)) {
      windows.push_back(std::move(w));
    }
    if ((i + 1) % 1024 == 0)
      std::cerr << "data: generated " << i + 1 << "/" << c.episodes << " episodes\n";
  }
  description = "sim/" + c.episode_set + "/" + c.episode_split + " episodes 0.." +
                std::to_string(c.episodes - 1) + " seed " + std::to_string(c.episode_seed) +
                " robots " + std::to_string(c.min_robots) + ".." + std::to_string(c.max_robots) +
                " entities " + std::to_string(c.entities) + ", " + std::to_string(c.episode_steps) +
                " steps, windows from step " + std::to_string(c.window_first_step) + " every " +
                std::to_string(c.window_stride);
  return windows;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Train SAGE from a JSON config (experiments/configs/train_*.json)."};
  std::string config_path, out_dir, data_root;
  int threads = 0, epochs = 0;
  int64_t stop_after = -1;
  bool no_resume = false;
  app.add_option("--config", config_path, "training config JSON")->required();
  app.add_option("--out", out_dir, "run directory (checkpoint.ckpt, model.ckpt, train_log.jsonl)")
      ->required();
  app.add_option("--threads", threads, "CPU threads for LibTorch and OpenBLAS (0: all cores)")
      ->check(sage::ThreadCount());
  app.add_option("--data-root", data_root, "overrides data.data_root");
  CLI::Option* epochs_option =
      app.add_option("--epochs", epochs, "overrides epochs")->check(CLI::Range(1, 1000000));
  app.add_option("--stop-after-steps", stop_after, "stop (checkpointed) after this many steps")
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 40));
  app.add_flag("--no-resume", no_resume,
               "start afresh even when the run directory has a checkpoint");
  std::string export_path;
  app.add_option("--export", export_path,
                 "write the run's weights so far (<out>/checkpoint.ckpt, float16 as configured) "
                 "to this file and exit: ships a run stopped before its last epoch");
  if (const std::optional<int> status = sage::ParseCommandLine(app, argc, argv)) return *status;

  try {
    const sage::RuntimeReport runtime = sage::ConfigureRuntime(threads);
    sage::TrainConfig config =
        sage::TrainConfigFromJson(sage::ReadJsonFile(config_path), config_path);
    if (!data_root.empty()) config.data.data_root = data_root;
    if (*epochs_option) config.epochs = epochs;
    std::cerr << "sage_train: " << runtime.summary() << ", git " << sage::GitRevision() << "\n";
    if (!export_path.empty()) {
      // The header keeps the training's own revision, step and epoch: what the file saw.
      const std::string from = (std::filesystem::path(out_dir) / "checkpoint.ckpt").string();
      sage::LoadedCheckpoint run = sage::LoadCheckpoint(from);
      sage::CheckpointWriteOptions write;
      write.float16 = config.float16_export;
      sage::SaveCheckpoint(export_path, run.model, run.meta, write);
      std::cerr << "sage_train: exported step " << run.meta.step << " (epoch " << run.meta.epoch
                << " of " << config.epochs << ") of " << from << " to " << export_path << "\n";
      return 0;
    }
    // Before the data: generating or loading it takes minutes.
    sage::CreateOutputFolder(out_dir, "--out");
    sage::SimWindowSource sim;
#ifdef SAGE_TRAIN_HAS_SIM
    sim = SimWindows;
#endif
    const sage::TrainingData data = sage::LoadTrainingData(config.data, &std::cerr, sim);
    std::cerr << "data: " << data.description << ", sha256 " << data.hash.substr(0, 16) << "\n";
    sage::Trainer trainer(config, data, out_dir);
    const sage::ModelConfig& m = trainer.model_config();
    std::cerr << "model: velocity_scale " << m.norm.velocity_scale << " m/s, sample_clip "
              << m.norm.sample_clip << ", parameters " << sage::SageModel(m)->ParameterCount()
              << "\n";
    sage::TrainRunOptions options;
    options.resume = !no_resume;
    options.stop_after_steps = stop_after;
    options.progress = &std::cerr;
    const sage::TrainSummary summary = trainer.Run(options);
    std::cerr << "sage_train: " << (summary.resumed ? "resumed, " : "") << summary.steps
              << " steps (" << summary.steps_this_run << " this run), last loss "
              << summary.last_loss << ", " << summary.windows_per_second << " windows/s"
              << (summary.finished ? ", model " + summary.model_path : ", not finished") << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::string message = e.what();
    std::cerr << "sage_train: " << message.substr(0, message.find('\n')) << "\n";
    return 2;
  }
}
