#include "sage_core/model/model_config.h"

#include "common/json_reader.h"
#include "sage_core/model/model_error.h"

namespace sage {

nlohmann::json ToJson(const ModelConfig& c) {
  nlohmann::json j;
  j["encoder"] = {{"d", c.encoder.d},
                  {"heads", c.encoder.heads},
                  {"layers", c.encoder.layers},
                  {"ffn_mult", c.encoder.ffn_mult},
                  {"lstm_hidden", c.encoder.lstm_hidden},
                  {"embed_dim", c.encoder.embed_dim},
                  {"goal_dim", c.encoder.goal_dim},
                  {"homogeneous", c.encoder.homogeneous},
                  {"r2r_edges", c.encoder.r2r_edges},
                  {"goal_input", c.encoder.goal_input}};
  j["denoiser"] = {{"d", c.denoiser.d},
                   {"heads", c.denoiser.heads},
                   {"layers", c.denoiser.layers},
                   {"ffn_mult", c.denoiser.ffn_mult},
                   {"level_embed", c.denoiser.level_embed}};
  j["diffusion"] = {{"steps", c.diffusion.steps},
                    {"schedule", c.diffusion.schedule},
                    {"cosine_offset", c.diffusion.cosine_offset},
                    {"beta_min", c.diffusion.beta_min},
                    {"beta_max", c.diffusion.beta_max}};
  j["perception"] = {{"pha_radius", c.perception.pha_radius},
                     {"speed_horizon", c.perception.speed_horizon},
                     {"walking_speed", c.perception.walking_speed},
                     {"sensing_range", c.perception.sensing_range},
                     {"max_entities", c.perception.max_entities}};
  j["norm"] = {{"position_scale", c.norm.position_scale},
               {"velocity_scale", c.norm.velocity_scale},
               {"geometry_scale", c.norm.geometry_scale},
               {"sample_clip", c.norm.sample_clip}};
  return j;
}

ModelConfig ModelConfigFromJson(const nlohmann::json& json, const std::string& what) {
  ModelConfig c;
  JsonFields root(json, what, "");
  if (const auto& e = root.Object("encoder"); !e.is_null()) {
    JsonFields f(e, what, "encoder");
    f.Int("d", c.encoder.d, 4, 4096);
    f.Int("heads", c.encoder.heads, 1, 64);
    f.Int("layers", c.encoder.layers, 0, 16);
    f.Int("ffn_mult", c.encoder.ffn_mult, 1, 16);
    f.Int("lstm_hidden", c.encoder.lstm_hidden, 1, 4096);
    f.Int("embed_dim", c.encoder.embed_dim, 1, 4096);
    f.Int("goal_dim", c.encoder.goal_dim, 1, 4096);
    f.Bool("homogeneous", c.encoder.homogeneous);
    f.Bool("r2r_edges", c.encoder.r2r_edges);
    f.String("goal_input", c.encoder.goal_input);
    f.RejectUnknown();
  }
  if (const auto& e = root.Object("denoiser"); !e.is_null()) {
    JsonFields f(e, what, "denoiser");
    f.Int("d", c.denoiser.d, 4, 4096);
    f.Int("heads", c.denoiser.heads, 1, 64);
    f.Int("layers", c.denoiser.layers, 1, 32);
    f.Int("ffn_mult", c.denoiser.ffn_mult, 1, 16);
    f.Int("level_embed", c.denoiser.level_embed, 2, 4096);
    f.RejectUnknown();
  }
  if (const auto& e = root.Object("diffusion"); !e.is_null()) {
    JsonFields f(e, what, "diffusion");
    f.Int("steps", c.diffusion.steps, 1, 10000);
    f.String("schedule", c.diffusion.schedule);
    f.Double("cosine_offset", c.diffusion.cosine_offset, 0.0, 1.0);
    f.Double("beta_min", c.diffusion.beta_min, 1e-8, 0.999);
    f.Double("beta_max", c.diffusion.beta_max, 1e-8, 0.999);
    f.RejectUnknown();
  }
  if (const auto& e = root.Object("perception"); !e.is_null()) {
    JsonFields f(e, what, "perception");
    f.Double("pha_radius", c.perception.pha_radius, 0.0, 1e4);
    f.Double("speed_horizon", c.perception.speed_horizon, 0.0, 100.0);
    f.Double("walking_speed", c.perception.walking_speed, 0.0, 100.0);
    f.Double("sensing_range", c.perception.sensing_range, 0.0, 1e4);
    f.Int("max_entities", c.perception.max_entities, 0, 4096);
    f.RejectUnknown();
  }
  if (const auto& e = root.Object("norm"); !e.is_null()) {
    JsonFields f(e, what, "norm");
    f.Double("position_scale", c.norm.position_scale, 1e-6, 1e6);
    f.Double("velocity_scale", c.norm.velocity_scale, 1e-6, 1e6);
    f.Double("geometry_scale", c.norm.geometry_scale, 1e-6, 1e6);
    f.Double("sample_clip", c.norm.sample_clip, 1e-3, 1e6);
    f.RejectUnknown();
  }
  root.RejectUnknown();
  ValidateModelConfig(c, what);
  return c;
}

void ValidateModelConfig(const ModelConfig& c, const std::string& what) {
  auto fail = [&](const std::string& field, const std::string& problem) {
    throw ModelError(what + ": " + field + ": " + problem);
  };
  if (c.encoder.d % c.encoder.heads != 0) fail("encoder.d", "must be divisible by encoder.heads");
  if (c.encoder.goal_input != "final" && c.encoder.goal_input != "local") {
    fail("encoder.goal_input", "is '" + c.encoder.goal_input + "', must be final or local");
  }
  if (c.denoiser.d % c.denoiser.heads != 0) {
    fail("denoiser.d", "must be divisible by denoiser.heads");
  }
  if (c.denoiser.level_embed % 2 != 0) fail("denoiser.level_embed", "must be even");
  if (c.diffusion.schedule != "cosine" && c.diffusion.schedule != "linear") {
    fail("diffusion.schedule", "is '" + c.diffusion.schedule + "', must be cosine or linear");
  }
  if (c.diffusion.schedule == "linear" && c.diffusion.beta_min > c.diffusion.beta_max) {
    fail("diffusion.beta_min", "must not exceed diffusion.beta_max");
  }
}

std::string FirstConfigDifference(const nlohmann::json& a, const nlohmann::json& b,
                                  const std::string& prefix) {
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
      if (!b.contains(it.key())) return name;
      const std::string d = FirstConfigDifference(*it, b.at(it.key()), name);
      if (!d.empty()) return d;
    }
    for (auto it = b.begin(); it != b.end(); ++it) {
      if (!a.contains(it.key())) return prefix.empty() ? it.key() : prefix + "." + it.key();
    }
    return "";
  }
  if (a.is_number() && b.is_number()) {
    return a.get<double>() == b.get<double>() ? "" : (prefix.empty() ? "(value)" : prefix);
  }
  return a == b ? "" : (prefix.empty() ? "(value)" : prefix);
}

}  // namespace sage
