// The plain data of a closed-loop episode: its configuration, the result and statistics it
// returns, and what a hook sees at each control tick.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "controllers/collision_monitor.h"
#include "controllers/diff_drive_tracker.h"
#include "harness/entity_driver.h"
#include "harness/episode_metrics.h"
#include "harness/tick_snapshot.h"
#include "harness/violation_monitor.h"
#include "sage_core/planner.h"
#include "world/layout.h"
#include "world/route.h"
#include "world/scenario.h"

namespace sage {

struct EpisodeConfig {
  double physics_dt = 0.002;       // 500 Hz
  int control_decimation = 10;     // control every 10 physics steps: 50 Hz
  double replan_period = kStepDt;  // s of simulated time between plans
  double duration = 0.0;           // s; 0 takes the scenario's
  std::optional<uint64_t> seed;    // default: the scenario's seed
  EntityMotionMode entity_mode = EntityMotionMode::kScenario;
  TrackerGains gains;
  // Default: the robot's own (controllers/robot_limits.h: the profile's speed limits, the robot
  // model's acceleration limits).
  std::optional<TrackerLimits> limits;
  bool open_loop = false;      // plan once at t = 0 and execute it without replanning
  bool stop_when_done = true;  // end once every robot is done (plus a settle)
  double settle_time = 0.5;    // s simulated after the last robot was done
  // CrowdNav's ending: a robot is done at its first at-fault contact (it stops there). Off, it
  // drives on and its outcome is still a collision.
  bool end_on_collision = false;
  // A velocity safety filter between the tracker and the wheels (controllers/collision_monitor.h):
  // off by default, so that planners are measured as they plan.
  std::optional<CollisionMonitorConfig> collision_monitor;
  double deadline = kStepDt;   // wall seconds a plan may take before it counts as a miss
  bool log_entities = true;    // entity states in every log.jsonl record
  int offscreen_width = 1280;  // offscreen buffer written into the MJCF (for recording)
  int offscreen_height = 720;
  bool progress = false;                          // a progress line on stderr
  std::map<std::string, std::string> provenance;  // e.g. checkpoint path and hash, command line
};

struct PlannerStats {
  int calls = 0;
  double mean_ms = 0.0, p50_ms = 0.0, p95_ms = 0.0, max_ms = 0.0;
  int deadline_misses = 0;
  PlanTiming mean_split;
};

// Planned versus executed kinematics of an open-loop plan, step by step (plan-file execution).
struct PlanStepCheck {
  double time = 0.0;
  double planned_speed = 0.0, planned_lateral = 0.0, planned_yaw_rate = 0.0;
  Eigen::Vector2d planned_position = Eigen::Vector2d::Zero();
  double executed_speed = 0.0, executed_lateral = 0.0, executed_yaw_rate = 0.0;  // step maxima
  Eigen::Vector2d executed_position = Eigen::Vector2d::Zero();
  double position_error = 0.0;
};
struct RobotPlanCheck {
  std::vector<PlanStepCheck> steps;
  KinematicViolationCounts planned;
  KinematicViolationCounts executed;  // over the steps' maxima
};

struct EpisodeResult {
  bool failed = false;
  std::string failure;  // why the episode stopped early (planner error, non-finite plan)
  double sim_time = 0.0;
  long physics_steps = 0;
  double wall_seconds = 0.0;
  double physics_wall_seconds = 0.0;  // spent in mj_step alone
  std::vector<RobotMetrics> robots;
  PlannerStats planner;
  std::array<int, kNumViolationKinds> violation_counts{};
  std::vector<RobotPlanCheck> plan_check;  // filled for open-loop runs
  std::string out_dir;
};

// What an episode hook sees at each control tick (the recorder draws it).
struct EpisodeFrame {
  const TickSnapshot* tick = nullptr;
  const PlanSet* plan = nullptr;              // the latest plan, or null before the first
  double plan_time = 0.0;                     // when it was made
  std::vector<Eigen::Vector2d> plan_origins;  // robot positions the plan starts from
  const ViolationMonitor* monitor = nullptr;
  std::string planner;
  const std::vector<Route>* routes = nullptr;  // every robot's route, fixed for the episode
};

class EpisodeHook {
 public:
  virtual ~EpisodeHook() = default;
  virtual void OnStart(const mjModel& model, const Scenario& scenario, const Layout& layout) = 0;
  // Called after the tick's commands are set; `data` is read-only, so a hook cannot change the
  // simulation.
  virtual void OnTick(const mjModel& model, const mjData& data, const EpisodeFrame& frame) = 0;
  virtual void OnFinish(const EpisodeResult& result) = 0;
};

}  // namespace sage
