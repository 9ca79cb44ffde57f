#include "harness/recording_hook.h"

#include <cmath>
#include <cstdio>

namespace sage {
namespace {

constexpr double kTrailPeriod = 0.2;     // s between trail points
constexpr size_t kTrailPoints = 150;     // 30 s of trail
constexpr size_t kMaxSampledPlans = 20;  // per robot

Polyline PlanPolyline(const Eigen::Vector2d& origin, const VelocitySequence& v) {
  Polyline line;
  line.points.push_back(origin);
  for (const Eigen::Vector2d& p : IntegratePositions(origin, v)) line.points.push_back(p);
  return line;
}

void AppendTrail(Polyline& trail, const Eigen::Vector2d& p) {
  trail.points.push_back(p);
  if (trail.points.size() > kTrailPoints) trail.points.erase(trail.points.begin());
}

}  // namespace

RecordingHook::RecordingHook(const RecorderOptions& options)
    : options_(options), recorder_(std::make_unique<EpisodeRecorder>(options)) {}

void RecordingHook::OnStart(const mjModel&, const Scenario& scenario, const Layout&) {
  goals_.clear();
  for (const RobotSpec& r : scenario.robots) goals_.push_back(r.goal);
  robot_trails_.assign(scenario.robots.size(), Polyline{});
  entity_trails_.assign(scenario.entities.size(), Polyline{});
  next_trail_time_ = 0.0;
}

OverlayFrame RecordingHook::BuildOverlay(const EpisodeFrame& frame) {
  const TickSnapshot& tick = *frame.tick;
  OverlayFrame o;
  o.time = tick.time;
  o.planner = frame.planner;
  o.goals = goals_;
  for (const RobotTickState& r : tick.robots) o.robots.push_back(r.pose.position);
  if (frame.routes != nullptr) {
    for (const Route& route : *frame.routes)
      o.routes.push_back(Polyline{route.points, std::nullopt});
  }
  if (frame.plan != nullptr && frame.plan_origins.size() == tick.robots.size()) {
    const PlanSet& plan = *frame.plan;
    const size_t samples = std::min(plan.robot_samples.size(), kMaxSampledPlans);
    if (plan.robot_samples.size() > 1) {
      for (size_t s = 0; s < samples; ++s) {
        for (size_t j = 0; j < plan.robot_samples[s].size(); ++j) {
          o.sampled_plans.push_back(PlanPolyline(frame.plan_origins[j], plan.robot_samples[s][j]));
        }
      }
    }
    const bool compared = !plan.unguided_robot_samples.empty();
    for (size_t j = 0; j < plan.chosen.size(); ++j) {
      Polyline chosen = PlanPolyline(frame.plan_origins[j], plan.chosen[j]);
      if (compared) {
        o.guided_plans.push_back(chosen);
        const size_t s =
            std::min<size_t>(plan.chosen_sample, plan.unguided_robot_samples.size() - 1);
        o.unguided_plans.push_back(
            PlanPolyline(frame.plan_origins[j], plan.unguided_robot_samples[s][j]));
      } else {
        o.executed_plans.push_back(chosen);
      }
    }
  }
  for (const EntityState& e : *tick.entities) {
    const RoleTraits& traits = TraitsOf(e.role);
    o.ellipses.push_back({e.position, e.heading, traits.sigma_lon, traits.sigma_lat, e.role});
  }
  o.robot_trails = robot_trails_;
  o.entity_trails = entity_trails_;
  for (const ViolationMonitor::Active& a : frame.monitor->active()) {
    Highlight h;
    h.position = a.where;
    switch (a.kind) {
      case ViolationKind::kContactEntity:
      case ViolationKind::kContactRobot:
      case ViolationKind::kContactWall:
        h.kind = Highlight::Kind::kContact;
        break;
      case ViolationKind::kMarginBreach:
        h.kind = Highlight::Kind::kMarginBreach;
        break;
      case ViolationKind::kSocialIntrusion:
      case ViolationKind::kPersonalSpace:
        h.kind = Highlight::Kind::kIntrusion;
        break;
      default:
        continue;  // kinematic violations show in the text
    }
    o.highlights.push_back(h);
  }
  const auto& c = frame.monitor->counts();
  auto count = [&](ViolationKind k) { return std::to_string(c[static_cast<int>(k)]); };
  const int contacts = c[static_cast<int>(ViolationKind::kContactEntity)] +
                       c[static_cast<int>(ViolationKind::kContactRobot)] +
                       c[static_cast<int>(ViolationKind::kContactWall)];
  const int kinematic = c[static_cast<int>(ViolationKind::kSpeed)] +
                        c[static_cast<int>(ViolationKind::kLateralSlip)] +
                        c[static_cast<int>(ViolationKind::kYawRate)];
  int reached = 0;
  for (const RobotTickState& r : tick.robots) reached += r.reached;
  o.text = {{"contacts", std::to_string(contacts)},
            {"margin breaches", count(ViolationKind::kMarginBreach)},
            {"social intrusions", count(ViolationKind::kSocialIntrusion)},
            {"personal space", count(ViolationKind::kPersonalSpace)},
            {"kinematic", std::to_string(kinematic)},
            {"at goal", std::to_string(reached) + "/" + std::to_string(tick.robots.size())}};
  if (frame.plan != nullptr && !frame.plan->choice.empty())
    o.text.push_back({"plan", frame.plan->choice});
  return o;
}

void RecordingHook::OnTick(const mjModel& model, const mjData& data, const EpisodeFrame& frame) {
  const TickSnapshot& tick = *frame.tick;
  if (tick.time + 1e-9 >= next_trail_time_) {
    for (size_t j = 0; j < tick.robots.size(); ++j) {
      AppendTrail(robot_trails_[j], tick.robots[j].pose.position);
    }
    for (size_t k = 0; k < tick.entities->size(); ++k) {
      AppendTrail(entity_trails_[k], (*tick.entities)[k].position);
    }
    next_trail_time_ += kTrailPeriod;
  }
  if (recorder_->Due(data.time)) recorder_->Capture(&model, &data, BuildOverlay(frame));
}

void RecordingHook::OnFinish(const EpisodeResult&) { stats_ = recorder_->Finish(); }

}  // namespace sage
