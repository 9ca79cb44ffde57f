#include "harness/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "common/split_mix64.h"
#include "controllers/robot_limits.h"
#include "harness/episode_log.h"
#include "harness/mujoco_messages.h"
#include "harness/mujoco_scene.h"
#include "harness/observer.h"
#include "harness/open_loop_plan_check.h"
#include "harness/planner_latency.h"
#include "harness/robot_contacts.h"
#include "world/scenario_routes.h"
#include "world/time_limit.h"

namespace sage {

uint64_t PlanSeed(uint64_t episode_seed, uint64_t index) {
  return SplitMix64(episode_seed + kSplitMix64Increment * index);
}

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// A planner that threw or returned an unusable plan: the episode ends as failed, the run goes on.
class PlannerFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// MuJoCo reset the state or raised an error: the episode ends as failed, the run goes on.
class PhysicsFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws a message naming the robot and step when a plan cannot be executed.
void ValidatePlan(const PlanSet& plan, size_t num_robots) {
  if (plan.chosen.size() != num_robots) {
    throw std::runtime_error("planner returned " + std::to_string(plan.chosen.size()) +
                             " robot plans for " + std::to_string(num_robots) + " robots");
  }
  for (size_t j = 0; j < num_robots; ++j) {
    for (int t = 0; t < kPredSteps; ++t) {
      if (!plan.chosen[j][t].allFinite()) {
        throw std::runtime_error("planner returned a non-finite velocity (robot " +
                                 std::to_string(j) + ", step " + std::to_string(t + 1) + ")");
      }
    }
  }
}

// The closed loop: at every control tick it reads the robots, moves the entities, replans when
// due, tracks the plan in force, and hands the tick to the monitors, the logs and the hooks;
// between ticks it steps the physics and gathers contacts. MuJoCo I/O is MujocoScene's, plan
// timing PlannerLatency's, contacts RobotContacts', the open-loop check OpenLoopPlanCheck's.
class EpisodeRunner {
 public:
  EpisodeRunner(const Scenario& scenario, Planner& planner, const EpisodeConfig& config,
                const std::string& out_dir, EpisodeHook* hook)
      : scenario_(scenario),
        planner_(planner),
        config_(config),
        out_dir_(out_dir),
        layout_(MakeLayout(scenario.layout)),
        seed_(config.seed.value_or(scenario.seed)),
        control_dt_(config.physics_dt * config.control_decimation),
        latency_(config.deadline) {
    duration_ = config.duration > 0 ? config.duration : scenario.duration;
    if (config_.open_loop) {
      plan_check_.emplace(control_dt_);
      hooks_.push_back(&*plan_check_);
    }
    if (hook != nullptr) hooks_.push_back(hook);
  }

  EpisodeResult Run();

 private:
  void Setup();
  void Replan(double t);
  void ControlTick(double t);
  void StepPhysics(double t);
  void Finish(long steps, long total_steps);
  void UpdateDone(double t);
  bool AllDone() const;
  // The collision monitor: this tick's bodies, then each driving robot's command through it.
  void CollectMonitoredBodies();
  void MonitorCommand(int robot, double t, TrackerCommand& command);

  const Scenario& scenario_;
  Planner& planner_;
  const EpisodeConfig& config_;
  std::string out_dir_;
  Layout layout_;
  uint64_t seed_;
  double control_dt_;
  std::optional<OpenLoopPlanCheck> plan_check_;
  std::vector<EpisodeHook*> hooks_;
  std::vector<Route> routes_;
  double duration_ = 0.0;
  std::vector<double> time_limits_;
  std::vector<DoneReason> done_;
  std::vector<bool> at_fault_seen_;  // an at-fault contact began (for end_on_collision)

  std::unique_ptr<MujocoScene> scene_;
  std::unique_ptr<EntityDriver> entities_;
  std::unique_ptr<Observer> observer_;
  std::vector<DiffDriveTracker> trackers_;
  std::optional<CollisionMonitor> collision_monitor_;
  std::vector<MonitoredBody> monitored_;  // this tick's entities and robots, for the monitor
  std::unique_ptr<ViolationMonitor> monitor_;
  std::unique_ptr<EpisodeMetrics> metrics_;
  std::unique_ptr<EpisodeLog> log_;
  RobotContacts contacts_;
  PhysicsWarningMonitor physics_warnings_;
  PlannerLatency latency_;
  double robot_radius_ = 0.0;

  TickSnapshot tick_;
  std::vector<Pose2> poses_;
  PlanSet plan_;
  bool has_plan_ = false;
  double plan_time_ = 0.0;
  std::vector<Eigen::Vector2d> plan_origins_;
  uint64_t plan_index_ = 0;
  double next_sample_ = 0.0;
  double next_replan_ = 0.0;
  EpisodeResult result_;
};

void EpisodeRunner::Setup() {
  // Before anything is written: an unreachable goal is bad input, not a half-written run.
  std::vector<Route> routes = ScenarioRoutes(scenario_, layout_);
  std::filesystem::create_directories(out_dir_);
  SceneBuildOptions build;
  build.offscreen_width = config_.offscreen_width;
  build.offscreen_height = config_.offscreen_height;
  const std::string scene_path = (std::filesystem::path(out_dir_) / "scene.xml").string();
  scene_ = std::make_unique<MujocoScene>(scenario_, scene_path, build, config_.physics_dt);
  const int num_robots = static_cast<int>(scenario_.robots.size());
  const TrackerLimits limits = config_.limits.value_or(RobotTrackerLimits(scenario_));
  for (int j = 0; j < num_robots; ++j) {
    trackers_.emplace_back(scene_->index().robots[j].drive, config_.gains, limits);
    trackers_.back().SetCurrentVelocity(0.0, 0.0, 0.0);  // robots start at rest
  }
  std::vector<double> route_lengths;
  for (const Route& route : routes) {
    route_lengths.push_back(route.Length());
    time_limits_.push_back(
        RobotTimeLimit(scenario_.time_limit, route.Length(), kRouteCruiseSpeed, duration_));
  }
  if (config_.collision_monitor) collision_monitor_.emplace(*config_.collision_monitor, layout_);
  done_.assign(num_robots, DoneReason::kNotDone);
  at_fault_seen_.assign(num_robots, false);
  robot_radius_ = CircumscribedRadius(TraitsOf(Role::kRobot).length, TraitsOf(Role::kRobot).width);
  entities_ = std::make_unique<EntityDriver>(scenario_, layout_, config_.entity_mode);
  log_ = std::make_unique<EpisodeLog>(out_dir_, config_.log_entities);
  log_->WriteHeader(scenario_, config_, seed_, planner_.Name(), routes);
  routes_ = routes;
  observer_ = std::make_unique<Observer>(scenario_, layout_, std::move(routes));
  metrics_ = std::make_unique<EpisodeMetrics>(scenario_.profile, layout_, robot_radius_,
                                              control_dt_, route_lengths, time_limits_);
  monitor_ = std::make_unique<ViolationMonitor>(scenario_.profile, robot_radius_, control_dt_,
                                                [this](const ViolationEvent& e) {
                                                  log_->WriteEvent(e);
                                                  metrics_->Event(e);
                                                });
  tick_.robots.resize(num_robots);
  poses_.resize(num_robots);
  // Place the entities before the first forward pass so that no contact is spurious.
  for (size_t k = 0; k < scenario_.entities.size(); ++k) {
    const EntityState& s = entities_->states()[k];
    scene_->PlaceEntity(static_cast<int>(k), s.position, s.heading);
  }
  scene_->Forward();
  for (EpisodeHook* hook : hooks_) hook->OnStart(scene_->model(), scenario_, layout_);
}

void EpisodeRunner::Replan(double t) {
  Observation observation = observer_->Build(t, poses_);
  if (has_plan_) {
    for (size_t j = 0; j < poses_.size(); ++j) {
      const ReferenceTrajectory& executing = trackers_[j].plan();
      for (int k = 1; k <= kPredSteps; ++k) {
        observation.robots[j].current_plan.push_back(
            executing.Sample(t + k * kStepDt).pose.position);
      }
    }
  }
  // A robot that is done stays where it is: the planners plan it standing, so that the others
  // plan around an obstacle rather than a robot they expect to move on.
  for (size_t j = 0; j < done_.size(); ++j) {
    if (done_[j] == DoneReason::kNotDone) continue;
    observation.robots[j].goal = observation.robots[j].position;
    observation.robots[j].local_goal = observation.robots[j].position;
    observation.robots[j].current_plan.clear();
  }
  const Clock::time_point begin = Clock::now();
  PlanSet plan;
  try {
    plan = planner_.Plan(observation, PlanSeed(seed_, plan_index_++));
    ValidatePlan(plan, poses_.size());
  } catch (const std::exception& e) {
    throw PlannerFailure(e.what());
  }
  latency_.Add(1e3 * Seconds(begin, Clock::now()), plan.timing);
  plan_origins_.clear();
  for (size_t j = 0; j < poses_.size(); ++j) {
    const Pose2& pose = poses_[j];
    std::vector<Eigen::Vector2d> v(plan.chosen[j].begin(), plan.chosen[j].end());
    trackers_[j].SetPlan(pose.position, pose.yaw, std::move(v), kStepDt, t);
    metrics_->PlanIssued(static_cast<int>(j), t, pose.position, pose.yaw, plan.chosen[j]);
    plan_origins_.push_back(pose.position);
  }
  log_->WritePlan(t, plan, planner_.Name());
  plan_ = std::move(plan);
  plan_time_ = t;
  has_plan_ = true;
}

void EpisodeRunner::ControlTick(double t) {
  scene_->ReadRobots(scenario_, tick_.robots);
  std::vector<Eigen::Vector2d> robot_velocities;
  for (size_t j = 0; j < tick_.robots.size(); ++j) {
    const RobotTickState& r = tick_.robots[j];
    poses_[j] = r.pose;
    robot_velocities.push_back(r.velocity);
  }
  entities_->Update(t, poses_, robot_velocities);
  const double eps = 1e-9;
  if (t + eps >= next_sample_) {
    observer_->Record(poses_, entities_->states());
    next_sample_ += kStepDt;
  }
  // Tracking is scored against the plan in force before a replan replaces it: with replanning
  // every 0.4 s, a plan's first step ends exactly when its successor is issued.
  for (size_t j = 0; j < tick_.robots.size(); ++j) {
    metrics_->Track(static_cast<int>(j), t, tick_.robots[j].pose.position);
  }
  const bool replan_due = config_.open_loop ? plan_index_ == 0 : t + eps >= next_replan_;
  if (replan_due) {
    Replan(t);
    next_replan_ += config_.replan_period;
  }
  UpdateDone(t);
  if (collision_monitor_) CollectMonitoredBodies();
  for (size_t j = 0; j < tick_.robots.size(); ++j) {
    RobotTickState& r = tick_.robots[j];
    // A robot that is done brakes within its acceleration limits and stands.
    const bool driving = done_[j] == DoneReason::kNotDone;
    TrackerCommand command = driving ? trackers_[j].Compute(r.pose, t) : trackers_[j].Stop(t);
    r.speed_scale = 1.0;
    r.slowed_for_wall = false;
    if (collision_monitor_ && driving) MonitorCommand(static_cast<int>(j), t, command);
    r.command = command;
    scene_->SetWheelTargets(static_cast<int>(j), command.wheels);
  }
  tick_.time = t;
  tick_.entities = &entities_->states();
  tick_.contacts = contacts_.Drain();
  monitor_->Tick(tick_);
  for (int j : monitor_->at_fault_onsets()) at_fault_seen_[j] = true;
  metrics_->Tick(tick_);
  log_->WriteTick(tick_);
  if (!hooks_.empty()) {
    EpisodeFrame frame;
    frame.tick = &tick_;
    frame.plan = has_plan_ ? &plan_ : nullptr;
    frame.plan_time = plan_time_;
    frame.plan_origins = plan_origins_;
    frame.monitor = monitor_.get();
    frame.planner = planner_.Name();
    frame.routes = &routes_;
    for (EpisodeHook* hook : hooks_) hook->OnTick(scene_->model(), scene_->data(), frame);
  }
}

// The robot's outline seen from above, as MuJoCo collides it with the world (its chassis and the
// boxes about its tyres fill it).
Eigen::Vector2d RobotHalfExtents() {
  const RoleTraits& robot = TraitsOf(Role::kRobot);
  return 0.5 * Eigen::Vector2d(robot.length, robot.width);
}

void EpisodeRunner::CollectMonitoredBodies() {
  monitored_.clear();
  for (const EntityState& e : entities_->states()) {
    MonitoredBody body;
    body.position = e.position;
    body.velocity = e.velocity;
    body.heading = e.heading;
    // As MuJoCo collides them (mjcf/scene_builder.cc): a person as an upright cylinder as wide
    // as its footprint, every other entity as its box.
    if (e.role == Role::kPha) {
      body.radius = 0.5 * e.geometry.y();
    } else {
      body.half_extents = 0.5 * e.geometry;
    }
    monitored_.push_back(body);
  }
  for (const RobotTickState& r : tick_.robots) {
    MonitoredBody body;
    body.position = r.pose.position;
    body.velocity = r.velocity;
    body.heading = r.pose.yaw;
    body.half_extents = RobotHalfExtents();
    body.yields = false;  // its own planner plans it; edging into it gains nothing
    monitored_.push_back(body);
  }
}

void EpisodeRunner::MonitorCommand(int robot, double t, TrackerCommand& command) {
  // The robot stands in the list after the entities; it is no obstacle to itself.
  const int self = static_cast<int>(entities_->states().size()) + robot;
  const CollisionMonitorResult limit = collision_monitor_->Limit(
      tick_.robots[robot].pose, RobotHalfExtents(), command.v, command.omega, monitored_, self);
  if (limit.scale >= 1.0 && limit.omega_scale >= 1.0) return;
  command.v *= limit.scale;
  command.omega *= limit.omega_scale;
  command.wheels = WheelSpeedsFromBody(command.v, command.omega, trackers_[robot].params());
  // The tracker's acceleration limit continues from what the wheels were told.
  trackers_[robot].SetCurrentVelocity(t, command.v, command.omega);
  tick_.robots[robot].speed_scale = limit.scale;
  tick_.robots[robot].slowed_for_wall = limit.cause == CollisionMonitorResult::Cause::kWall;
}

void EpisodeRunner::UpdateDone(double t) {
  const double eps = 1e-9;
  for (size_t j = 0; j < done_.size(); ++j) {
    if (done_[j] != DoneReason::kNotDone) continue;
    if (tick_.robots[j].reached) {
      done_[j] = DoneReason::kGoal;
    } else if (config_.end_on_collision && at_fault_seen_[j]) {
      done_[j] = DoneReason::kCollision;
    } else if (t + eps >= time_limits_[j]) {
      done_[j] = DoneReason::kTimeLimit;
    } else {
      continue;
    }
    metrics_->Done(static_cast<int>(j), t, done_[j]);
  }
}

bool EpisodeRunner::AllDone() const {
  return std::all_of(done_.begin(), done_.end(),
                     [](DoneReason d) { return d != DoneReason::kNotDone; });
}

void EpisodeRunner::StepPhysics(double t) {
  for (size_t k = 0; k < scenario_.entities.size(); ++k) {
    const int ki = static_cast<int>(k);
    scene_->PlaceEntity(ki, entities_->PositionAt(ki, t), entities_->states()[k].heading);
  }
  const Clock::time_point begin = Clock::now();
  try {
    scene_->Step();
  } catch (const MujocoError& e) {
    throw PhysicsFailure(e.what());
  }
  result_.physics_wall_seconds += Seconds(begin, Clock::now());
  for (const PhysicsWarning& warning : physics_warnings_.Poll(scene_->data())) {
    log_->WritePhysicsWarning(t, warning);
    if (warning.fatal) {
      char when[32];
      std::snprintf(when, sizeof(when), "%.3f", t);
      throw PhysicsFailure("MuJoCo warning " + warning.name + " at t = " + when + " s (info " +
                           std::to_string(warning.info) +
                           "): the simulation became unstable and MuJoCo reset its state");
    }
  }
  contacts_.Collect(scene_->data(), scene_->index());
}

EpisodeResult EpisodeRunner::Run() {
  const Clock::time_point wall_begin = Clock::now();
  Setup();
  result_.out_dir = out_dir_;
  const double duration = duration_;
  const long total_steps = std::lround(duration / config_.physics_dt);
  double all_done_at = -1.0;
  Clock::time_point last_progress = wall_begin;
  long step = 0;
  for (; step <= total_steps; ++step) {
    const double t = step * config_.physics_dt;
    if (step % config_.control_decimation == 0) {
      try {
        ControlTick(t);
      } catch (const PlannerFailure& e) {
        result_.failed = true;
        result_.failure = std::string("planner ") + planner_.Name() + ": " + e.what();
        result_.sim_time = t;
        break;
      }
      if (all_done_at < 0 && AllDone()) all_done_at = t;
      if (config_.stop_when_done && all_done_at >= 0 && t >= all_done_at + config_.settle_time) {
        break;
      }
      if (config_.progress && Seconds(last_progress, Clock::now()) > 2.0) {
        last_progress = Clock::now();
        const double wall = Seconds(wall_begin, last_progress);
        std::fprintf(stderr, "\r[episode] t %.1f/%.1f s  %.2fx real time  plans %zu  ETA %.0f s ",
                     t, duration, t / wall, latency_.calls(),
                     (duration - t) * wall / std::max(t, 1e-6));
        std::fflush(stderr);
      }
    }
    if (step == total_steps) break;
    try {
      StepPhysics(t);
    } catch (const PhysicsFailure& e) {
      result_.failed = true;
      result_.failure = std::string("physics: ") + e.what();
      result_.sim_time = t;
      break;
    }
  }
  if (config_.progress) std::fprintf(stderr, "\n");
  Finish(step, total_steps);
  result_.wall_seconds = Seconds(wall_begin, Clock::now());
  log_->WriteSummary(scenario_, config_, seed_, planner_.Name(), result_);
  for (EpisodeHook* hook : hooks_) hook->OnFinish(result_);
  return result_;
}

void EpisodeRunner::Finish(long steps, long total_steps) {
  if (!result_.failed) result_.sim_time = std::min(steps, total_steps) * config_.physics_dt;
  result_.physics_steps = std::min(steps, total_steps);
  monitor_->Finish(result_.sim_time);
  result_.robots = metrics_->Finish(result_.sim_time);
  result_.violation_counts = monitor_->counts();
  result_.planner = latency_.Stats();
  if (plan_check_) result_.plan_check = plan_check_->Results();
}

}  // namespace

EpisodeResult RunEpisode(const Scenario& scenario, Planner& planner, const EpisodeConfig& config,
                         const std::string& out_dir, EpisodeHook* hook) {
  EpisodeRunner runner(scenario, planner, config, out_dir, hook);
  return runner.Run();
}

}  // namespace sage
