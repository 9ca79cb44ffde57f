// sage_build_scene: writes the MuJoCo MJCF scene of a scenario file (or, with --robot-model, the
// stand-alone robot model of mjcf/robot.xml). Bad input: one line on stderr and exit code 2.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "common/atomic_file.h"
#include "common/command_line.h"
#include "mjcf/scene_builder.h"
#include "world/scenario.h"

namespace {

constexpr int kBadInput = 2;
constexpr int kFailure = 1;

// "WxH" with both sides in 1..16384; nullopt otherwise.
std::optional<std::pair<int, int>> ParseSize(const std::string& text) {
  int width = 0, height = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &width, &height, &tail) != 2) return std::nullopt;
  if (width < 1 || height < 1 || width > 16384 || height > 16384) return std::nullopt;
  return std::make_pair(width, height);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Builds the MuJoCo MJCF scene (floor, walls, differential-drive robots, mocap entities, "
      "goal markers, cameras) of a SAGE scenario file; see world/SCENARIO.md."};
  std::string scenario_path, output_path, offscreen = "1280x720";
  bool robot_model = false, no_goal_markers = false;
  app.add_option("scenario", scenario_path, "scenario JSON file (schema sage-scenario/1)");
  app.add_option("-o,--output", output_path, "MJCF file to write (atomically)")->required();
  app.add_option("--offscreen", offscreen,
                 "offscreen framebuffer WxH for EGL recording (<visual><global>)")
      ->capture_default_str();
  app.add_flag("--no-goal-markers", no_goal_markers, "leave out the goal marker sites");
  app.add_flag("--robot-model", robot_model,
               "write the stand-alone robot model (mjcf/robot.xml) instead of a scene");
  if (const std::optional<int> status = sage::ParseCommandLine(app, argc, argv)) return *status;

  const auto size = ParseSize(offscreen);
  if (!size) {
    std::cerr << "sage_build_scene: --offscreen: '" << offscreen
              << "' is not WxH with sides between 1 and 16384\n";
    return kBadInput;
  }
  if (robot_model == !scenario_path.empty()) {
    std::cerr << "sage_build_scene: give either a scenario file or --robot-model (see --help)\n";
    return kBadInput;
  }
  sage::SceneBuildOptions options;
  options.offscreen_width = size->first;
  options.offscreen_height = size->second;
  options.goal_markers = !no_goal_markers;

  std::string xml;
  try {
    if (robot_model) {
      xml = sage::BuildRobotMjcf(sage::RobotModelSpec{}, options);
    } else {
      xml = sage::BuildSceneMjcf(sage::LoadScenario(scenario_path), options);
    }
  } catch (const sage::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "sage_build_scene: " << e.what() << "\n";
    return kFailure;
  }
  try {
    // The output's folder is made, as --out folders are by the other programs.
    const std::filesystem::path parent = std::filesystem::path(output_path).parent_path();
    std::error_code error;
    if (!parent.empty()) std::filesystem::create_directories(parent, error);
    if (error) {
      throw std::runtime_error(parent.string() + ": cannot create the folder: " + error.message());
    }
    sage::WriteFileAtomically(output_path, xml);
  } catch (const std::exception& e) {
    // An output path that cannot be written is bad input, like an unreadable scenario.
    std::cerr << "sage_build_scene: " << e.what() << "\n";
    return kBadInput;
  }
  return 0;
}
