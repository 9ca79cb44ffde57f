// sage_generate: controlled-simulation episodes (the paper's controlled and SocialGym-style
// sets) as a JSON-lines file of scenarios, optionally also as scenario files for the harness.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "common/command_line.h"
#include "common/duration_text.h"
#include "common/input_error.h"
#include "common/output_folder.h"
#include "sage_core/sim/episode_generator.h"
#include "world/scenario.h"

namespace {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "3" or "1-20".
std::pair<int, int> ParseRange(const std::string& text, const std::string& option) {
  const auto dash = text.find('-');
  try {
    size_t used = 0;
    if (dash == std::string::npos) {
      const int n = std::stoi(text, &used);
      if (used != text.size()) throw std::invalid_argument(text);
      return {n, n};
    }
    const std::string a = text.substr(0, dash), b = text.substr(dash + 1);
    const int lo = std::stoi(a, &used);
    if (used != a.size()) throw std::invalid_argument(text);
    const int hi = std::stoi(b, &used);
    if (used != b.size()) throw std::invalid_argument(text);
    return {lo, hi};
  } catch (const std::logic_error&) {
    throw UsageError(option + ": '" + text + "' is not a count N or a range LO-HI");
  }
}

std::array<double, 3> ParseMix(const std::string& text) {
  std::array<double, 3> mix{};
  std::stringstream in(text);
  std::string item;
  int n = 0;
  while (std::getline(in, item, ',')) {
    if (n >= 3) throw UsageError("--role-mix: expected three shares PHA,HNAA,SSAA");
    try {
      size_t used = 0;
      mix[n] = std::stod(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::logic_error&) {
      throw UsageError("--role-mix: '" + item + "' is not a number");
    }
    ++n;
  }
  if (n != 3) throw UsageError("--role-mix: expected three shares PHA,HNAA,SSAA");
  return mix;
}

int Run(int argc, char** argv) {
  CLI::App app{
      "Generates controlled-simulation episodes: robots with conflicting waypoints among\n"
      "pedestrians, cyclists and vehicles driven by the role-aware social force, recorded at\n"
      "0.4 s. Writes <out>/<set>_<split>_seed<S>.jsonl (one scenario per line) and a summary."};
  std::string set_name = "controlled", split_name = "train", robots = "3", out_dir;
  std::string role_mix = "0.7,0.2,0.1";
  int episodes = -1, entities = 50, steps = 20, scenario_files = 0;
  uint64_t seed = 0;
  bool quiet = false;
  app.add_option("--set", set_name,
                 "controlled (open, crossing, corridor, bottleneck, "
                 "intersection) or socialgym (doorway, hallway, intersection, "
                 "roundabout, open-crowd)")
      ->check(CLI::IsMember({"controlled", "socialgym"}))
      ->capture_default_str();
  app.add_option("--split", split_name, "train or test (disjoint seed streams)")
      ->check(CLI::IsMember({"train", "test"}))
      ->capture_default_str();
  app.add_option("--episodes", episodes, "number of episodes (default 8192 train, 1024 test)")
      ->check(CLI::Range(1, 10000000));
  app.add_option("--seed", seed, "seed of the episode stream")
      ->check(sage::Seed())
      ->capture_default_str();
  app.add_option("--robots", robots, "robots per episode: N or a range LO-HI")
      ->capture_default_str();
  app.add_option("--entities", entities,
                 "entities per episode (fewer where a layout's density "
                 "cap binds)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app.add_option("--role-mix", role_mix, "shares of PHA,HNAA,SSAA")->capture_default_str();
  app.add_option("--steps", steps, "recorded points per episode at 0.4 s (20 = T_obs + T_pred)")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  app.add_option("--out", out_dir, "output folder (created if missing)")->required();
  app.add_option("--scenario-files", scenario_files,
                 "also write the first K episodes as <out>/scenarios/<name>.json")
      ->check(CLI::Range(0, 10000000))
      ->capture_default_str();
  app.add_flag("--quiet", quiet, "no progress lines");
  if (const std::optional<int> status = sage::ParseCommandLine(app, argc, argv)) return *status;

  sage::EpisodeGeneratorConfig config;
  config.set = *sage::ParseEpisodeSet(set_name);
  config.split = *sage::ParseEpisodeSplit(split_name);
  config.seed = seed;
  std::tie(config.min_robots, config.max_robots) = ParseRange(robots, "--robots");
  config.entities = entities;
  config.role_mix = ParseMix(role_mix);
  config.steps = steps;
  if (episodes < 0) episodes = sage::DefaultEpisodeCount(config.split);
  try {
    sage::ValidateEpisodeGeneratorConfig(config);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const sage::EpisodeGenerator generator(config);

  namespace fs = std::filesystem;
  sage::CreateOutputFolder(out_dir, "--out");
  if (scenario_files > 0)
    sage::CreateOutputFolder((fs::path(out_dir) / "scenarios").string(), "--out");
  const std::string stem = set_name + "_" + split_name + "_seed" + std::to_string(seed);
  const fs::path final_path = fs::path(out_dir) / (stem + ".jsonl");
  const fs::path temp_path = fs::path(out_dir) / ("." + stem + ".jsonl.tmp");
  std::ofstream out(temp_path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(temp_path.string() + ": cannot write");

  std::map<std::string, int> per_layout;
  std::map<std::string, std::array<long, 3>> roles_per_layout;
  long robots_total = 0;
  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  try {
    for (int i = 0; i < episodes; ++i) {
      const sage::Scenario s = generator.Generate(static_cast<uint64_t>(i));
      out << sage::EpisodeJsonLine(s) << '\n';
      if (!out) throw std::runtime_error(temp_path.string() + ": write failed");
      if (i < scenario_files) {
        sage::SaveScenario(s, (fs::path(out_dir) / "scenarios" / (s.name + ".json")).string());
      }
      const std::string layout(sage::LayoutName(s.layout.type));
      ++per_layout[layout];
      auto& roles = roles_per_layout[layout];
      for (const auto& e : s.entities) ++roles[sage::RoleId(e.role)];
      robots_total += static_cast<long>(s.robots.size());
      const auto now = std::chrono::steady_clock::now();
      if (!quiet && (now - last_report > std::chrono::seconds(2) || i + 1 == episodes)) {
        last_report = now;
        const double elapsed = std::chrono::duration<double>(now - start).count();
        const double rate = (i + 1) / std::max(elapsed, 1e-9);
        std::cerr << "sage_generate: " << (i + 1) << "/" << episodes << " episodes, "
                  << std::lround(rate) << " episodes/s, ETA "
                  << sage::DurationText((episodes - i - 1) / rate) << std::endl;
      }
    }
    out.close();
    if (!out) throw std::runtime_error(temp_path.string() + ": write failed");
    fs::rename(temp_path, final_path);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temp_path, ignored);
    throw;
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::ordered_json summary;
  summary["file"] = final_path.filename().string();
  summary["set"] = set_name;
  summary["split"] = split_name;
  summary["seed"] = seed;
  summary["episodes"] = episodes;
  summary["robots"] = robots;
  summary["entities_requested"] = entities;
  summary["role_mix"] = config.role_mix;
  summary["steps"] = steps;
  summary["robots_total"] = robots_total;
  for (const auto& [layout, count] : per_layout) {
    const auto& r = roles_per_layout[layout];
    summary["layouts"][layout] = {{"episodes", count},
                                  {"mean_entities", double(r[0] + r[1] + r[2]) / count},
                                  {"PHA", r[0]},
                                  {"HNAA", r[1]},
                                  {"SSAA", r[2]}};
  }
  sage::WriteFileAtomically((fs::path(out_dir) / (stem + ".summary.json")).string(),
                            summary.dump(2) + "\n");

  std::cout << "wrote " << final_path.string() << ": " << episodes << " episodes in "
            << sage::DurationText(elapsed) << " ("
            << std::lround(episodes / std::max(elapsed, 1e-9)) << " episodes/s)\n";
  for (const auto& [layout, count] : per_layout) {
    const auto& r = roles_per_layout[layout];
    std::printf("  %-13s %6d episodes, %.1f entities each (PHA %ld, HNAA %ld, SSAA %ld)\n",
                layout.c_str(), count, double(r[0] + r[1] + r[2]) / count, r[0], r[1], r[2]);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "sage_generate: " << e.what() << "\n";
    return 2;
  } catch (const sage::InputError& e) {
    std::cerr << "sage_generate: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sage_generate: " << e.what() << "\n";
    return 1;
  }
}
