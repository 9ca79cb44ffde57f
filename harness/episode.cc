#include "harness/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

#include "harness/episode_log.h"
#include "harness/mujoco_handles.h"
#include "harness/observer.h"
#include "harness/scene_index.h"
#include "mjcf/scene_builder.h"
#include "sage_core/runtime.h"

namespace sage {

uint64_t PlanSeed(uint64_t episode_seed, uint64_t index) {
  uint64_t z = episode_seed + 0x9e3779b97f4a7c15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double YawOf(const mjtNum* quat) {
  // quat = (w, x, y, z); yaw of the body about the world z axis.
  return std::atan2(2.0 * (quat[0] * quat[3] + quat[1] * quat[2]),
                    1.0 - 2.0 * (quat[2] * quat[2] + quat[3] * quat[3]));
}

// A planner that threw or returned an unusable plan: the episode ends as failed, the run goes on.
class PlannerFailure : public std::runtime_error {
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

class EpisodeRunner {
 public:
  EpisodeRunner(const Scenario& scenario, Planner& planner, const EpisodeConfig& config,
                const std::string& out_dir, EpisodeHook* hook)
      : scenario_(scenario),
        planner_(planner),
        config_(config),
        out_dir_(out_dir),
        hook_(hook),
        layout_(MakeLayout(scenario.layout)),
        seed_(config.seed.value_or(scenario.seed)) {}

  EpisodeResult Run();

 private:
  void Setup();
  void ReadRobots();
  void Replan(double t);
  void ControlTick(double t);
  void StepPhysics(double t);
  void CollectContacts();
  void FinishPlanCheck();

  const Scenario& scenario_;
  Planner& planner_;
  const EpisodeConfig& config_;
  std::string out_dir_;
  EpisodeHook* hook_;
  Layout layout_;
  uint64_t seed_;

  MjModelPtr model_;
  MjDataPtr data_;
  SceneIndex index_;
  std::vector<double> entity_z_;
  std::unique_ptr<EntityDriver> entities_;
  std::unique_ptr<Observer> observer_;
  std::vector<DiffDriveTracker> trackers_;
  std::unique_ptr<ViolationMonitor> monitor_;
  std::unique_ptr<EpisodeMetrics> metrics_;
  std::unique_ptr<EpisodeLog> log_;
  double robot_radius_ = 0.0;

  TickSnapshot tick_;
  std::vector<Pose2> poses_;
  std::map<std::tuple<int, int, int>, double> contacts_;  // (robot, owner, index) -> depth
  PlanSet plan_;
  bool has_plan_ = false;
  double plan_time_ = 0.0;
  std::vector<Eigen::Vector2d> plan_origins_;
  std::vector<double> latencies_ms_;
  PlanTiming timing_sum_;
  int deadline_misses_ = 0;
  uint64_t plan_index_ = 0;
  double next_sample_ = 0.0;
  double next_replan_ = 0.0;
  EpisodeResult result_;
  // Open-loop plan check: per robot, the step maxima of the executed motion.
  std::vector<RobotPlanCheck> plan_check_;
};

void EpisodeRunner::Setup() {
  std::filesystem::create_directories(out_dir_);
  SceneBuildOptions build;
  build.offscreen_width = config_.offscreen_width;
  build.offscreen_height = config_.offscreen_height;
  const std::string scene_path = (std::filesystem::path(out_dir_) / "scene.xml").string();
  WriteSceneMjcf(scenario_, scene_path, build);
  model_ = LoadMjcf(scene_path);
  model_->opt.timestep = config_.physics_dt;
  data_ = MakeData(*model_);
  const int num_robots = static_cast<int>(scenario_.robots.size());
  const int num_entities = static_cast<int>(scenario_.entities.size());
  index_ = IndexScene(*model_, num_robots, num_entities);

  for (int j = 0; j < num_robots; ++j) {
    const RobotSpec& r = scenario_.robots[j];
    mjtNum* q = data_->qpos + index_.robots[j].qpos;
    q[0] = r.start.x();
    q[1] = r.start.y();
    q[3] = std::cos(0.5 * r.yaw);
    q[4] = 0.0;
    q[5] = 0.0;
    q[6] = std::sin(0.5 * r.yaw);
    trackers_.emplace_back(index_.robots[j].drive, config_.gains, config_.limits);
  }
  robot_radius_ = CircumscribedRadius(TraitsOf(Role::kRobot).length, TraitsOf(Role::kRobot).width);
  entities_ = std::make_unique<EntityDriver>(scenario_, layout_, config_.entity_mode);
  for (int k = 0; k < num_entities; ++k) {
    const int body = mj_name2id(model_.get(), mjOBJ_BODY, ("entity" + std::to_string(k)).c_str());
    entity_z_.push_back(model_->body_pos[3 * body + 2]);
  }
  observer_ = std::make_unique<Observer>(scenario_, layout_.obstacles);

  log_ = std::make_unique<EpisodeLog>(out_dir_, config_.log_entities);
  log_->WriteHeader(scenario_, config_, seed_, planner_.Name());
  std::vector<Eigen::Vector2d> starts, goals;
  for (const RobotSpec& r : scenario_.robots) {
    starts.push_back(r.start);
    goals.push_back(r.goal);
  }
  const double control_dt = config_.physics_dt * config_.control_decimation;
  metrics_ = std::make_unique<EpisodeMetrics>(scenario_.profile, layout_, robot_radius_, control_dt,
                                              starts, goals);
  monitor_ = std::make_unique<ViolationMonitor>(scenario_.profile, robot_radius_, control_dt,
                                                [this](const ViolationEvent& e) {
                                                  log_->WriteEvent(e);
                                                  metrics_->Event(e);
                                                });
  tick_.robots.resize(num_robots);
  poses_.resize(num_robots);
  plan_check_.resize(num_robots);
  // Place the entities before the first forward pass so that no contact is spurious.
  for (int k = 0; k < num_entities; ++k) {
    const EntityState& s = entities_->states()[k];
    mjtNum* pos = data_->mocap_pos + 3 * index_.entity_mocap[k];
    pos[0] = s.position.x();
    pos[1] = s.position.y();
    pos[2] = entity_z_[k];
    mjtNum* quat = data_->mocap_quat + 4 * index_.entity_mocap[k];
    quat[0] = std::cos(0.5 * s.heading);
    quat[1] = quat[2] = 0.0;
    quat[3] = std::sin(0.5 * s.heading);
  }
  mj_forward(model_.get(), data_.get());
  if (hook_ != nullptr) hook_->OnStart(*model_, scenario_, layout_);
}

void EpisodeRunner::ReadRobots() {
  for (size_t j = 0; j < index_.robots.size(); ++j) {
    const RobotIds& ids = index_.robots[j];
    const mjtNum* q = data_->qpos + ids.qpos;
    const mjtNum* v = data_->qvel + ids.qvel;  // world linear, body angular
    RobotTickState& r = tick_.robots[j];
    r.pose.position = {q[0], q[1]};
    r.pose.yaw = YawOf(q + 3);
    r.velocity = {v[0], v[1]};
    const double c = std::cos(r.pose.yaw), s = std::sin(r.pose.yaw);
    r.forward = c * v[0] + s * v[1];
    r.lateral = -s * v[0] + c * v[1];
    r.yaw_rate = v[5];
    r.left_wheel = data_->qvel[ids.left_wheel_qvel];
    r.right_wheel = data_->qvel[ids.right_wheel_qvel];
    r.goal_distance = (scenario_.robots[j].goal - r.pose.position).norm();
    r.reached = r.reached || r.goal_distance < scenario_.profile.d_goal;
    poses_[j] = r.pose;
  }
}

void EpisodeRunner::Replan(double t) {
  const Observation observation = observer_->Build(t, poses_);
  const Clock::time_point begin = Clock::now();
  PlanSet plan;
  try {
    plan = planner_.Plan(observation, PlanSeed(seed_, plan_index_++));
    ValidatePlan(plan, poses_.size());
  } catch (const std::exception& e) {
    throw PlannerFailure(e.what());
  }
  const double ms = 1e3 * Seconds(begin, Clock::now());
  latencies_ms_.push_back(ms);
  if (ms > 1e3 * config_.deadline) ++deadline_misses_;
  timing_sum_.encoder_ms += plan.timing.encoder_ms;
  timing_sum_.denoiser_ms += plan.timing.denoiser_ms;
  timing_sum_.guidance_ms += plan.timing.guidance_ms;
  timing_sum_.total_ms += ms;
  plan_origins_.clear();
  for (size_t j = 0; j < poses_.size(); ++j) {
    const Pose2& pose = poses_[j];
    std::vector<Eigen::Vector2d> v(plan.chosen[j].begin(), plan.chosen[j].end());
    trackers_[j].SetPlan(pose.position, pose.yaw, std::move(v), kStepDt, t);
    metrics_->PlanIssued(static_cast<int>(j), t, pose.position, pose.yaw, plan.chosen[j]);
    plan_origins_.push_back(pose.position);
    if (config_.open_loop && plan_index_ == 1) {
      RobotPlanCheck& check = plan_check_[j];
      const std::vector<Eigen::Vector2d> velocities(plan.chosen[j].begin(), plan.chosen[j].end());
      const VelocityKinematics k = ComputeVelocityKinematics(velocities, pose.yaw, kStepDt);
      check.planned = CountKinematicViolations(
          k, {scenario_.profile.v_max, scenario_.profile.v_lat_max, scenario_.profile.omega_max});
      const auto positions = IntegratePositions(pose.position, plan.chosen[j]);
      check.steps.resize(kPredSteps);
      for (int s = 0; s < kPredSteps; ++s) {
        PlanStepCheck& step = check.steps[s];
        step.time = t + kStepDt * (s + 1);
        step.planned_speed = k.speed[s];
        step.planned_lateral = k.lateral[s];
        step.planned_yaw_rate = k.yaw_rate[s];
        step.planned_position = positions[s];
      }
    }
  }
  log_->WritePlan(t, plan, planner_.Name());
  plan_ = std::move(plan);
  plan_time_ = t;
  has_plan_ = true;
}

void EpisodeRunner::ControlTick(double t) {
  ReadRobots();
  std::vector<Eigen::Vector2d> robot_positions, robot_velocities;
  for (const RobotTickState& r : tick_.robots) {
    robot_positions.push_back(r.pose.position);
    robot_velocities.push_back(r.velocity);
  }
  entities_->Update(t, robot_positions, robot_velocities, robot_radius_);
  const double eps = 1e-9;
  if (t + eps >= next_sample_) {
    observer_->Record(poses_, entities_->states());
    next_sample_ += kStepDt;
  }
  // Tracking is scored against the plan in force before a replan replaces it: with replanning
  // every 0.4 s, a plan's first step ends exactly when its successor is issued.
  for (size_t j = 0; j < index_.robots.size(); ++j) {
    metrics_->Track(static_cast<int>(j), t, tick_.robots[j].pose.position);
  }
  const bool replan_due = config_.open_loop ? plan_index_ == 0 : t + eps >= next_replan_;
  if (replan_due) {
    Replan(t);
    next_replan_ += config_.replan_period;
  }
  for (size_t j = 0; j < index_.robots.size(); ++j) {
    RobotTickState& r = tick_.robots[j];
    const RobotIds& ids = index_.robots[j];
    TrackerCommand command;
    if (!r.reached) command = trackers_[j].Compute(r.pose, t);
    r.command = command;  // a robot at its goal brakes: zero wheel speed targets
    data_->ctrl[ids.left_actuator] = command.wheels.left;
    data_->ctrl[ids.right_actuator] = command.wheels.right;
    if (config_.open_loop && !plan_check_[j].steps.empty()) {
      for (PlanStepCheck& step : plan_check_[j].steps) {
        // A tick belongs to the step whose interval (time - dt, time] contains it.
        if (t > step.time - kStepDt + eps && t <= step.time + eps) {
          step.executed_speed = std::max(step.executed_speed, r.velocity.norm());
          if (std::abs(r.lateral) > std::abs(step.executed_lateral))
            step.executed_lateral = r.lateral;
          if (std::abs(r.yaw_rate) > std::abs(step.executed_yaw_rate)) {
            step.executed_yaw_rate = r.yaw_rate;
          }
        }
        if (std::abs(t - step.time) < 0.5 * config_.physics_dt * config_.control_decimation) {
          step.executed_position = r.pose.position;
          step.position_error = (r.pose.position - step.planned_position).norm();
        }
      }
    }
  }
  tick_.time = t;
  tick_.entities = &entities_->states();
  tick_.contacts.clear();
  for (const auto& [key, depth] : contacts_) {
    tick_.contacts.push_back(
        {std::get<0>(key), static_cast<GeomOwner>(std::get<1>(key)), std::get<2>(key), depth});
  }
  contacts_.clear();
  monitor_->Tick(tick_);
  metrics_->Tick(tick_);
  log_->WriteTick(tick_);
  if (hook_ != nullptr) {
    EpisodeFrame frame;
    frame.tick = &tick_;
    frame.plan = has_plan_ ? &plan_ : nullptr;
    frame.plan_time = plan_time_;
    frame.plan_origins = plan_origins_;
    frame.monitor = monitor_.get();
    frame.planner = planner_.Name();
    hook_->OnTick(*model_, *data_, frame);
  }
}

void EpisodeRunner::CollectContacts() {
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    const GeomClass& a = index_.geoms[c.geom1];
    const GeomClass& b = index_.geoms[c.geom2];
    auto add = [&](const GeomClass& robot, const GeomClass& other) {
      if (robot.owner != GeomOwner::kRobot) return;
      if (other.owner != GeomOwner::kEntity && other.owner != GeomOwner::kRobot &&
          other.owner != GeomOwner::kWall) {
        return;
      }
      if (other.owner == GeomOwner::kRobot && other.index == robot.index) return;
      auto key = std::make_tuple(robot.index, static_cast<int>(other.owner), other.index);
      double& depth = contacts_[key];
      depth = std::max(depth, -c.dist);
    };
    add(a, b);
    add(b, a);
  }
}

void EpisodeRunner::StepPhysics(double t) {
  for (size_t k = 0; k < index_.entity_mocap.size(); ++k) {
    const Eigen::Vector2d p = entities_->PositionAt(static_cast<int>(k), t);
    mjtNum* pos = data_->mocap_pos + 3 * index_.entity_mocap[k];
    pos[0] = p.x();
    pos[1] = p.y();
    const double heading = entities_->states()[k].heading;
    mjtNum* quat = data_->mocap_quat + 4 * index_.entity_mocap[k];
    quat[0] = std::cos(0.5 * heading);
    quat[3] = std::sin(0.5 * heading);
  }
  const Clock::time_point begin = Clock::now();
  mj_step(model_.get(), data_.get());
  result_.physics_wall_seconds += Seconds(begin, Clock::now());
  CollectContacts();
}

EpisodeResult EpisodeRunner::Run() {
  const Clock::time_point wall_begin = Clock::now();
  Setup();
  result_.out_dir = out_dir_;
  const double duration = config_.duration > 0 ? config_.duration : scenario_.duration;
  const long total_steps = std::lround(duration / config_.physics_dt);
  double all_reached_at = -1.0;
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
      const bool all = std::all_of(tick_.robots.begin(), tick_.robots.end(),
                                   [](const RobotTickState& r) { return r.reached; });
      if (all && all_reached_at < 0) all_reached_at = t;
      if (config_.stop_when_done && all_reached_at >= 0 &&
          t >= all_reached_at + config_.settle_time) {
        break;
      }
      if (config_.progress && Seconds(last_progress, Clock::now()) > 2.0) {
        last_progress = Clock::now();
        const double wall = Seconds(wall_begin, last_progress);
        std::fprintf(stderr, "\r[episode] t %.1f/%.1f s  %.2fx real time  plans %zu  ETA %.0f s ",
                     t, duration, t / wall, latencies_ms_.size(),
                     (duration - t) * wall / std::max(t, 1e-6));
        std::fflush(stderr);
      }
    }
    if (step == total_steps) break;
    StepPhysics(t);
  }
  if (config_.progress) std::fprintf(stderr, "\n");
  if (!result_.failed) result_.sim_time = std::min(step, total_steps) * config_.physics_dt;
  result_.physics_steps = std::min(step, total_steps);
  monitor_->Finish(result_.sim_time);
  result_.robots = metrics_->Finish(result_.sim_time);
  result_.violation_counts = monitor_->counts();
  PlannerStats& ps = result_.planner;
  ps.calls = static_cast<int>(latencies_ms_.size());
  if (ps.calls > 0) {
    std::vector<double> sorted = latencies_ms_;
    std::sort(sorted.begin(), sorted.end());
    double sum = 0.0;
    for (double x : sorted) sum += x;
    ps.mean_ms = sum / ps.calls;
    ps.p50_ms = sorted[sorted.size() / 2];
    ps.p95_ms = sorted[std::min(sorted.size() - 1, static_cast<size_t>(0.95 * sorted.size()))];
    ps.max_ms = sorted.back();
    ps.deadline_misses = deadline_misses_;
    ps.mean_split.encoder_ms = timing_sum_.encoder_ms / ps.calls;
    ps.mean_split.denoiser_ms = timing_sum_.denoiser_ms / ps.calls;
    ps.mean_split.guidance_ms = timing_sum_.guidance_ms / ps.calls;
    ps.mean_split.total_ms = timing_sum_.total_ms / ps.calls;
  }
  if (config_.open_loop) {
    for (RobotPlanCheck& check : plan_check_) {
      check.executed.steps = static_cast<int>(check.steps.size());
      for (const PlanStepCheck& s : check.steps) {
        const double lat = std::abs(s.executed_lateral), yaw = std::abs(s.executed_yaw_rate);
        check.executed.speed += s.executed_speed > scenario_.profile.v_max;
        check.executed.lateral += lat > scenario_.profile.v_lat_max;
        check.executed.yaw_rate += yaw > scenario_.profile.omega_max;
        check.executed.max_speed = std::max(check.executed.max_speed, s.executed_speed);
        check.executed.max_lateral = std::max(check.executed.max_lateral, lat);
        check.executed.max_yaw_rate = std::max(check.executed.max_yaw_rate, yaw);
      }
    }
    result_.plan_check = plan_check_;
  }
  result_.wall_seconds = Seconds(wall_begin, Clock::now());
  log_->WriteSummary(scenario_, config_, seed_, planner_.Name(), result_);
  if (hook_ != nullptr) hook_->OnFinish(result_);
  return result_;
}

}  // namespace

EpisodeResult RunEpisode(const Scenario& scenario, Planner& planner, const EpisodeConfig& config,
                         const std::string& out_dir, EpisodeHook* hook) {
  EpisodeRunner runner(scenario, planner, config, out_dir, hook);
  return runner.Run();
}

}  // namespace sage
