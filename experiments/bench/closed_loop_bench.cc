// Speed of the closed loop against MuJoCo's own stepping of the same scene: one 20 s episode of
// a generated controlled test scene (3 robots, up to 50 entities), and raw mj_step on its MJCF.
// Compare BM_ClosedLoop's per-step time with BM_RawStep's from the same run.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include "harness/episode.h"
#include "harness/mujoco_handles.h"
#include "mjcf/scene_builder.h"
#include "sage_core/planners/planner_registry.h"
#include "sage_core/sim/episode_generator.h"

namespace sage {
namespace {

constexpr double kDuration = 20.0;  // s of simulated time, 10 000 physics steps

// Episode `index` of the controlled test stream with 3 robots and 50 entities requested, the
// episodes `sage_generate --set controlled --split test --robots 3 --entities 50` writes:
// 0 open (47 entities), 1 crossing (42), 3 bottleneck (50).
Scenario GeneratedScene(int index) {
  EpisodeGeneratorConfig config;
  config.set = EpisodeSet::kControlled;
  config.split = EpisodeSplit::kTest;
  config.min_robots = config.max_robots = 3;
  config.entities = 50;
  return EpisodeGenerator(config).Generate(static_cast<uint64_t>(index));
}

std::string Label(const Scenario& s) {
  return std::string(LayoutName(s.layout.type)) + ", " + std::to_string(s.robots.size()) +
         " robots, " + std::to_string(s.entities.size()) + " entities";
}

// The whole harness: entity drivers, observer, tracker at 50 Hz, monitors, logs (JSON lines
// and CSV, as sage_run writes them; log_entities off with logs:0), planning every 0.4 s.
// Planner 0 is constant velocity toward the goal (planning costs microseconds: the loop
// "without planning"), 1 Social Force.
void BM_ClosedLoop(benchmark::State& state) {
  const Scenario scenario = GeneratedScene(static_cast<int>(state.range(0)));
  const std::string planner_name = state.range(1) == 0 ? "constant_velocity_goal" : "social_force";
  EpisodeConfig config;
  config.duration = kDuration;
  config.stop_when_done = false;
  config.log_entities = state.range(2) != 0;
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("sage_closed_loop_bench_" + planner_name);
  double physics = 0.0, wall = 0.0;
  long steps = 0;
  for (auto _ : state) {
    const std::unique_ptr<Planner> planner = MakePlanner(planner_name, PlannerOptions{});
    const EpisodeResult result = RunEpisode(scenario, *planner, config, out.string());
    if (result.failed) {
      state.SkipWithError(result.failure.c_str());
      break;
    }
    physics += result.physics_wall_seconds;
    wall += result.wall_seconds;
    steps += result.physics_steps;
  }
  std::filesystem::remove_all(out);
  state.counters["us_per_step"] = 1e6 * wall / static_cast<double>(steps);
  state.counters["mj_step_us_per_step"] = 1e6 * physics / static_cast<double>(steps);
  state.counters["real_time_x"] = kDuration * static_cast<double>(state.iterations()) / wall;
  state.SetLabel(Label(scenario) + ", " + planner_name);
}
BENCHMARK(BM_ClosedLoop)
    ->ArgNames({"scene", "planner", "entity_logs"})
    ->Args({3, 0, 1})
    ->Args({3, 1, 1})
    ->Args({3, 0, 0})
    ->Args({0, 0, 1})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// mj_step alone on the same generated MJCF, entities standing where they start: what
// `mujoco-testspeed scene.xml 10000 1 0` measures.
void BM_RawStep(benchmark::State& state) {
  const Scenario scenario = GeneratedScene(static_cast<int>(state.range(0)));
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "sage_closed_loop_bench_scene.xml";
  WriteSceneMjcf(scenario, path.string());
  const MjModelPtr model = LoadMjcf(path.string());
  std::filesystem::remove(path);
  const MjDataPtr data = MakeData(*model);
  const long steps = std::lround(kDuration / model->opt.timestep);
  double seconds = 0.0;
  for (auto _ : state) {
    mj_resetData(model.get(), data.get());
    const auto begin = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) mj_step(model.get(), data.get());
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    benchmark::DoNotOptimize(data->qpos[0]);
  }
  const double iterations = static_cast<double>(state.iterations());
  state.counters["us_per_step"] = 1e6 * seconds / (iterations * static_cast<double>(steps));
  state.counters["real_time_x"] = kDuration * iterations / seconds;
  state.SetLabel(Label(scenario));
}
BENCHMARK(BM_RawStep)
    ->ArgName("scene")
    ->Arg(3)
    ->Arg(0)
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace sage

BENCHMARK_MAIN();
