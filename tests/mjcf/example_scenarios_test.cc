// The example scenarios scenarios/<layout>.json: valid, canonical, loadable by MuJoCo, and
// solvable (robot paths conflict, but nothing parks on a goal or stands on a start).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <set>
#include <string>

#include "mjcf/scene_builder.h"
#include "mjcf/scene_names.h"
#include "tests/mjcf/mjcf_test_util.h"
#include "world/layout.h"
#include "world/scenario.h"
#include "world/scenario_routes.h"
#include "world/time_limit.h"

namespace sage {
namespace {

using testing::ExpectSameScenario;
using testing::Id;
using testing::LoadMjcf;
using testing::ModelPtr;
using testing::ReadText;

std::string ExamplePath(LayoutType type) {
  return std::string(SAGE_SOURCE_DIR) + "/scenarios/" + std::string(LayoutName(type)) + ".json";
}

double RobotRadius() {
  return CircumscribedRadius(TraitsOf(Role::kRobot).length, TraitsOf(Role::kRobot).width);
}

double EntityRadius(const EntitySpec& e) {
  const Eigen::Vector2d g = EntityGeometry(e);
  return CircumscribedRadius(g.x(), g.y());
}

// Smallest distance between segments ab and cd (sampled finely; exact enough for a test of
// "these paths conflict").
double SegmentDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  double best = 1e9;
  for (int i = 0; i <= 400; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (i / 400.0);
    const Eigen::Vector2d cd = d - c;
    const double t = std::clamp((p - c).dot(cd) / cd.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - (c + t * cd)).norm());
  }
  return best;
}

class ExampleScenarioTest : public ::testing::TestWithParam<LayoutType> {};

TEST_P(ExampleScenarioTest, ParsesWithTheRightLayoutAndContent) {
  const Scenario s = LoadScenario(ExamplePath(GetParam()));
  EXPECT_EQ(s.name, LayoutName(GetParam()));
  EXPECT_EQ(s.layout.type, GetParam());
  // The duration is only a cap: it leaves every robot the protocol's time limit.
  for (const Route& route : ScenarioRoutes(s, MakeLayout(s.layout))) {
    EXPECT_LE(UncappedRobotTimeLimit(s.time_limit, route.Length(), kRouteCruiseSpeed), s.duration);
  }
  EXPECT_LE(s.duration, 120.0);
  EXPECT_GE(s.robots.size(), 2u);
  EXPECT_LE(s.robots.size(), 3u);
  std::set<Role> roles;
  int replayed = 0, simulated = 0;
  for (const EntitySpec& e : s.entities) {
    roles.insert(e.role);
    replayed += e.trajectory.has_value();
    simulated += e.behaviour.has_value();
  }
  EXPECT_GE(roles.size(), 2u) << "entities of mixed roles";
  EXPECT_GT(replayed, 0);
  EXPECT_GT(simulated, 0);
}

TEST_P(ExampleScenarioTest, IsCanonicalAndRoundTripsByteForByte) {
  const std::string path = ExamplePath(GetParam());
  const std::string file = ReadText(path);
  const Scenario s = LoadScenario(path);
  const std::string once = ScenarioToJson(s);
  const Scenario again = ParseScenario(once, "round-trip");
  ExpectSameScenario(again, s);
  EXPECT_EQ(ScenarioToJson(again), once);
  EXPECT_EQ(file, once) << path << " is not in canonical form (rewrite it with SaveScenario)";
}

TEST_P(ExampleScenarioTest, RobotPathsConflict) {
  const Scenario s = LoadScenario(ExamplePath(GetParam()));
  double closest = 1e9;
  for (size_t i = 0; i < s.robots.size(); ++i) {
    for (size_t j = i + 1; j < s.robots.size(); ++j) {
      closest = std::min(closest, SegmentDistance(s.robots[i].start, s.robots[i].goal,
                                                  s.robots[j].start, s.robots[j].goal));
    }
  }
  EXPECT_LT(closest, 2.0 * RobotRadius()) << "no two straight start-goal paths come close";
}

TEST_P(ExampleScenarioTest, NothingStandsOnAStartOrAnotherEntityOrParksOnAGoal) {
  const Scenario s = LoadScenario(ExamplePath(GetParam()));
  const Layout layout = MakeLayout(s.layout);
  for (size_t k = 0; k < s.entities.size(); ++k) {
    SCOPED_TRACE(s.entities[k].name);
    const EntitySpec& e = s.entities[k];
    const double clear = EntityRadius(e) + RobotRadius();
    const Eigen::Vector2d at_start = EntityInitialPose(e).position;
    for (const RobotSpec& r : s.robots) {
      EXPECT_GT((at_start - r.start).norm(), clear) << r.name << " start";
    }
    // No entity starts inside another's footprint (half widths: the narrowest extent).
    for (size_t other = 0; other < k; ++other) {
      const EntitySpec& o = s.entities[other];
      const double apart = 0.5 * (EntityGeometry(e).y() + EntityGeometry(o).y());
      EXPECT_GT((at_start - EntityInitialPose(o).position).norm(), apart) << o.name;
    }
    if (!e.trajectory) continue;
    // A replayed entity holds its last point for the rest of the episode.
    const Eigen::Vector2d parked = e.trajectory->points.back();
    for (const RobotSpec& r : s.robots) {
      EXPECT_GT((parked - r.goal).norm(), clear) << r.name << " goal";
    }
    // Replayed motion keeps the entity's body out of the walls.
    for (const Eigen::Vector2d& p : e.trajectory->points) {
      ASSERT_GE(layout.Clearance(p), 0.5 * EntityGeometry(e).y()) << p.transpose();
    }
  }
}

TEST_P(ExampleScenarioTest, BuildsASceneThatMuJoCoLoads) {
  const Scenario s = LoadScenario(ExamplePath(GetParam()));
  const ModelPtr m = LoadMjcf(BuildSceneMjcf(s));
  ASSERT_NE(m, nullptr);
  const int nr = static_cast<int>(s.robots.size());
  const int ne = static_cast<int>(s.entities.size());
  const int walls = static_cast<int>(MakeLayout(s.layout).obstacles.size());
  EXPECT_EQ(m->nbody, 1 + 3 * nr + ne);
  EXPECT_EQ(m->ngeom, 1 + walls + 8 * nr + ne);
  EXPECT_EQ(m->npair, nr * (4 + 3 * (walls + ne)) + 9 * nr * (nr - 1) / 2);
  EXPECT_EQ(m->nu, 2 * nr);
  EXPECT_EQ(m->nmocap, ne);
  for (int i = 0; i < nr; ++i) {
    const int body = Id(m.get(), mjOBJ_BODY, RobotBodyName(i));
    ASSERT_GE(body, 0);
    EXPECT_DOUBLE_EQ(m->body_pos[3 * body], s.robots[i].start.x());
    EXPECT_DOUBLE_EQ(m->body_pos[3 * body + 1], s.robots[i].start.y());
    const int left = Id(m.get(), mjOBJ_BODY, RobotWheelBodyName(i, WheelSide::kLeft));
    const int right = Id(m.get(), mjOBJ_BODY, RobotWheelBodyName(i, WheelSide::kRight));
    EXPECT_NEAR(m->body_pos[3 * left + 1] - m->body_pos[3 * right + 1], s.robot_model.track_width,
                1e-12);
    const int wheel = Id(m.get(), mjOBJ_GEOM, RobotWheelGeomName(i, WheelSide::kLeft));
    EXPECT_NEAR(m->geom_size[3 * wheel], s.robot_model.wheel_radius, 1e-12);
  }
  for (int k = 0; k < ne; ++k) {
    EXPECT_GE(Id(m.get(), mjOBJ_GEOM, EntityGeomName(k)), 0) << k;
  }
}

INSTANTIATE_TEST_SUITE_P(AllLayouts, ExampleScenarioTest, ::testing::ValuesIn(AllLayouts()),
                         [](const ::testing::TestParamInfo<LayoutType>& info) {
                           std::string name(LayoutName(info.param));
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

TEST(CrossingScenarioTest, IsTheMainJob) {
  const Scenario s = LoadScenario(std::string(SAGE_SOURCE_DIR) + "/scenarios/crossing.json");
  EXPECT_EQ(s.robots.size(), 3u);
  EXPECT_GE(s.entities.size(), 10u);
  EXPECT_LE(s.entities.size(), 14u);
  int cyclists = 0, cars = 0;
  for (const EntitySpec& e : s.entities) {
    cyclists += e.role == Role::kHnaa;
    cars += e.role == Role::kSsaa;
  }
  EXPECT_GE(cyclists, 1);
  EXPECT_GE(cars, 1);
}

}  // namespace
}  // namespace sage
