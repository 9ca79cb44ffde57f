// Frames per second of headless episode recording (EGL, MuJoCo offscreen rendering, overlays,
// read-back, H.264 through ffmpeg, PNG) on the 3-robot crossing example with a busy overlay:
// 60 sampled plans, 3 executed plans, 12 social ellipses, trails and goals.
//
// Each iteration records a 3 s clip at 10 fps (30 frames) from a fresh EpisodeRecorder through
// Finish, so ffmpeg's start and drain are part of the cost; threads: RecorderOptions::
// render_threads (0: rendered in Capture). Counters: fps (frames per second of
// wall time) and the share of wall time in each stage.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "harness/recording/episode_recorder.h"
#include "mjcf/scene_builder.h"
#include "world/scenario.h"

namespace sage {
namespace {

constexpr double kFps = 10.0;
constexpr int kFrames = 30;

struct ModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct DataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};

// The crossing scenario's scene and an overlay of the size an episode draws.
struct BenchScene {
  BenchScene() {
    scenario = LoadScenario(std::string(SAGE_SOURCE_DIR) + "/scenarios/crossing.json");
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("sage_record_bench_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    out_dir = dir.string();
    const std::string path = (dir / "crossing.xml").string();
    WriteSceneMjcf(scenario, path);
    char error[1000] = "";
    model.reset(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
    if (model == nullptr) throw std::runtime_error(path + ": " + error);
    data.reset(mj_makeData(model.get()));
    mj_forward(model.get(), data.get());

    overlay.planner = "SAGE (guided)";
    overlay.text = {{"contacts", "0"}, {"margin breaches", "3"}, {"SVR", "0.12"}};
    for (const RobotSpec& robot : scenario.robots) {
      overlay.goals.push_back(robot.goal);
      const Eigen::Vector2d heading(std::cos(robot.yaw), std::sin(robot.yaw));
      for (int k = 0; k < 20; ++k) {
        Polyline sample;
        for (int t = 0; t <= 12; ++t) {
          const double turn = robot.yaw + 0.02 * (k - 10) * t;
          sample.points.push_back(robot.start +
                                  0.45 * t * Eigen::Vector2d(std::cos(turn), std::sin(turn)));
        }
        overlay.sampled_plans.push_back(sample);
      }
      Polyline executed, trail;
      for (int t = 0; t <= 12; ++t) executed.points.push_back(robot.start + 0.45 * t * heading);
      for (int t = 0; t <= 200; ++t) trail.points.push_back(robot.start - 0.05 * t * heading);
      overlay.executed_plans.push_back(executed);
      overlay.robot_trails.push_back(trail);
    }
    for (const EntitySpec& entity : scenario.entities) {
      const EntityPose pose = EntityInitialPose(entity);
      const RoleTraits& traits = TraitsOf(entity.role);
      overlay.ellipses.push_back(
          {pose.position, pose.yaw, traits.sigma_lon, traits.sigma_lat, entity.role});
      Polyline trail;
      const Eigen::Vector2d back(-std::cos(pose.yaw), -std::sin(pose.yaw));
      for (int t = 0; t <= 100; ++t) trail.points.push_back(pose.position + 0.05 * t * back);
      overlay.entity_trails.push_back(trail);
    }
    overlay.highlights.push_back({Highlight::Kind::kMarginBreach, {0.0, 0.0}, 0.0});
  }
  ~BenchScene() { std::filesystem::remove_all(out_dir); }

  Scenario scenario;
  std::string out_dir;
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<mjData, DataDeleter> data;
  OverlayFrame overlay;
};

// CPU seconds of this process (rendering threads included) and of its waited-for children
// (ffmpeg): unlike wall time, these do not grow when other jobs share the cores.
double ProcessCpuSeconds() {
  timespec now;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return now.tv_sec + 1e-9 * now.tv_nsec;
}
double ChildrenCpuSeconds() {
  rusage usage;
  getrusage(RUSAGE_CHILDREN, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

BenchScene& Scene() {
  static BenchScene scene;  // built once: scene building is not what is measured
  return scene;
}

enum Output { kRenderOnly = 0, kMp4 = 1, kMp4AndPng = 2 };
// kFast: no shadows, multisampling or reflections. kDefault: RecorderOptions' defaults (on
// software OpenGL no shadows, multisampling or reflections; on hardware the scene's own). kFull:
// the scene's own quality (shadows with a 4096 map, 4x multisampling, floor reflections).
enum Quality { kFast = 0, kDefault = 1, kFull = 2 };

void BM_Record(benchmark::State& state) {
  BenchScene& scene = Scene();
  const int width = static_cast<int>(state.range(0));
  const int height = static_cast<int>(state.range(1));
  const auto output = static_cast<Output>(state.range(2));
  const auto quality = static_cast<Quality>(state.range(3));
  const int render_threads = static_cast<int>(state.range(4));
  RecorderOptions options;
  options.width = width;
  options.height = height;
  options.fps = kFps;
  options.duration = kFrames / kFps;
  options.render_threads = render_threads;
  if (quality == kFast) {
    options.shadows = 0;
    options.multisamples = 0;
    options.reflections = 0;
  } else if (quality == kFull) {
    options.shadows = RenderSettings::kModelValue;
    options.multisamples = RenderSettings::kModelValue;
    options.shadow_size = RenderSettings::kModelValue;
    options.reflections = RenderSettings::kModelValue;
  }
  if (output != kRenderOnly) options.mp4_path = scene.out_dir + "/bench.mp4";
  if (output == kMp4AndPng) options.png_dir = scene.out_dir + "/frames";

  RecordingStats total;
  double wall = 0.0;
  const double cpu_start = ProcessCpuSeconds();
  const double children_start = ChildrenCpuSeconds();
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    EpisodeRecorder recorder(options);
    for (int i = 0; i < kFrames; ++i) {
      scene.data->time = i / kFps;
      recorder.Capture(scene.model.get(), scene.data.get(), scene.overlay);
    }
    const RecordingStats stats = recorder.Finish();
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    total.frames += stats.frames;
    total.render_seconds += stats.render_seconds;
    total.readback_seconds += stats.readback_seconds;
    total.encode_seconds += stats.encode_seconds;
    total.png_seconds += stats.png_seconds;
    total.dropped_overlay_geoms += stats.dropped_overlay_geoms;
    state.SetLabel(recorder.gl().IsSoftware() ? "software GL" : "hardware GL");
  }
  const double cpu = ProcessCpuSeconds() - cpu_start;
  const double children = ChildrenCpuSeconds() - children_start;
  scene.data->time = 0.0;
  state.counters["cpu_ms_per_frame"] = 1000.0 * cpu / total.frames;
  state.counters["ffmpeg_cpu_ms_per_frame"] = 1000.0 * children / total.frames;
  state.counters["fps"] = total.frames / wall;
  state.counters["render_share"] = total.render_seconds / wall;
  state.counters["readback_share"] = total.readback_seconds / wall;
  state.counters["encode_share"] = total.encode_seconds / wall;
  state.counters["png_share"] = total.png_seconds / wall;
  state.counters["ms_per_frame"] = 1000.0 * wall / total.frames;
  state.counters["dropped_geoms"] = static_cast<double>(total.dropped_overlay_geoms);
}

void Arguments(benchmark::internal::Benchmark* bench) {
  bench->ArgNames({"w", "h", "output", "quality", "threads"});
  for (const auto& [w, h] : {std::pair{640, 480}, {1280, 720}}) {
    for (const int threads : {0, 2}) {
      for (const int output : {kRenderOnly, kMp4, kMp4AndPng}) {
        bench->Args({w, h, output, kFast, threads});
      }
      bench->Args({w, h, kMp4, kDefault, threads});
      bench->Args({w, h, kMp4, kFull, threads});
    }
  }
}

BENCHMARK(BM_Record)->Apply(Arguments)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sage

BENCHMARK_MAIN();
