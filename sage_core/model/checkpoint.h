// SAGE checkpoint files: one file holding a JSON header (model config with its normalisation
// constants, data hash, git revision, training progress, parameter count, blob sizes and
// SHA-256 digests) followed by the weights and, for resuming, the optimizer state, both as
// LibTorch archives. Written atomically; every problem on load is a one-line ModelError.
#pragma once

#include <torch/torch.h>

#include <nlohmann/json.hpp>
#include <string>

#include "sage_core/model/model_config.h"
#include "sage_core/model/sage_model.h"

namespace sage {

// Layout: the line "SAGE-CHECKPOINT 1", one line of header JSON, then the blobs back to back
// (offsets in the header count from the first byte after the header line).
inline constexpr const char* kCheckpointMagic = "SAGE-CHECKPOINT 1";

struct CheckpointMeta {
  std::string data_hash;         // SHA-256 of the training data (see TrainingData::hash)
  std::string data_description;  // e.g. "eth_ucy/zara1/train, 24000 windows"
  std::string git_revision;      // filled by SaveCheckpoint when empty
  int64_t step = 0;              // optimizer steps done
  int64_t epoch = 0;             // epoch in progress (0-based)
  int64_t batch_in_epoch = 0;    // batches of that epoch done
  int64_t parameter_count = 0;   // filled by SaveCheckpoint
  nlohmann::json training;       // the training config and run facts (free form)
};

struct CheckpointWriteOptions {
  bool float16 = false;  // store weights as float16 (shipping); resume needs float32
  torch::optim::Optimizer* optimizer = nullptr;  // stored when given
};

void SaveCheckpoint(const std::string& path, SageModel& model, CheckpointMeta meta,
                    const CheckpointWriteOptions& options = {});

struct LoadedCheckpoint {
  ModelConfig config;
  CheckpointMeta meta;
  SageModel model{nullptr};
  std::string weights_dtype;   // "float32" or "float16"
  std::string optimizer_blob;  // empty when the file has no optimizer state
  nlohmann::json header;
};

// Rebuilds the model from the header config and loads every tensor, checking names and shapes.
LoadedCheckpoint LoadCheckpoint(const std::string& path);

// Restores the optimizer state of a loaded checkpoint into `optimizer` (built over the loaded
// model's parameters); throws when the file has none.
void RestoreOptimizer(const LoadedCheckpoint& checkpoint, const std::string& path,
                      torch::optim::Optimizer& optimizer);

}  // namespace sage
