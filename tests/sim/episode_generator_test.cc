#include "sage_core/sim/episode_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "controllers/velocity_kinematics.h"
#include "sage_core/sim/scenario_windows.h"

namespace sage {
namespace {

std::vector<std::string> Episodes(const EpisodeGeneratorConfig& config, int count) {
  const EpisodeGenerator generator(config);
  std::vector<std::string> out;
  for (int i = 0; i < count; ++i) out.push_back(ScenarioToJson(generator.Generate(i)));
  return out;
}

double Radius(const EntitySpec& e) {
  const Eigen::Vector2d g = EntityGeometry(e);
  return CircumscribedRadius(g.x(), g.y());
}

TEST(EpisodeGenerator, SameSeedGivesIdenticalEpisodesAndOtherSeedsDiffer) {
  EpisodeGeneratorConfig config;
  config.seed = 3;
  const std::vector<std::string> a = Episodes(config, 6);
  EXPECT_EQ(a, Episodes(config, 6));
  config.seed = 4;
  EXPECT_NE(a, Episodes(config, 6));
  config.seed = 3;
  config.split = EpisodeSplit::kTest;
  EXPECT_NE(a, Episodes(config, 6));
  // Episodes are independent of each other: episode 4 alone equals episode 4 of the batch.
  config.split = EpisodeSplit::kTrain;
  const EpisodeGenerator generator(config);
  EXPECT_EQ(ScenarioToJson(generator.Generate(4)), a[4]);
  EXPECT_NE(generator.EpisodeSeed(0), generator.EpisodeSeed(1));
}

// One line of JSON per episode, byte-identical for the same seed, read back to the same scenario.
TEST(EpisodeGenerator, JsonLinesAreCompactAndRoundTrip) {
  EpisodeGeneratorConfig config;
  config.set = EpisodeSet::kSocialGym;
  config.seed = 12;
  const EpisodeGenerator a(config), b(config);
  for (uint64_t i = 0; i < 5; ++i) {
    const Scenario s = a.Generate(i);
    const std::string line = EpisodeJsonLine(s);
    EXPECT_EQ(line.find('\n'), std::string::npos);
    EXPECT_EQ(line, EpisodeJsonLine(b.Generate(i)));
    const Scenario back = ParseScenario(line, "line " + std::to_string(i));
    EXPECT_EQ(ScenarioToJson(back), ScenarioToJson(s));
    EXPECT_EQ(back.entities.size(), s.entities.size());
  }
}

TEST(EpisodeGenerator, LayoutsCycleThroughTheSet) {
  EpisodeGeneratorConfig config;
  const EpisodeGenerator controlled(config);
  EXPECT_EQ(controlled.LayoutOf(0), LayoutType::kOpen);
  EXPECT_EQ(controlled.LayoutOf(4), LayoutType::kIntersection);
  EXPECT_EQ(controlled.LayoutOf(7), LayoutType::kCorridor);
  config.set = EpisodeSet::kSocialGym;
  const EpisodeGenerator socialgym(config);
  EXPECT_EQ(socialgym.LayoutOf(3), LayoutType::kRoundabout);
  EXPECT_EQ(socialgym.Generate(1).layout.type, LayoutType::kHallway);
}

// t = 0: every body inside the arena and clear of every wall by its radius, no two bodies
// overlapping, robots' goals free; robots in the configured range; profile "sim".
TEST(EpisodeGenerator, EpisodesStartClearOfWallsAndOfEachOther) {
  for (EpisodeSet set : {EpisodeSet::kControlled, EpisodeSet::kSocialGym}) {
    EpisodeGeneratorConfig config;
    config.set = set;
    config.seed = 1;
    config.min_robots = 1;
    config.max_robots = 20;
    config.steps = 2;
    const EpisodeGenerator generator(config);
    for (uint64_t i = 0; i < 10; ++i) {
      const Scenario s = generator.Generate(i);
      const Layout layout = MakeLayout(s.layout);
      EXPECT_EQ(s.profile.name, "sim");
      ASSERT_GE(s.robots.size(), 1u);
      ASSERT_LE(s.robots.size(), 20u);
      EXPECT_GT(s.entities.size(), 20u) << s.name;
      std::vector<std::pair<Eigen::Vector2d, double>> bodies;
      const double robot_radius = CircumscribedRadius(0.6, 0.5);
      for (const RobotSpec& r : s.robots) {
        EXPECT_TRUE(layout.IsFree(r.start, robot_radius)) << s.name << " " << r.name;
        EXPECT_TRUE(layout.IsFree(r.goal, robot_radius)) << s.name << " " << r.name;
        EXPECT_GT((r.goal - r.start).norm(), 3.0);
        ASSERT_TRUE(r.expert.has_value());
        EXPECT_EQ(r.expert->points.front(), r.start);
        bodies.emplace_back(r.start, robot_radius);
      }
      std::map<Role, int> roles;
      for (const EntitySpec& e : s.entities) {
        ASSERT_TRUE(e.trajectory.has_value());
        ASSERT_TRUE(e.behaviour.has_value());
        EXPECT_EQ(e.trajectory->points.front(), e.behaviour->start);
        EXPECT_GT(e.behaviour->desired_speed, 0.0);
        EXPECT_TRUE(layout.IsFree(e.behaviour->start, Radius(e))) << s.name << " " << e.name;
        for (const auto& w : e.behaviour->waypoints) EXPECT_TRUE(layout.IsFree(w, Radius(e)));
        bodies.emplace_back(e.behaviour->start, Radius(e));
        ++roles[e.role];
      }
      for (size_t a = 0; a < bodies.size(); ++a) {
        for (size_t b = 0; b < a; ++b) {
          EXPECT_GT((bodies[a].first - bodies[b].first).norm(), bodies[a].second + bodies[b].second)
              << s.name << " bodies " << a << " and " << b;
        }
      }
      // Walkers always; vehicles only where their footprint fits the flows.
      EXPECT_GT(roles[Role::kPha], 0);
      const bool wide =
          s.layout.type == LayoutType::kOpen || s.layout.type == LayoutType::kCrossing ||
          s.layout.type == LayoutType::kOpenCrowd || s.layout.type == LayoutType::kRoundabout;
      if (!wide) {
        EXPECT_EQ(roles[Role::kSsaa], 0) << s.name;
      }
    }
  }
}

// The expert's recorded futures satisfy SPEC section 3 limits in every window. A robot that has
// arrived stands still: a zero velocity has no heading (atan2(0, eps) = 0), so the check runs on
// the moving part of each future and requires the rest to be exactly zero.
TEST(EpisodeGenerator, ExpertFuturesAreKinematicallyFeasible) {
  int windows_checked = 0, steps_checked = 0, stopped_steps = 0;
  for (EpisodeSet set : {EpisodeSet::kControlled, EpisodeSet::kSocialGym}) {
    EpisodeGeneratorConfig config;
    config.set = set;
    config.seed = 2;
    config.steps = 40;
    const EpisodeGenerator generator(config);
    for (uint64_t i = 0; i < 5; ++i) {
      const Scenario s = generator.Generate(i);
      for (const SceneWindow& w : ScenarioWindows(s)) {
        ++windows_checked;
        for (size_t r = 0; r < w.observation.robots.size(); ++r) {
          const RobotObservation& robot = w.observation.robots[r];
          if (robot.velocity.norm() == 0.0) continue;  // arrived before t0: no heading
          std::vector<Eigen::Vector2d> v;
          Eigen::Vector2d previous = robot.position;
          bool stopped = false;
          for (const Eigen::Vector2d& p : w.truth.robot_future[r]) {
            const Eigen::Vector2d step = (p - previous) / kStepDt;
            previous = p;
            if (step.norm() == 0.0) stopped = true;
            if (stopped) {
              EXPECT_EQ(step.norm(), 0.0) << s.name << ": moved after stopping";
              ++stopped_steps;
            } else {
              v.push_back(step);
            }
          }
          const auto counts = CountKinematicViolations(
              ComputeVelocityKinematics(v, robot.heading, kStepDt),
              KinematicLimits{s.profile.v_max, s.profile.v_lat_max, s.profile.omega_max});
          EXPECT_TRUE(counts.feasible())
              << s.name << " t0 " << w.observation.time << " robot " << r << ": max speed "
              << counts.max_speed << ", lateral " << counts.max_lateral << ", yaw rate "
              << counts.max_yaw_rate;
          steps_checked += counts.steps;
          // The robot model's acceleration limits (the tracker's) hold between the recorded
          // chords too: speed changes within linear_acceleration_max, chord yaw rates (the mean
          // of two commands) within angular_acceleration_max. The 0.05 allows for the chord of
          // an arc being slightly shorter than the arc.
          const RobotModelSpec limits;
          double previous_yaw_rate = 0.0;
          for (size_t t = 1; t < v.size(); ++t) {
            const double dv = (v[t].norm() - v[t - 1].norm()) / kStepDt;
            EXPECT_LE(std::abs(dv), limits.linear_acceleration_max + 0.05)
                << s.name << " t0 " << w.observation.time << " robot " << r << " step " << t;
            const double yaw_rate =
                WrapAngle(std::atan2(v[t].y(), v[t].x()) - std::atan2(v[t - 1].y(), v[t - 1].x())) /
                kStepDt;
            if (t >= 2) {
              EXPECT_LE(std::abs(yaw_rate - previous_yaw_rate) / kStepDt,
                        limits.angular_acceleration_max + 0.05)
                  << s.name << " t0 " << w.observation.time << " robot " << r << " step " << t;
            }
            previous_yaw_rate = yaw_rate;
          }
          if (!v.empty()) {
            // omega^1 is not charged by the convention; the expert keeps it within limits too.
            const double theta1 = std::atan2(v[0].y(), v[0].x() + kHeadingEpsilon);
            EXPECT_LE(std::abs(WrapAngle(theta1 - robot.heading)) / kStepDt,
                      s.profile.omega_max + 1e-9);
          }
        }
      }
    }
  }
  EXPECT_EQ(windows_checked, 10 * 21);
  EXPECT_GT(steps_checked, 10 * 21 * 3 * 6);
  RecordProperty("stopped_steps", stopped_steps);
}

// Entities stay inside the arena over a long episode (walls repel, waypoints are free).
TEST(EpisodeGenerator, AgentsStayInsideTheArena) {
  for (EpisodeSet set : {EpisodeSet::kControlled, EpisodeSet::kSocialGym}) {
    EpisodeGeneratorConfig config;
    config.set = set;
    config.seed = 9;
    config.steps = 60;
    const EpisodeGenerator generator(config);
    for (uint64_t i = 0; i < 5; ++i) {
      const Scenario s = generator.Generate(i);
      const Layout layout = MakeLayout(s.layout);
      int deep = 0, total = 0;
      for (const EntitySpec& e : s.entities) {
        for (const Eigen::Vector2d& p : e.trajectory->points) {
          ++total;
          EXPECT_GE(p.x(), layout.min_corner.x()) << s.name;
          EXPECT_LE(p.x(), layout.max_corner.x()) << s.name;
          EXPECT_GE(p.y(), layout.min_corner.y()) << s.name;
          EXPECT_LE(p.y(), layout.max_corner.y()) << s.name;
          deep += layout.Clearance(p) < 0.0;  // centre inside a wall
        }
      }
      EXPECT_EQ(deep, 0) << s.name << " of " << total;
      for (const RobotSpec& r : s.robots) {
        for (const Eigen::Vector2d& p : r.expert->points) {
          EXPECT_GT(layout.Clearance(p), 0.0) << s.name << " " << r.name;
        }
      }
    }
  }
}

TEST(EpisodeGenerator, InvalidConfigurationsAreRejected) {
  EpisodeGeneratorConfig config;
  config.min_robots = 4;
  config.max_robots = 3;
  EXPECT_THROW(EpisodeGenerator{config}, std::invalid_argument);
  config = EpisodeGeneratorConfig();
  config.sim_dt = 0.3;
  EXPECT_THROW(EpisodeGenerator{config}, std::invalid_argument);
  config = EpisodeGeneratorConfig();
  config.role_mix = {0, 0, 0};
  EXPECT_THROW(EpisodeGenerator{config}, std::invalid_argument);
}

}  // namespace
}  // namespace sage
