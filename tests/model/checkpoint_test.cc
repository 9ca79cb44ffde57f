#include "sage_core/model/checkpoint.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "model_test_util.h"
#include "sage_core/model/model_config.h"
#include "sage_core/model/model_error.h"
#include "sage_core/model/synthetic_windows.h"

namespace sage {
namespace {

namespace fs = std::filesystem;
using testing::SmallConfig;

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sage_ckpt_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    torch::manual_seed(31);
    ModelConfig c = SmallConfig();
    c.norm.velocity_scale = 0.73;
    c.encoder.goal_input = "local";
    model_ = SageModel(c);
    SyntheticOptions options;
    options.num_windows = 3;
    windows_ = MakeSyntheticWindows(options);
  }
  void TearDown() override { fs::remove_all(dir_); }

  torch::Tensor Loss(SageModel& model) {
    torch::NoGradGuard no_grad;
    const SceneBatch batch =
        BuildSceneBatch({&windows_[0], &windows_[1], &windows_[2]}, model->config());
    torch::manual_seed(5);
    const torch::Tensor level = torch::tensor({3, 50, 100}, torch::kInt64);
    const torch::Tensor noise = torch::randn(batch.target.sizes());
    return model->DiffusionLoss(batch, level, noise);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string Read(const std::string& path) const {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  void Write(const std::string& path, const std::string& bytes) const {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  // The error message of loading `path`, empty when it loads.
  static std::string LoadError(const std::string& path) {
    try {
      LoadCheckpoint(path);
    } catch (const ModelError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
  SageModel model_{nullptr};
  std::vector<SceneWindow> windows_;
};

TEST_F(CheckpointTest, RoundTripReproducesOutputsExactly) {
  CheckpointMeta meta;
  meta.data_hash = "abc";
  meta.step = 17;
  meta.epoch = 2;
  SaveCheckpoint(Path("m.ckpt"), model_, meta);
  LoadedCheckpoint loaded = LoadCheckpoint(Path("m.ckpt"));
  EXPECT_EQ(loaded.meta.step, 17);
  EXPECT_EQ(loaded.meta.epoch, 2);
  EXPECT_EQ(loaded.meta.data_hash, "abc");
  EXPECT_EQ(loaded.meta.parameter_count, model_->ParameterCount());
  EXPECT_FALSE(loaded.meta.git_revision.empty());
  EXPECT_DOUBLE_EQ(loaded.config.norm.velocity_scale, 0.73);
  EXPECT_EQ(loaded.config.encoder.goal_input, "local");
  EXPECT_TRUE(torch::equal(Loss(model_), Loss(loaded.model)));
  for (const auto& p : model_->named_parameters()) {
    EXPECT_TRUE(torch::equal(p.value(), loaded.model->named_parameters()[p.key()])) << p.key();
  }
}

TEST(ModelConfigTest, GoalInputDefaultsToFinalAndRejectsOtherValues) {
  // Checkpoints written before the field existed were trained on the final goal.
  EXPECT_EQ(ModelConfigFromJson(nlohmann::json::object(), "old.ckpt").encoder.goal_input, "final");
  EXPECT_EQ(ModelConfigFromJson({{"encoder", {{"goal_input", "local"}}}}, "c").encoder.goal_input,
            "local");
  try {
    ModelConfigFromJson({{"encoder", {{"goal_input", "far"}}}}, "c.json");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()),
              "c.json: encoder.goal_input: is 'far', must be final or local");
  }
}

TEST_F(CheckpointTest, Float16StorageIsSmallerAndClose) {
  SaveCheckpoint(Path("f32.ckpt"), model_, {});
  CheckpointWriteOptions half;
  half.float16 = true;
  SaveCheckpoint(Path("f16.ckpt"), model_, {}, half);
  EXPECT_LT(fs::file_size(Path("f16.ckpt")), 0.7 * fs::file_size(Path("f32.ckpt")));
  LoadedCheckpoint loaded = LoadCheckpoint(Path("f16.ckpt"));
  EXPECT_EQ(loaded.weights_dtype, "float16");
  EXPECT_NEAR(Loss(loaded.model).item<double>(), Loss(model_).item<double>(), 1e-2);
}

TEST_F(CheckpointTest, CorruptTruncatedMissingAndMismatchedFilesGiveOneLineErrors) {
  SaveCheckpoint(Path("good.ckpt"), model_, {});
  const std::string good = Read(Path("good.ckpt"));

  EXPECT_NE(LoadError(Path("absent.ckpt")).find("cannot open file"), std::string::npos);

  Write(Path("trunc.ckpt"), good.substr(0, good.size() - 100));
  const std::string trunc = LoadError(Path("trunc.ckpt"));
  EXPECT_NE(trunc.find("trunc.ckpt: truncated"), std::string::npos) << trunc;

  std::string flipped = good;
  flipped[flipped.size() - 500] ^= 0x5a;
  Write(Path("flip.ckpt"), flipped);
  const std::string flip = LoadError(Path("flip.ckpt"));
  EXPECT_NE(flip.find("blob 'weights' fails its SHA-256 check"), std::string::npos) << flip;

  Write(Path("magic.ckpt"), "PK\x03\x04 not ours");
  EXPECT_NE(LoadError(Path("magic.ckpt")).find("not a SAGE checkpoint"), std::string::npos);

  // A header that claims a narrower denoiser than the stored tensors.
  const size_t first = good.find('\n'), second = good.find('\n', first + 1);
  nlohmann::json header = nlohmann::json::parse(good.substr(first + 1, second - first - 1));
  ModelConfig narrow = SmallConfig();
  narrow.denoiser.d = 16;
  header["model"]["denoiser"]["d"] = 16;
  header["parameter_count"] = SageModel(narrow)->ParameterCount();
  Write(Path("shape.ckpt"), good.substr(0, first + 1) + header.dump() + good.substr(second));
  const std::string shape = LoadError(Path("shape.ckpt"));
  EXPECT_NE(shape.find("shape.ckpt: tensor 'denoiser."), std::string::npos) << shape;
  EXPECT_NE(shape.find("the model expects [16"), std::string::npos) << shape;

  header["model"]["denoiser"]["d"] = "wide";
  Write(Path("type.ckpt"), good.substr(0, first + 1) + header.dump() + good.substr(second));
  const std::string type = LoadError(Path("type.ckpt"));
  EXPECT_NE(type.find("denoiser.d: expected an integer, got a string"), std::string::npos) << type;
  for (const std::string& message : {trunc, flip, shape, type}) {
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
}

// Numbers in the header are checked before they are used: no overflowing bounds check, no model
// built (allocated) for a config the file cannot hold.
TEST_F(CheckpointTest, HeaderNumbersAreCheckedBeforeAnythingIsAllocated) {
  SaveCheckpoint(Path("good.ckpt"), model_, {});
  const std::string good = Read(Path("good.ckpt"));
  const size_t first = good.find('\n'), second = good.find('\n', first + 1);
  const nlohmann::json original = nlohmann::json::parse(good.substr(first + 1, second - first - 1));
  auto error_with = [&](const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json header = original;
    edit(header);
    Write(Path(name), good.substr(0, first + 1) + header.dump() + good.substr(second));
    const std::string message = LoadError(Path(name));
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find(name), std::string::npos) << message;
    return message;
  };
  // offset + size wraps around int64 without the overflow-safe comparison.
  const std::string wrap = error_with("wrap.ckpt", [](nlohmann::json& h) {
    h["weights"]["offset"] = INT64_MAX;
    h["weights"]["size"] = INT64_MAX;
  });
  EXPECT_NE(wrap.find("truncated: blob 'weights' needs"), std::string::npos) << wrap;
  const std::string late = error_with("late.ckpt", [](nlohmann::json& h) {
    h["weights"]["offset"] = INT64_MAX - 3;
    h["weights"]["size"] = 10;
  });
  EXPECT_NE(late.find("truncated"), std::string::npos) << late;
  // A 4096-wide, 32-layer denoiser (about 20 billion parameters, 80 GB) must be refused from the
  // header: its claimed count cannot fit the weights blob ...
  const std::string huge_count = error_with("huge_count.ckpt", [](nlohmann::json& h) {
    h["model"]["denoiser"]["d"] = 4096;
    h["model"]["denoiser"]["layers"] = 32;
    h["parameter_count"] = int64_t{20'000'000'000};
  });
  EXPECT_NE(huge_count.find("parameter_count: 20000000000 float32 parameters do not fit"),
            std::string::npos)
      << huge_count;
  // ... and when the count is left small, the config's own size gives it away.
  const std::string huge_config = error_with("huge_config.ckpt", [](nlohmann::json& h) {
    h["model"]["denoiser"]["d"] = 4096;
    h["model"]["denoiser"]["layers"] = 32;
  });
  EXPECT_NE(huge_config.find("but the model of its config has at least"), std::string::npos)
      << huge_config;
}

TEST(ParameterCountLowerBoundTest, IsJustBelowTheBuiltModelsCount) {
  ModelConfig shipped;  // SPEC widths, the shipped checkpoints' shape
  shipped.encoder.d = 128;
  ModelConfig homogeneous = SmallConfig();
  homogeneous.encoder.homogeneous = true;
  homogeneous.encoder.r2r_edges = false;
  for (const ModelConfig& config : {SmallConfig(), ModelConfig(), shipped, homogeneous}) {
    const int64_t built = SageModel(config)->ParameterCount();
    const int64_t bound = ParameterCountLowerBound(config);
    EXPECT_LE(bound, built);
    EXPECT_GE(bound, 0.9 * built) << "encoder d " << config.encoder.d;
  }
}

}  // namespace
}  // namespace sage
