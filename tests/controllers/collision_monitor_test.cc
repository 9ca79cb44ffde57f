// The collision monitor against hand-computed gaps: what it lets through, what it slows, and
// that it never stops a robot for someone else's motion or for moving away.
#include "controllers/collision_monitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace sage {
namespace {

const Eigen::Vector2d kRobot(0.3, 0.25);  // the robot's outline, 0.6 x 0.5 m, halved

// A 40 m open arena: its walls are 20 m from the centre, out of every test's reach.
struct OpenArena {
  Layout layout = MakeLayout({LayoutType::kOpen, Eigen::Vector2d(40.0, 40.0)});
  Eigen::Vector2d center = 0.5 * (layout.min_corner + layout.max_corner);
};

// The monitor without its two reliefs: bodies move on at their velocities, no creep speed.
CollisionMonitorConfig Strict() {
  CollisionMonitorConfig config;
  config.horizon = 1.0;
  config.step = 0.1;
  config.margin = 0.05;
  config.predict_bodies = true;
  config.creep_speed = 0.0;
  return config;
}

MonitoredBody Person(const Eigen::Vector2d& p, const Eigen::Vector2d& v = Eigen::Vector2d::Zero()) {
  MonitoredBody b;
  b.position = p;
  b.velocity = v;
  b.radius = 0.25;
  return b;
}

TEST(CollisionMonitorTest, DistanceToBodyByHand) {
  MonitoredBody car;  // 4.5 x 1.8 m
  car.half_extents = Eigen::Vector2d(2.25, 0.9);
  EXPECT_NEAR(DistanceToBody(car, Eigen::Vector2d(3.0, 0.0)), 0.75, 1e-12);
  EXPECT_NEAR(DistanceToBody(car, Eigen::Vector2d(0.0, 0.0)), -0.9, 1e-12);
  EXPECT_NEAR(DistanceToBody(car, Eigen::Vector2d(5.25, 4.9)), 5.0, 1e-12);  // off a corner
  car.heading = M_PI / 2;                                                    // now 1.8 m along x
  EXPECT_NEAR(DistanceToBody(car, Eigen::Vector2d(3.0, 0.0)), 2.1, 1e-12);
  EXPECT_NEAR(DistanceToBody(Person(Eigen::Vector2d(1.0, 1.0)), Eigen::Vector2d(4.0, 5.0)), 4.75,
              1e-12);
  // Two boxes. The robot 3.25 m from the centre of the car turned along y: its face 2.95 m, the
  // car's 0.9 m from the centre.
  MonitoredBody robot;
  robot.half_extents = kRobot;
  robot.position = Eigen::Vector2d(3.25, 0.0);
  EXPECT_NEAR(DistanceBetween(car, robot), 2.05, 1e-12);
  car.heading = 0.0;  // along x: its end face 2.25 m out
  EXPECT_NEAR(DistanceBetween(car, robot), 0.7, 1e-12);
  // The robot turned 45 degrees reaches (0.3 + 0.25) / sqrt(2) towards the car with a corner.
  robot.heading = M_PI / 4;
  EXPECT_NEAR(DistanceBetween(car, robot), 1.0 - 0.55 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(DistanceBetween(robot, car), 1.0 - 0.55 / std::sqrt(2.0), 1e-12);
}

TEST(CollisionMonitorTest, SlowsTheRobotToKeepTheMarginToAStandingPerson) {
  const OpenArena arena;
  const CollisionMonitor monitor(Strict(), arena.layout);  // 1 s, 0.05 m
  const Pose2 pose{arena.center, 0.0};
  // Person 2 m ahead: the gap from the robot's front (0.3 m) is 2 - 0.3 - 0.25 = 1.45 m, so
  // 1 m/s for 1 s keeps 0.45 m.
  std::vector<MonitoredBody> bodies{Person(arena.center + Eigen::Vector2d(2.0, 0.0))};
  EXPECT_EQ(monitor.Limit(pose, kRobot, 1.0, 0.0, bodies).scale, 1.0);
  // 1.5 m ahead: the gap is 0.95 m; at s m/s it is 0.95 - s after 1 s, so s <= 0.90 keeps
  // 0.05 m. The bisection (to 1/64) lands on the largest multiple of 1/64 below: 57/64.
  bodies[0].position = arena.center + Eigen::Vector2d(1.5, 0.0);
  const CollisionMonitorResult slowed = monitor.Limit(pose, kRobot, 1.0, 0.0, bodies);
  EXPECT_NEAR(slowed.scale, 57.0 / 64.0, 1e-12);
  EXPECT_EQ(slowed.cause, CollisionMonitorResult::Cause::kBody);
  EXPECT_EQ(slowed.body, 0);
  // Beside the robot's course (0.8 m to its left: 0.3 m from its side as it passes) she is no
  // obstacle; its circumscribed circle (0.39 m) would have passed 0.16 m from her.
  bodies[0].position = arena.center + Eigen::Vector2d(1.0, 0.8);
  EXPECT_EQ(monitor.Limit(pose, kRobot, 1.0, 0.0, bodies).scale, 1.0);
}

TEST(CollisionMonitorTest, AVehicleIsItsBoxNotItsCircle) {
  const OpenArena arena;
  const CollisionMonitor monitor(Strict(), arena.layout);
  MonitoredBody car;
  car.half_extents = Eigen::Vector2d(2.25, 0.9);  // along x, 3 m ahead of a robot heading +y
  car.position = arena.center + Eigen::Vector2d(0.0, 3.1);
  const Pose2 pose{arena.center, M_PI / 2};
  // Gap 3.1 - 0.9 - 0.3 = 1.9 m: 2 m/s for 1 s leaves -0.1, s <= 0.925 leaves 0.05 (59/64 =
  // 0.922). Its circumscribed circle (2.42 m) would have left 0.38 m and slowed it to a sixth.
  EXPECT_NEAR(monitor.Limit(pose, kRobot, 2.0, 0.0, {car}).scale, 59.0 / 64.0, 1e-12);
}

TEST(CollisionMonitorTest, StopsARobotDrivingIntoSomeoneWhoWalksAtItButNeverForTheirMotion) {
  const OpenArena arena;
  const CollisionMonitor monitor(Strict(), arena.layout);
  const Pose2 pose{arena.center, 0.0};
  // A person 1.5 m ahead walking at the robot at 1 m/s: standing, the gap closes to -0.05 m
  // by itself; any forward speed closes it further, so the robot stands...
  const std::vector<MonitoredBody> oncoming{
      Person(arena.center + Eigen::Vector2d(1.5, 0.0), Eigen::Vector2d(-1.0, 0.0))};
  EXPECT_EQ(monitor.Limit(pose, kRobot, 0.5, 0.0, oncoming).scale, 0.0);
  // ...backing away is let through, and so is standing; turning on the spot is checked as any
  // motion (its corners would sweep towards her: it turns slower).
  EXPECT_EQ(monitor.Limit(pose, kRobot, -0.5, 0.0, oncoming).scale, 1.0);
  EXPECT_EQ(monitor.Limit(pose, kRobot, 0.0, 0.0, oncoming).scale, 1.0);
  EXPECT_LT(monitor.Limit(pose, kRobot, 0.0, 1.0, oncoming).omega_scale, 1.0);
  // Someone walking away faster than the robot follows is no reason to slow.
  const std::vector<MonitoredBody> leaving{
      Person(arena.center + Eigen::Vector2d(1.2, 0.0), Eigen::Vector2d(1.5, 0.0))};
  EXPECT_EQ(monitor.Limit(pose, kRobot, 1.0, 0.0, leaving).scale, 1.0);
}

TEST(CollisionMonitorTest, HeldBodiesAndACreepSpeedAreOptions) {
  const OpenArena arena;
  const Pose2 pose{arena.center, 0.0};
  const std::vector<MonitoredBody> oncoming{
      Person(arena.center + Eigen::Vector2d(1.5, 0.0), Eigen::Vector2d(-1.0, 0.0))};
  CollisionMonitorConfig held = Strict();
  held.predict_bodies = false;  // she is held 0.95 m from the robot's front: 0.5 m/s keeps 0.45
  EXPECT_EQ(CollisionMonitor(held, arena.layout).Limit(pose, kRobot, 0.5, 0.0, oncoming).scale,
            1.0);
  // 0.05 m from someone who stands, any forward motion closes in; with a creep speed the robot
  // edges on at it (0.08 of 1 m/s), and a command slower than it is left alone.
  const std::vector<MonitoredBody> close{Person(arena.center + Eigen::Vector2d(0.6, 0.0))};
  CollisionMonitorConfig creep = Strict();
  EXPECT_EQ(CollisionMonitor(creep, arena.layout).Limit(pose, kRobot, 1.0, 0.0, close).scale, 0.0);
  creep.creep_speed = 0.08;
  const CollisionMonitor creeping(creep, arena.layout);
  EXPECT_NEAR(creeping.Limit(pose, kRobot, 1.0, 0.0, close).scale, 0.08, 1e-12);
  EXPECT_EQ(creeping.Limit(pose, kRobot, 0.05, 0.0, close).scale, 1.0);
  // A teammate standing there does not make way: no creeping into it.
  MonitoredBody teammate = close[0];
  teammate.yields = false;
  EXPECT_EQ(creeping.Limit(pose, kRobot, 1.0, 0.0, {teammate}).scale, 0.0);
  // The robot itself, in the list, is passed over.
  EXPECT_EQ(creeping.Limit(pose, kRobot, 1.0, 0.0, {teammate}, /*self=*/0).scale, 1.0);
}

TEST(CollisionMonitorTest, LetsARobotInContactBackOutAndAlongAWallButNotIntoIt) {
  OpenArena arena;
  // A wall whose face is 0.28 m to the robot's left: its side is 0.03 m from it, inside the
  // margin already.
  Obstacle wall;
  wall.center = arena.center + Eigen::Vector2d(0.0, 0.38);
  wall.half_extents = Eigen::Vector2d(5.0, 0.1);
  arena.layout.obstacles.push_back(wall);
  const CollisionMonitor monitor(Strict(), arena.layout);
  const Pose2 pose{arena.center, 0.0};
  EXPECT_EQ(monitor.Limit(pose, kRobot, 1.0, 0.0, {}).scale, 1.0);              // along it
  const CollisionMonitorResult in = monitor.Limit(pose, kRobot, 1.0, 0.5, {});  // into it
  EXPECT_EQ(in.scale, 0.0);
  EXPECT_EQ(in.cause, CollisionMonitorResult::Cause::kWall);
  // Turning away swings its rear corner towards the wall (0.3 m behind the axle): a box, not a
  // circle. Half a metre from the wall it may turn.
  EXPECT_EQ(monitor.Limit(pose, kRobot, 1.0, -0.5, {}).scale, 0.0);
  const Pose2 clear{arena.center - Eigen::Vector2d(0.0, 0.5), 0.0};
  EXPECT_EQ(monitor.Limit(clear, kRobot, 1.0, -0.5, {}).scale, 1.0);
  // Turning on the spot swings its corners out by up to sqrt(0.3^2 + 0.25^2) - 0.25 = 0.14 m:
  // 0.03 m from the wall it may not (it stands, and turns slower), half a metre out it may.
  const CollisionMonitorResult spin = monitor.Limit(pose, kRobot, 0.0, 1.0, {});
  EXPECT_EQ(spin.scale, 0.0);
  EXPECT_LT(spin.omega_scale, 0.1);
  EXPECT_EQ(spin.cause, CollisionMonitorResult::Cause::kWall);
  EXPECT_EQ(monitor.Limit(clear, kRobot, 0.0, 1.0, {}).omega_scale, 1.0);
  // Overlapping a person (gap -0.05 m): backing out is free, pushing on is stopped.
  const std::vector<MonitoredBody> touching{Person(arena.center + Eigen::Vector2d(0.5, 0.0))};
  EXPECT_EQ(monitor.Limit(pose, kRobot, -0.3, 0.0, touching).scale, 1.0);
  EXPECT_EQ(monitor.Limit(pose, kRobot, 0.3, 0.0, touching).scale, 0.0);
  // The creep speed edges on at people, never into the wall.
  CollisionMonitorConfig creep = Strict();
  creep.creep_speed = 0.08;
  const CollisionMonitor creeping(creep, arena.layout);
  EXPECT_EQ(creeping.Limit(pose, kRobot, 1.0, 0.5, {}).scale, 0.0);
  EXPECT_NEAR(creeping.Limit(pose, kRobot, 1.0, 0.0, touching).scale, 0.08, 1e-12);
}

TEST(CollisionMonitorTest, RefusesABadConfigNamingTheField) {
  const OpenArena arena;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto message = [&](const CollisionMonitorConfig& config) {
    try {
      CollisionMonitor monitor(config, arena.layout);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const auto with = [](double horizon, double step, double margin) {
    CollisionMonitorConfig config;
    config.horizon = horizon;
    config.step = step;
    config.margin = margin;
    return config;
  };
  EXPECT_EQ(message(with(nan, 0.1, 0.05)),
            "collision monitor: horizon: must be positive and finite");
  EXPECT_EQ(message(with(1.0, 0.0, 0.05)), "collision monitor: step: must be positive and finite");
  EXPECT_EQ(message(with(0.05, 0.1, 0.05)), "collision monitor: step: must not exceed the horizon");
  EXPECT_EQ(message(with(1.0, 0.1, -0.01)),
            "collision monitor: margin: must be non-negative and finite");
  EXPECT_EQ(message(with(1.0, 0.1, 0.0)), "accepted");
  EXPECT_EQ(message(CollisionMonitorConfig{}), "accepted");
  CollisionMonitorConfig fast = Strict();
  fast.creep_speed = 0.2;  // above the at-fault threshold: it would drive into people
  EXPECT_EQ(message(fast), "collision monitor: creep_speed: must lie in [0, 0.1] m/s");
}

}  // namespace
}  // namespace sage
