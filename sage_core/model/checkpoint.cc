#include "sage_core/model/checkpoint.h"

#include <fstream>
#include <sstream>

#include "common/atomic_file.h"
#include "common/git_revision.h"
#include "common/hash.h"
#include "common/input_error.h"
#include "common/input_file.h"
#include "common/json_reader.h"
#include "sage_core/model/model_error.h"

namespace sage {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw ModelError("checkpoint " + path + ": " + what);
}

std::string ShapeText(const torch::Tensor& t) {
  std::ostringstream s;
  s << t.sizes();
  return s.str();
}

std::string ArchiveBytes(torch::serialize::OutputArchive& archive) {
  std::ostringstream stream(std::ios::binary);
  archive.save_to(stream);
  return stream.str();
}

nlohmann::json BlobEntry(int64_t offset, const std::string& bytes) {
  return {{"offset", offset},
          {"size", static_cast<int64_t>(bytes.size())},
          {"sha256", Sha256Hex(bytes)}};
}

// The bytes of blob `name` from `body`, after checking bounds and digest.
std::string ReadBlob(const std::string& path, const nlohmann::json& header, const std::string& name,
                     const std::string& body) {
  JsonFields root(header, "checkpoint " + path, "");
  for (const char* key : {"format", "model", "parameter_count", "git_revision", "data_hash",
                          "data_description", "training", "weights", "optimizer"}) {
    root.Accept(key);
  }
  JsonFields blob(root.Object(name, true), "checkpoint " + path, name);
  int64_t offset = 0, size = 0;
  std::string sha;
  blob.Int64("offset", offset, 0, INT64_MAX, true);
  blob.Int64("size", size, 0, INT64_MAX, true);
  blob.String("sha256", sha, true);
  blob.Accept("dtype");
  // offset + size could overflow: compare each against what is left.
  const int64_t available = static_cast<int64_t>(body.size());
  if (size > available || offset > available - size) {
    Fail(path, "truncated: blob '" + name + "' needs " + std::to_string(size) +
                   " bytes from offset " + std::to_string(offset) +
                   " after the header, the file has " + std::to_string(available));
  }
  std::string bytes = body.substr(offset, size);
  if (Sha256Hex(bytes) != sha) Fail(path, "blob '" + name + "' fails its SHA-256 check (corrupt)");
  return bytes;
}

}  // namespace

void SaveCheckpoint(const std::string& path, SageModel& model, CheckpointMeta meta,
                    const CheckpointWriteOptions& options) {
  if (meta.git_revision.empty()) meta.git_revision = GitRevision();
  meta.parameter_count = model->ParameterCount();
  torch::NoGradGuard no_grad;
  torch::serialize::OutputArchive weights_archive;
  for (const auto& item : model->named_parameters()) {
    torch::Tensor t = item.value().detach().to(torch::kCPU);
    weights_archive.write(item.key(), options.float16 ? t.to(torch::kHalf) : t.clone());
  }
  for (const auto& item : model->named_buffers()) {
    weights_archive.write(item.key(), item.value().detach().to(torch::kCPU).clone(), true);
  }
  const std::string weights = ArchiveBytes(weights_archive);
  std::string optimizer;
  if (options.optimizer != nullptr) {
    torch::serialize::OutputArchive optimizer_archive;
    options.optimizer->save(optimizer_archive);
    optimizer = ArchiveBytes(optimizer_archive);
  }
  nlohmann::json header;
  header["format"] = "sage-checkpoint";
  header["model"] = ToJson(model->config());
  header["parameter_count"] = meta.parameter_count;
  header["git_revision"] = meta.git_revision;
  header["data_hash"] = meta.data_hash;
  header["data_description"] = meta.data_description;
  header["training"] = {
      {"step", meta.step},
      {"epoch", meta.epoch},
      {"batch_in_epoch", meta.batch_in_epoch},
      {"run", meta.training.is_null() ? nlohmann::json::object() : meta.training}};
  header["weights"] = BlobEntry(0, weights);
  header["weights"]["dtype"] = options.float16 ? "float16" : "float32";
  header["optimizer"] = optimizer.empty()
                            ? nlohmann::json(nullptr)
                            : BlobEntry(static_cast<int64_t>(weights.size()), optimizer);
  std::string file = std::string(kCheckpointMagic) + "\n" + header.dump() + "\n";
  file += weights;
  file += optimizer;
  WriteFileAtomically(path, file);
}

namespace {

LoadedCheckpoint ReadCheckpoint(const std::string& path) {
  try {
    CheckInputFile(path, kMaxDataInputBytes);
  } catch (const InputError& e) {
    Fail(path, std::string(e.what()).substr(path.size() + 2));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string file = buffer.str();
  const std::string magic = std::string(kCheckpointMagic) + "\n";
  if (file.compare(0, magic.size(), magic) != 0) {
    Fail(path, "not a SAGE checkpoint (first line is not '" + std::string(kCheckpointMagic) + "')");
  }
  const size_t header_end = file.find('\n', magic.size());
  if (header_end == std::string::npos) Fail(path, "truncated: the header line has no end");
  LoadedCheckpoint out;
  try {
    out.header = nlohmann::json::parse(file.substr(magic.size(), header_end - magic.size()));
  } catch (const nlohmann::json::exception&) {
    Fail(path, "the header is not valid JSON");
  }
  if (!out.header.is_object()) Fail(path, "the header is not a JSON object");
  const std::string body = file.substr(header_end + 1);
  const std::string what = "checkpoint " + path;
  JsonFields root(out.header, what, "");
  std::string format;
  root.String("format", format, true);
  if (format != "sage-checkpoint") {
    Fail(path, "format: unknown format '" + format + "' (expected sage-checkpoint)");
  }
  out.config = ModelConfigFromJson(root.Object("model", true), what + " (model)");
  root.String("git_revision", out.meta.git_revision);
  root.String("data_hash", out.meta.data_hash);
  root.String("data_description", out.meta.data_description);
  root.Int64("parameter_count", out.meta.parameter_count, 0, INT64_MAX, true);
  {
    JsonFields training(root.Object("training", true), what, "training");
    training.Int64("step", out.meta.step, 0, INT64_MAX, true);
    training.Int64("epoch", out.meta.epoch, 0, INT64_MAX, true);
    training.Int64("batch_in_epoch", out.meta.batch_in_epoch, 0, INT64_MAX, true);
    training.Accept("run");
    out.meta.training = out.header["training"].value("run", nlohmann::json::object());
    training.RejectUnknown();
  }
  const std::string weights = ReadBlob(path, out.header, "weights", body);
  out.weights_dtype = out.header["weights"].value("dtype", "float32");
  if (out.weights_dtype != "float32" && out.weights_dtype != "float16") {
    Fail(path,
         "weights.dtype: unknown dtype '" + out.weights_dtype + "' (known: float32, float16)");
  }
  if (!out.header["optimizer"].is_null()) {
    out.optimizer_blob = ReadBlob(path, out.header, "optimizer", body);
  }

  // Both checks come before the model is built: the header alone must not make this reader
  // allocate more than the file could hold.
  const int64_t bytes_per_weight = out.weights_dtype == "float16" ? 2 : 4;
  if (out.meta.parameter_count > static_cast<int64_t>(weights.size()) / bytes_per_weight) {
    Fail(path, "parameter_count: " + std::to_string(out.meta.parameter_count) + " " +
                   out.weights_dtype + " parameters do not fit the " +
                   std::to_string(weights.size()) + " bytes of blob 'weights'");
  }
  if (const int64_t least = ParameterCountLowerBound(out.config);
      least > out.meta.parameter_count) {
    Fail(path, "parameter_count: " + std::to_string(out.meta.parameter_count) +
                   ", but the model of its config has at least " + std::to_string(least));
  }
  out.model = SageModel(out.config);
  if (out.model->ParameterCount() != out.meta.parameter_count) {
    Fail(path, "parameter_count: " + std::to_string(out.meta.parameter_count) +
                   ", but the model of its config has " +
                   std::to_string(out.model->ParameterCount()));
  }
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(weights.data(), weights.size());
  } catch (const std::exception&) {
    Fail(path, "blob 'weights' is not a readable tensor archive");
  }
  torch::NoGradGuard no_grad;
  auto load = [&](const std::string& name, torch::Tensor& target, bool is_buffer) {
    torch::Tensor stored;
    bool found = false;
    try {
      found = archive.try_read(name, stored, is_buffer);
    } catch (const std::exception&) {
      Fail(path, "tensor '" + name + "' cannot be read");
    }
    if (!found) Fail(path, "tensor '" + name + "' is missing");
    if (stored.sizes() != target.sizes()) {
      Fail(path, "tensor '" + name + "' has shape " + ShapeText(stored) + ", the model expects " +
                     ShapeText(target));
    }
    target.copy_(stored.to(target.scalar_type()));
  };
  for (auto& item : out.model->named_parameters()) load(item.key(), item.value(), false);
  for (auto& item : out.model->named_buffers()) load(item.key(), item.value(), true);
  const size_t expected = out.model->named_parameters().size() + out.model->named_buffers().size();
  const std::vector<std::string> keys = archive.keys();
  if (keys.size() != expected) {
    for (const std::string& key : keys) {
      if (out.model->named_parameters().find(key) == nullptr &&
          out.model->named_buffers().find(key) == nullptr) {
        Fail(path, "tensor '" + key + "' is not part of the model");
      }
    }
  }
  return out;
}

}  // namespace

LoadedCheckpoint LoadCheckpoint(const std::string& path) {
  return ReadAs<ModelError>([&] { return ReadCheckpoint(path); });
}

void RestoreOptimizer(const LoadedCheckpoint& checkpoint, const std::string& path,
                      torch::optim::Optimizer& optimizer) {
  if (checkpoint.optimizer_blob.empty()) Fail(path, "has no optimizer state (cannot resume)");
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(checkpoint.optimizer_blob.data(), checkpoint.optimizer_blob.size());
    optimizer.load(archive);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    std::string reason = e.what();
    reason = reason.substr(0, reason.find('\n'));
    Fail(path, "optimizer state does not fit the model: " + reason);
  }
}

}  // namespace sage
