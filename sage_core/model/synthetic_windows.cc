#include "sage_core/model/synthetic_windows.h"

#include <cmath>
#include <random>

#include "world/safety_profile.h"

namespace sage {
namespace {

struct Track {
  std::array<Eigen::Vector2d, kObsSteps + kPredSteps> p;
};

// A path through `now` at t = 0 with speed v, heading h and turn rate w (rad/s).
Track CurvedTrack(const Eigen::Vector2d& now, double v, double h, double w) {
  Track track;
  for (int i = 0; i < kObsSteps + kPredSteps; ++i) {
    const double t = (i - (kObsSteps - 1)) * kStepDt;
    if (std::abs(w) < 1e-6) {
      track.p[i] = now + v * t * Eigen::Vector2d(std::cos(h), std::sin(h));
    } else {
      const double a = h + w * t;
      track.p[i] =
          now + (v / w) * Eigen::Vector2d(std::sin(a) - std::sin(h), -std::cos(a) + std::cos(h));
    }
  }
  return track;
}

}  // namespace

std::vector<SceneWindow> MakeSyntheticWindows(const SyntheticOptions& options) {
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double pi = std::acos(-1.0);
  std::vector<SceneWindow> windows;
  windows.reserve(options.num_windows);
  for (int n = 0; n < options.num_windows; ++n) {
    SceneWindow w;
    w.source = "synthetic";
    w.frame = n;
    w.observation.profile = *ProfileByName("eth_ucy");
    for (int j = 0; j < options.robots; ++j) {
      const Eigen::Vector2d now(2.0 * j + unit(rng), unit(rng));
      const double heading = 2.0 * pi * unit(rng);
      const Track track = CurvedTrack(now, options.speed * (0.8 + 0.4 * unit(rng)), heading,
                                      0.3 * (unit(rng) - 0.5));
      RobotObservation r;
      r.id = j;
      for (int t = 0; t < kObsSteps; ++t) {
        r.history[t] = track.p[t];
        r.valid[t] = true;
      }
      r.position = track.p[kObsSteps - 1];
      const Eigen::Vector2d d = track.p[kObsSteps - 1] - track.p[kObsSteps - 2];
      r.velocity = d / kStepDt;
      r.heading = std::atan2(d.y(), d.x());
      r.goal = track.p.back();
      w.observation.robots.push_back(r);
      FuturePositions future;
      for (int t = 0; t < kPredSteps; ++t) future[t] = track.p[kObsSteps + t];
      w.truth.robot_future.push_back(future);
      w.robot_track_ids.push_back(j);
      w.robot_roles.push_back(Role::kPha);
    }
    for (int i = 0; i < options.entities; ++i) {
      const bool cyclist = unit(rng) < options.hnaa_fraction;
      const double angle = 2.0 * pi * unit(rng), radius = 0.8 + 2.2 * unit(rng);
      const Eigen::Vector2d now = w.observation.robots[i % options.robots].position +
                                  radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      const double speed = (cyclist ? 3.0 : options.speed) * (0.6 + 0.8 * unit(rng));
      const Track track = CurvedTrack(now, speed, 2.0 * pi * unit(rng), 0.4 * (unit(rng) - 0.5));
      EntityObservation e;
      e.id = 100 + i;
      e.role = cyclist ? Role::kHnaa : Role::kPha;
      e.geometry = cyclist ? Eigen::Vector2d(1.8, 0.6) : Eigen::Vector2d(0.5, 0.5);
      // Some entities appear late: their first steps are invalid and hold the first valid
      // position (the Observation convention).
      const int first_valid = unit(rng) < 0.2 ? 1 + static_cast<int>(unit(rng) * 5) : 0;
      for (int t = 0; t < kObsSteps; ++t) {
        e.history[t] = track.p[std::max(t, first_valid)];
        e.valid[t] = t >= first_valid;
      }
      w.observation.entities.push_back(e);
      FuturePositions future;
      FutureMask valid;
      const int last_valid = unit(rng) < 0.2 ? 4 + static_cast<int>(unit(rng) * 7) : kPredSteps;
      for (int t = 0; t < kPredSteps; ++t) {
        valid[t] = t < last_valid;
        future[t] = track.p[kObsSteps + std::min(t, last_valid - 1)];
      }
      w.truth.entity_future.push_back(future);
      w.truth.entity_future_valid.push_back(valid);
    }
    windows.push_back(std::move(w));
  }
  return windows;
}

Observation MakeSyntheticObservation(int robots, int entities, uint64_t seed, double spread) {
  SyntheticOptions options;
  options.num_windows = 1;
  options.robots = robots;
  options.entities = 0;
  options.seed = seed;
  Observation o = MakeSyntheticWindows(options).front().observation;
  o.profile = *ProfileByName("sim");
  std::mt19937_64 rng(seed ^ 0x5eedULL);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double pi = std::acos(-1.0);
  for (int i = 0; i < entities; ++i) {
    const double angle = 2.0 * pi * unit(rng), radius = 0.6 + (spread - 0.6) * unit(rng);
    const Eigen::Vector2d now =
        o.robots[i % robots].position + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    const Track track = CurvedTrack(now, 1.2 * (0.6 + 0.8 * unit(rng)), 2.0 * pi * unit(rng), 0.0);
    EntityObservation e;
    e.id = 1000 + i;
    e.role = i % 10 == 9 ? Role::kHnaa : Role::kPha;
    e.geometry = e.role == Role::kHnaa ? Eigen::Vector2d(1.8, 0.6) : Eigen::Vector2d(0.5, 0.5);
    for (int t = 0; t < kObsSteps; ++t) {
      e.history[t] = track.p[t];
      e.valid[t] = true;
    }
    o.entities.push_back(e);
  }
  return o;
}

}  // namespace sage
