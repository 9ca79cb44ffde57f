// sage_run: runs one closed-loop embodied episode of a scenario with a chosen planner, or executes
// a plan file open loop, writing scene.xml, log.jsonl, plans.jsonl, events.jsonl and summary.json.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <utility>

#include "common/command_line.h"
#include "common/hash.h"
#include "common/input_error.h"
#include "harness/episode.h"
#include "harness/fixed_plan_planner.h"
#include "harness/mujoco_handles.h"
#include "harness/plan_file.h"
#include "harness/recording_hook.h"
#include "sage_core/model/gemm_precision.h"
#include "sage_core/planners/planner_registry.h"
#include "sage_core/runtime.h"
#include "world/scenario.h"

namespace {

constexpr int kBadInput = 2;
constexpr int kEpisodeFailed = 3;

sage::EntityMotionMode ParseEntityMode(const std::string& name) {
  if (name == "scenario") return sage::EntityMotionMode::kScenario;
  if (name == "replay") return sage::EntityMotionMode::kReplay;
  return sage::EntityMotionMode::kSocialForce;
}

void PrintSummary(const sage::EpisodeResult& r) {
  std::printf("episode: %s%s%s, %.1f s simulated in %.1f s (%.1fx real time), %d plans\n",
              r.failed ? "FAILED" : "completed", r.failed ? ": " : "", r.failure.c_str(),
              r.sim_time, r.wall_seconds, r.sim_time / std::max(r.wall_seconds, 1e-9),
              r.planner.calls);
  if (r.planner.calls > 0) {
    std::printf("planner latency: mean %.1f ms, p95 %.1f ms, max %.1f ms, deadline misses %d\n",
                r.planner.mean_ms, r.planner.p95_ms, r.planner.max_ms, r.planner.deadline_misses);
  }
  std::printf("%-6s %-10s %-8s %-8s %-9s %-8s %-9s %-9s %-8s %-8s\n", "robot", "outcome", "t_goal",
              "t_limit", "contacts", "at_fault", "min_dist", "track_err", "svr", "slip_max");
  for (size_t j = 0; j < r.robots.size(); ++j) {
    const sage::RobotMetrics& m = r.robots[j];
    const std::string outcome =
        std::string(sage::EpisodeOutcomeName(m.outcome)) + (m.stuck ? "*" : "");
    std::printf("%-6zu %-10s %-8.2f %-8.1f %-9d %-8d %-9.3f %-9.3f %-8.3f %-8.3f\n", j,
                outcome.c_str(), m.time_to_goal, m.time_limit,
                m.contacts_entity + m.contacts_robot + m.contacts_wall, m.at_fault(),
                m.min_entity_distance, m.mean_tracking_error, m.svr, m.max_lateral_slip);
  }
  for (size_t j = 0; j < r.plan_check.size(); ++j) {
    const sage::RobotPlanCheck& c = r.plan_check[j];
    std::printf(
        "plan check robot %zu: as planned %s (speed %d, lateral %d, yaw-rate %d of %d steps; max "
        "yaw rate %.2f rad/s); executed speed %d, lateral %d, yaw-rate %d (max yaw rate %.2f, max "
        "slip %.3f m/s)\n",
        j, c.planned.feasible() ? "feasible" : "INFEASIBLE", c.planned.speed, c.planned.lateral,
        c.planned.yaw_rate, c.planned.steps, c.planned.max_yaw_rate, c.executed.speed,
        c.executed.lateral, c.executed.yaw_rate, c.executed.max_yaw_rate, c.executed.max_lateral);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Runs one embodied episode of a scenario in MuJoCo: a planner replans every 0.4 s, a "
      "tracking controller executes its plans on simulated differential-drive robots, monitors "
      "log every kinematic, collision and social violation. With --plan-file, executes that plan "
      "open loop and reports its kinematic feasibility as planned and as executed."};
  std::string scenario_path, out_dir, plan_file, entity_mode = "scenario";
  std::string planner_name = "social_force";
  sage::PlannerOptions options;
  sage::SagePlannerConfig& sage_options = options.sage;
  int threads = 0;
  sage::EpisodeConfig config;
  double physics_hz = 500.0, control_hz = 50.0, duration = 0.0;
  uint64_t seed = 0;
  bool no_stop = false;
  app.add_option("--scenario", scenario_path, "scenario JSON (world/SCENARIO.md)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "output folder")->required();
  app.add_option("--planner", planner_name, "planner")
      ->check(CLI::IsMember(sage::PlannerNames()))
      ->capture_default_str();
  app.add_option("--checkpoint", sage_options.checkpoint, "SAGE checkpoint");
  app.add_option("--plan-file", plan_file, "execute this plan open loop (harness/PLAN_FILE.md)")
      ->check(CLI::ExistingFile);
  app.add_option("--lambda", sage_options.guidance.lambda, "SAGE guidance scale")
      ->capture_default_str();
  app.add_option("--samples", sage_options.num_samples, "SAGE samples per plan")
      ->capture_default_str();
  app.add_option("--stride", sage_options.stride, "SAGE reverse-diffusion stride")
      ->capture_default_str();
  app.add_flag("--two-stage", sage_options.two_stage, "SAGE two-stage variant");
  std::string precision = "float32";
  app.add_option("--precision", precision,
                 "SAGE denoiser projections: float32, or bf16 (faster on CPUs with AMX or "
                 "AVX-512 BF16; float32 elsewhere)")
      ->check(CLI::IsMember({"float32", "bf16"}))
      ->capture_default_str();
  std::string sampler = "spec";
  app.add_option("--sampler", sampler,
                 "SAGE reverse update: spec (SPEC section 5, fresh noise) or ddim (deterministic)")
      ->check(CLI::IsMember({"spec", "ddim"}))
      ->capture_default_str();
  app.add_option("--selection", sage_options.selection,
                 "SAGE: which sample is executed (lowest_energy: the paper's; consistent: "
                 "energy plus the deviation from the plan being executed; progress: energy plus "
                 "the change in distance to the local goal; safe: the lowest energy among the "
                 "samples that keep --safety-margin from the entities' present courses; "
                 "safe_progress: progress among those)")
      ->check(CLI::IsMember({"lowest_energy", "consistent", "progress", "safe", "safe_progress"}))
      ->capture_default_str();
  app.add_option("--frame", sage_options.frame,
                 "SAGE: the frame the model samples in (world: the paper's world axes; goal: "
                 "each robot's own frame, +x toward its local goal, the samples shared out)")
      ->check(CLI::IsMember({"world", "goal"}))
      ->capture_default_str();
  app.add_option("--arrival", sage_options.arrival,
                 "SAGE: how a robot comes to its final goal (model: conditioned on the route's "
                 "goal, as trained; through: on a point held the lookahead away beyond it, the "
                 "goal check stopping the robot)")
      ->check(CLI::IsMember({"model", "through"}))
      ->capture_default_str();
  app.add_option("--consistency-weight", sage_options.consistency_weight,
                 "SAGE: weight of the plan deviation (1/m^2) under --selection consistent")
      ->check(sage::NonNegativeFinite())
      ->capture_default_str();
  app.add_option("--safety-margin", sage_options.safety_margin,
                 "SAGE: clearance (m) between circumscribed circles a sample must keep from the "
                 "entities' constant-velocity courses and the team over 2 s under --selection safe")
      ->check(CLI::Range(-10.0, 10.0))
      ->capture_default_str();
  app.add_option("--progress-weight", sage_options.progress_weight,
                 "SAGE: weight of the change in goal distance (1/m) under --selection progress")
      ->check(sage::NonNegativeFinite())
      ->capture_default_str();
  app.add_option("--stall-progress-weight", sage_options.stall_progress_weight,
                 "SAGE: while a robot has stalled short of its goal, weight (1/m) of the change in "
                 "goal distance added to the selection's score (0: off)")
      ->check(sage::NonNegativeFinite())
      ->capture_default_str();
  app.add_flag("--passage-give-way", sage_options.passage_give_way,
               "SAGE: a robot giving way to a teammate in a one-lane passage is conditioned on "
               "its give-way point (the baselines' rule)");
  app.add_option("--w-obs", sage_options.guidance.weights.w_obs,
                 "SAGE weight of the static-obstacle energy J_obs")
      ->capture_default_str();
  bool no_obs = false;
  app.add_flag("--no-obs", no_obs, "SAGE: no static-obstacle energy (the paper's J)");
  // ORCA (sage_core/planners/orca_planner.h); MakePlanner validates them (exit 2 on bad values).
  sage::OrcaPlannerOptions& orca = options.orca;
  app.add_option("--orca-time-horizon", orca.time_horizon, "ORCA agent horizon (s)")
      ->capture_default_str();
  app.add_option("--orca-obstacle-time-horizon", orca.obstacle_time_horizon,
                 "ORCA obstacle horizon (s)")
      ->capture_default_str();
  app.add_option("--orca-neighbor-distance", orca.neighbor_distance, "ORCA neighbour range (m)")
      ->capture_default_str();
  app.add_option("--orca-max-neighbors", orca.max_neighbors, "ORCA neighbours considered")
      ->capture_default_str();
  app.add_option("--orca-radius-margin", orca.radius_margin, "ORCA tracking margin (m)")
      ->capture_default_str();
  app.add_option("--orca-cruise-speed", orca.cruise_speed, "ORCA preferred speed (m/s)")
      ->capture_default_str();
  app.add_option("--orca-max-speed", orca.max_speed, "ORCA speed limit (m/s, <= v_max)")
      ->capture_default_str();
  app.add_option("--orca-internal-dt", orca.internal_dt, "ORCA roll-out step (s, divides 0.4)")
      ->capture_default_str();
  app.add_option("--orca-entity-responsibility", orca.entity_responsibility,
                 "ORCA share of avoiding an entity, (0, 1]")
      ->capture_default_str();
  app.add_option("--orca-stall-distance", orca.stall.distance,
                 "ORCA deadlock breaker: stalled below this motion over 2.8 s (m, 0: off)")
      ->capture_default_str();
  app.add_option("--orca-stall-entity-responsibility", orca.stall_entity_responsibility,
                 "ORCA share of avoiding an entity while stalled, (0, 1]")
      ->capture_default_str();
  app.add_option("--orca-stall-time-horizon", orca.stall_time_horizon,
                 "ORCA agent horizon against entities while stalled (s)")
      ->capture_default_str();
  app.add_option("--orca-stall-radius", orca.stall_radius,
                 "ORCA robot radius against entities while stalled (m)")
      ->capture_default_str();
  // Social Force headway (sage_core/planners/social_force_planner.h), validated likewise.
  sage::SocialForcePlannerOptions::Headway& headway = options.social_force.headway;
  app.add_option("--sf-headway-deceleration", headway.deceleration,
                 "Social Force headway: braking kept in hand behind an entity (m/s^2, 0: off)")
      ->capture_default_str();
  app.add_option("--sf-headway-reaction-time", headway.reaction_time,
                 "Social Force headway reaction time (s)")
      ->capture_default_str();
  app.add_option("--sf-headway-margin", headway.margin, "Social Force headway gap kept (m)")
      ->capture_default_str();
  app.add_option("--sf-headway-range", headway.range, "Social Force headway range (m of gap)")
      ->capture_default_str();
  app.add_option("--sf-headway-oncoming-speed", headway.oncoming_speed,
                 "Social Force headway: entities closing faster are left to the forces (m/s)")
      ->capture_default_str();
  app.add_option("--sf-passage-width", options.social_force.passage.width,
                 "Social Force: robots take turns in passages narrower than this (m, 0: off)")
      ->capture_default_str();
  app.add_option("--sf-passage-hold-back", options.social_force.passage.hold_back,
                 "Social Force: a robot giving way waits this far short of the passage (m)")
      ->capture_default_str();
  app.add_option("--sf-passage-hold-aside", options.social_force.passage.hold_aside,
                 "Social Force: ... and this far to the right of its course (m)")
      ->capture_default_str();
  app.add_option("--sf-yield-range", options.social_force.yield_range,
                 "Social Force: a stalled robot this close to a stalled robot of lower index "
                 "backs off (m, 0: off)")
      ->capture_default_str();
  app.add_option("--sf-yield-passage-width", options.social_force.yield_passage_width,
                 "Social Force: ... only where the passage between them is narrower than this "
                 "(m, 0: anywhere)")
      ->capture_default_str();
  auto* seed_option =
      app.add_option("--seed", seed, "episode seed (default: the scenario's)")->check(sage::Seed());
  app.add_option("--duration", duration, "simulated seconds (default: the scenario's)")
      ->check(sage::PositiveFinite());
  app.add_option("--entities", entity_mode, "entity motion")
      ->check(CLI::IsMember({"scenario", "replay", "social_force"}))
      ->capture_default_str();
  app.add_flag("--open-loop", config.open_loop, "execute the first plan without replanning");
  app.add_option("--physics-hz", physics_hz, "physics rate")->capture_default_str();
  app.add_option("--control-hz", control_hz, "control rate")->capture_default_str();
  app.add_option("--replan-period", config.replan_period, "seconds between plans")
      ->capture_default_str()
      ->check(sage::PositiveFinite());
  app.add_flag("--no-stop", no_stop, "run the full duration even when every robot is done");
  app.add_flag("--end-on-collision", config.end_on_collision,
               "a robot is done at its first at-fault contact (CrowdNav)");
  bool collision_monitor = false;
  sage::CollisionMonitorConfig monitor;
  app.add_flag("--collision-monitor", collision_monitor,
               "slow the robots' commands so that their own motion keeps a margin over a horizon "
               "(controllers/collision_monitor.h)");
  app.add_option("--monitor-horizon", monitor.horizon, "collision monitor look-ahead (s)")
      ->capture_default_str();
  app.add_option("--monitor-margin", monitor.margin, "collision monitor margin (m)")
      ->capture_default_str();
  bool monitor_static = false;
  app.add_flag("--monitor-static", monitor_static,
               "collision monitor: hold people and vehicles where they are instead of moving them "
               "on at their velocities");
  app.add_option("--monitor-creep", monitor.creep_speed,
                 "collision monitor: never slow below this speed (m/s, at most 0.1)")
      ->capture_default_str();
  app.add_flag("--progress", config.progress, "progress line on stderr");
  app.add_option("--threads", threads, "CPU threads for the planner (0: all cores)")
      ->check(sage::ThreadCount());
  bool record = false, no_overlays = false, unguided = false;
  int png_every = 0;
  std::string camera = "overview";
  sage::RecorderOptions recording;
  recording.fps = 20.0;
  auto* record_group = app.add_option_group("recording", "headless EGL recording");
  record_group->add_flag("--record", record, "write episode.mp4 (H.264) to the output folder");
  record_group->add_option("--png-every", png_every, "also a PNG of every n-th frame (0: none)");
  record_group->add_option("--fps", recording.fps, "video frame rate")->capture_default_str();
  record_group->add_option("--width", recording.width, "frame width")->capture_default_str();
  record_group->add_option("--height", recording.height, "frame height")->capture_default_str();
  record_group->add_option("--camera", camera, "overview, or follow:<robot index>")
      ->capture_default_str();
  record_group->add_flag("--no-overlays", no_overlays, "no plans, ellipses, trails or text");
  bool text_over_scene = false;
  record_group->add_flag("--text-over-scene", text_over_scene,
                         "no side panel: the scene fills the frame, the text over its top left");
  record_group->add_flag("--show-unguided", unguided,
                         "SAGE: also sample unguided plans and draw them (red) beside the guided");
  if (const std::optional<int> status = sage::ParseCommandLine(app, argc, argv)) return *status;
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"--w-obs", sage_options.guidance.weights.w_obs},
        {"--replan-period", config.replan_period},
        {"--duration", duration},
        {"--lambda", sage_options.guidance.lambda}}) {
    if (!std::isfinite(value)) {
      std::fprintf(stderr, "sage_run: %s: not a finite number\n", name);
      return 2;
    }
  }
  if (sage_options.guidance.weights.w_obs < 0.0) {
    std::fprintf(stderr, "sage_run: --w-obs: must not be negative (got %g)\n",
                 sage_options.guidance.weights.w_obs);
    return 2;
  }
  sage_options.compute_unguided = unguided;
  recording.side_panel = !text_over_scene;
  sage_options.precision = sage::ParseGemmPrecision(precision, "--precision");
  sage_options.sampler = sage::ParseReverseUpdate(sampler, "--sampler");
  if (no_obs) sage_options.guidance.weights.use_obs = false;

  try {
    sage::ConfigureRuntime(threads);
    const sage::Scenario scenario = sage::LoadScenario(scenario_path);
    // Bounded so that a typo cannot run for days: 20 kHz physics is 40 times the default.
    if (!(physics_hz <= 20000.0)) throw sage::HarnessError("--physics-hz: must be at most 20000");
    if (physics_hz <= 0 || control_hz <= 0 || std::fmod(physics_hz, control_hz) > 1e-9) {
      throw sage::HarnessError("--physics-hz must be a positive multiple of --control-hz");
    }
    if (!(std::isfinite(monitor.horizon) && monitor.horizon >= monitor.step &&
          monitor.horizon <= 10.0)) {
      throw sage::HarnessError("--monitor-horizon: must lie in [0.1, 10] s");
    }
    if (!(std::isfinite(monitor.margin) && monitor.margin >= 0.0 && monitor.margin <= 2.0)) {
      throw sage::HarnessError("--monitor-margin: must lie in [0, 2] m");
    }
    if (!(monitor.creep_speed >= 0.0 && monitor.creep_speed <= 0.1)) {
      throw sage::HarnessError("--monitor-creep: must lie in [0, 0.1] m/s");
    }
    monitor.predict_bodies = !monitor_static;
    if (collision_monitor) config.collision_monitor = monitor;
    config.physics_dt = 1.0 / physics_hz;
    config.control_decimation = static_cast<int>(std::lround(physics_hz / control_hz));
    config.duration = duration;
    if (*seed_option) config.seed = seed;
    config.stop_when_done = !no_stop;
    config.entity_mode = ParseEntityMode(entity_mode);
    config.provenance["scenario_file"] = scenario_path;
    config.provenance["scenario_sha256"] = sage::Sha256File(scenario_path);

    std::unique_ptr<sage::Planner> planner;
    if (!plan_file.empty()) {
      sage::PlanFile plan = sage::LoadPlanFile(plan_file);
      // A plan for another team is bad input (exit 2), found before the episode starts.
      if (plan.robots.size() != scenario.robots.size()) {
        throw sage::HarnessError(plan_file + ": robots: the plan has " +
                                 std::to_string(plan.robots.size()) + " robots, the scenario " +
                                 std::to_string(scenario.robots.size()));
      }
      planner = std::make_unique<sage::FixedPlanPlanner>(std::move(plan), plan_file);
      config.open_loop = true;
      config.provenance["plan_file"] = plan_file;
      config.provenance["plan_file_sha256"] = sage::Sha256File(plan_file);
    } else {
      planner = sage::MakePlanner(planner_name, options);
      if (!sage_options.checkpoint.empty()) {
        config.provenance["checkpoint"] = sage_options.checkpoint;
        config.provenance["checkpoint_sha256"] = sage::Sha256File(sage_options.checkpoint);
      }
    }
    std::unique_ptr<sage::RecordingHook> recorder;
    if (record || png_every > 0) {
      if (camera.rfind("follow:", 0) == 0) {
        recording.camera.mode = sage::CameraSpec::Mode::kFollowRobot;
        recording.camera.robot_index = std::stoi(camera.substr(7));
      } else if (camera != "overview") {
        throw std::invalid_argument("--camera: expected overview or follow:<robot index>");
      }
      if (no_overlays) {
        sage::OverlaySwitches& o = recording.overlays;
        o.sampled_plans = o.executed_plans = o.guided_plans = o.unguided_plans = false;
        o.goals = o.routes = o.ellipses = o.robot_trails = o.entity_trails = false;
        o.highlights = o.text = false;
      }
      std::filesystem::create_directories(out_dir);
      if (record) recording.mp4_path = out_dir + "/episode.mp4";
      if (png_every > 0) {
        recording.png_dir = out_dir + "/frames";
        recording.png_every = png_every;
      }
      recording.duration = duration > 0 ? duration : scenario.duration;
      config.offscreen_width = std::max(config.offscreen_width, recording.width);
      config.offscreen_height = std::max(config.offscreen_height, recording.height);
      recorder = std::make_unique<sage::RecordingHook>(recording);
    }
    const sage::EpisodeResult result =
        sage::RunEpisode(scenario, *planner, config, out_dir, recorder.get());
    PrintSummary(result);
    if (recorder) {
      const sage::RecordingStats& st = recorder->stats();
      std::printf(
          "recording: %d frames (%d rendered) at %.0f fps, %dx%d; render %.1f s, read-back %.1f s, "
          "encode %.1f s, png %.1f s%s%s\n",
          st.frames, st.renders, recording.fps, recording.width, recording.height,
          st.render_seconds, st.readback_seconds, st.encode_seconds, st.png_seconds,
          record ? "; video " : "", record ? recording.mp4_path.c_str() : "");
    }
    std::printf(
        "outputs: %s/{scene.xml,log.jsonl,robots.csv,plans.jsonl,events.jsonl,summary.json}\n",
        out_dir.c_str());
    return result.failed ? kEpisodeFailed : 0;
  } catch (const sage::InputError& e) {
    std::fprintf(stderr, "sage_run: %s\n", e.what());
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "sage_run: %s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sage_run: error: %s\n", e.what());
    return 1;
  }
}
