#include "mjcf/scene_builder.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>

#include "mjcf/scene_names.h"
#include "tests/mjcf/mjcf_test_util.h"
#include "world/layout.h"
#include "world/roles.h"

namespace sage {
namespace {

using testing::DataPtr;
using testing::Id;
using testing::LoadMjcf;
using testing::ModelPtr;
using testing::ReadText;
using testing::ScratchDir;

// Two robots and one entity of each role in the open layout.
Scenario SmallScenario() {
  Scenario s;
  s.name = "small";
  s.duration = 10.0;
  s.layout.type = LayoutType::kOpen;
  RobotSpec a;
  a.name = "a";
  a.start = Eigen::Vector2d(-5.0, 0.0);
  a.goal = Eigen::Vector2d(5.0, 0.0);
  RobotSpec b;
  b.name = "b";
  b.start = Eigen::Vector2d(0.0, -5.0);
  b.yaw = M_PI / 2;
  b.goal = Eigen::Vector2d(0.0, 5.0);
  s.robots = {a, b};
  EntitySpec walker;
  walker.name = "walker";
  walker.role = Role::kPha;
  walker.behaviour = SocialForceBehaviour{{3.0, 3.0}, {{-3.0, 3.0}}, 0.0, 0.0, false};
  EntitySpec cyclist;
  cyclist.name = "cyclist";
  cyclist.role = Role::kHnaa;
  // Starts at t0 = 2 s: at t = 0 it waits at its first point, facing +y.
  cyclist.trajectory = TimedTrajectory{2.0, 0.4, {{6.0, -6.0}, {6.0, -5.0}, {6.0, -4.0}}};
  EntitySpec car;
  car.name = "car";
  car.role = Role::kSsaa;
  car.geometry = Eigen::Vector2d(4.0, 1.6);
  // Already moving at t = 0 (t0 = -0.4 s), towards -x.
  car.trajectory = TimedTrajectory{-0.4, 0.4, {{-2.0, -7.0}, {-3.0, -7.0}, {-4.0, -7.0}}};
  s.entities = {walker, cyclist, car};
  return s;
}

TEST(SceneBuilderTest, NamesAndCountsFollowTheConvention) {
  const Scenario s = SmallScenario();
  const ModelPtr m = LoadMjcf(BuildSceneMjcf(s));
  ASSERT_NE(m, nullptr);
  const int walls = static_cast<int>(MakeLayout(s.layout).obstacles.size());
  EXPECT_EQ(m->nbody, 1 + 3 * 2 + 3);  // world, (chassis + 2 wheels) per robot, entities
  // floor, walls, 8 per robot (chassis, marker, 2 casters, 2 tyres and their boxes), one per
  // entity
  EXPECT_EQ(m->ngeom, 1 + walls + 8 * 2 + 3);
  // Per robot: 4 floor pairs and its 3 body geoms with each wall and entity; 3 x 3 between them.
  EXPECT_EQ(m->npair, 2 * (4 + 3 * (walls + 3)) + 9);
  EXPECT_EQ(m->nu, 4);
  EXPECT_EQ(m->njnt, 3 * 2);
  EXPECT_EQ(m->nmocap, 3);
  EXPECT_EQ(m->nsite, 2);
  EXPECT_EQ(m->ncam, 1 + 2);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.002);
  EXPECT_GE(Id(m.get(), mjOBJ_GEOM, kFloorGeomName), 0);
  EXPECT_GE(Id(m.get(), mjOBJ_CAMERA, kOverviewCameraName), 0);
  for (int n = 0; n < walls; ++n) EXPECT_GE(Id(m.get(), mjOBJ_GEOM, WallGeomName(n)), 0) << n;
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    const int body = Id(m.get(), mjOBJ_BODY, RobotBodyName(i));
    ASSERT_GE(body, 0);
    const int root = Id(m.get(), mjOBJ_JOINT, RobotRootJointName(i));
    ASSERT_GE(root, 0);
    EXPECT_EQ(m->jnt_type[root], mjJNT_FREE);
    EXPECT_EQ(m->jnt_bodyid[root], body);
    EXPECT_EQ(m->geom_bodyid[Id(m.get(), mjOBJ_GEOM, RobotChassisGeomName(i))], body);
    EXPECT_EQ(m->geom_bodyid[Id(m.get(), mjOBJ_GEOM, RobotCasterGeomName(i, true))], body);
    EXPECT_EQ(m->geom_bodyid[Id(m.get(), mjOBJ_GEOM, RobotCasterGeomName(i, false))], body);
    EXPECT_GE(Id(m.get(), mjOBJ_GEOM, RobotMarkerGeomName(i)), 0);
    for (const WheelSide side : {WheelSide::kLeft, WheelSide::kRight}) {
      const int wheel = Id(m.get(), mjOBJ_BODY, RobotWheelBodyName(i, side));
      ASSERT_GE(wheel, 0);
      EXPECT_EQ(m->body_parentid[wheel], body);
      const int joint = Id(m.get(), mjOBJ_JOINT, RobotWheelJointName(i, side));
      ASSERT_GE(joint, 0);
      EXPECT_EQ(m->jnt_type[joint], mjJNT_HINGE);
      EXPECT_EQ(m->jnt_bodyid[joint], wheel);
      EXPECT_EQ(m->geom_bodyid[Id(m.get(), mjOBJ_GEOM, RobotWheelGeomName(i, side))], wheel);
      const int motor = Id(m.get(), mjOBJ_ACTUATOR, RobotMotorName(i, side));
      ASSERT_GE(motor, 0);
      EXPECT_EQ(m->actuator_trnid[2 * motor], joint);
    }
    const int goal = Id(m.get(), mjOBJ_SITE, RobotGoalSiteName(i));
    ASSERT_GE(goal, 0);
    EXPECT_DOUBLE_EQ(m->site_pos[3 * goal + 0], s.robots[i].goal.x());
    EXPECT_DOUBLE_EQ(m->site_pos[3 * goal + 1], s.robots[i].goal.y());
    const int chase = Id(m.get(), mjOBJ_CAMERA, RobotChaseCameraName(i));
    ASSERT_GE(chase, 0);
    EXPECT_EQ(m->cam_mode[chase], mjCAMLIGHT_TRACKCOM);
    EXPECT_EQ(m->cam_bodyid[chase], body);
  }
  for (int k = 0; k < 3; ++k) {
    const int body = Id(m.get(), mjOBJ_BODY, EntityBodyName(k));
    ASSERT_GE(body, 0);
    EXPECT_GE(m->body_mocapid[body], 0);
    EXPECT_EQ(m->geom_bodyid[Id(m.get(), mjOBJ_GEOM, EntityGeomName(k))], body);
  }
}

TEST(SceneBuilderTest, RobotGeometryMassAndMotorsMatchTheSpec) {
  Scenario s = SmallScenario();
  s.robot_model.wheel_radius = 0.09;
  s.robot_model.track_width = 0.42;
  const ModelPtr m = LoadMjcf(BuildSceneMjcf(s));
  ASSERT_NE(m, nullptr);
  const RobotModelSpec& spec = s.robot_model;
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    const int left = Id(m.get(), mjOBJ_BODY, RobotWheelBodyName(i, WheelSide::kLeft));
    const int right = Id(m.get(), mjOBJ_BODY, RobotWheelBodyName(i, WheelSide::kRight));
    EXPECT_NEAR(m->body_pos[3 * left + 1] - m->body_pos[3 * right + 1], spec.track_width, 1e-12);
    for (const WheelSide side : {WheelSide::kLeft, WheelSide::kRight}) {
      const int geom = Id(m.get(), mjOBJ_GEOM, RobotWheelGeomName(i, side));
      EXPECT_EQ(m->geom_type[geom], mjGEOM_CYLINDER);
      EXPECT_NEAR(m->geom_size[3 * geom], spec.wheel_radius, 1e-12);
      EXPECT_NEAR(m->geom_friction[3 * geom], spec.wheel_friction, 1e-12);
      const int motor = Id(m.get(), mjOBJ_ACTUATOR, RobotMotorName(i, side));
      EXPECT_TRUE(m->actuator_ctrllimited[motor]);
      EXPECT_TRUE(m->actuator_forcelimited[motor]);
      EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * motor + 1], spec.wheel_max_speed);
      EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * motor], -spec.wheel_max_speed);
      EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * motor + 1], spec.wheel_max_torque);
      EXPECT_DOUBLE_EQ(m->actuator_gainprm[mjNGAIN * motor], spec.wheel_kv);
      EXPECT_DOUBLE_EQ(m->actuator_biasprm[mjNBIAS * motor + 2], -spec.wheel_kv);
    }
    const int body = Id(m.get(), mjOBJ_BODY, RobotBodyName(i));
    EXPECT_GE(m->body_subtreemass[body], 15.0);
    EXPECT_LE(m->body_subtreemass[body], 25.0);
    EXPECT_NEAR(m->body_subtreemass[body], 20.0, 1e-9);
    // Each tyre collides with the world as the box around its cylinder, fixed to the chassis.
    for (const WheelSide side : {WheelSide::kLeft, WheelSide::kRight}) {
      const int box = Id(m.get(), mjOBJ_GEOM, RobotTyreBoxGeomName(i, side));
      EXPECT_EQ(m->geom_type[box], mjGEOM_BOX);
      EXPECT_EQ(m->geom_bodyid[box], body);
      EXPECT_EQ(m->geom_group[box], kCollisionOnlyGroup);
      EXPECT_NEAR(m->geom_size[3 * box], spec.wheel_radius, 1e-12);
      EXPECT_NEAR(2 * m->geom_size[3 * box + 1], spec.wheel_width, 1e-12);
      EXPECT_NEAR(std::abs(m->geom_pos[3 * box + 1]), 0.5 * spec.track_width, 1e-12);
    }
    // Casters are frictionless single-direction contacts.
    const int caster = Id(m.get(), mjOBJ_GEOM, RobotCasterGeomName(i, true));
    EXPECT_EQ(m->geom_condim[caster], 1);
    EXPECT_GT(m->geom_priority[caster], 0);
  }
  // The human-readable numerics agree with the geometry.
  const int radius = Id(m.get(), mjOBJ_NUMERIC, kWheelRadiusNumericName);
  const int track = Id(m.get(), mjOBJ_NUMERIC, kTrackWidthNumericName);
  ASSERT_GE(radius, 0);
  ASSERT_GE(track, 0);
  EXPECT_DOUBLE_EQ(m->numeric_data[m->numeric_adr[radius]], 0.09);
  EXPECT_DOUBLE_EQ(m->numeric_data[m->numeric_adr[track]], 0.42);
}

enum class Kind { kRobotBody, kFloorContact, kEntity, kWall, kFloor, kVisual };

Kind KindOf(const std::string& name) {
  if (name == kFloorGeomName) return Kind::kFloor;
  if (name.rfind("wall", 0) == 0) return Kind::kWall;
  if (name.rfind("entity", 0) == 0) return Kind::kEntity;
  if (name.find("_chassis") != std::string::npos || name.find("_tyre_box") != std::string::npos) {
    return Kind::kRobotBody;
  }
  if (name.find("_wheel_geom") != std::string::npos || name.find("_caster") != std::string::npos) {
    return Kind::kFloorContact;
  }
  return Kind::kVisual;  // the marker
}

// MuJoCo's mixing of two geoms' contact parameters (what collision="all" would use).
void Mix(const mjModel& m, int a, int b, int& condim, std::array<double, 3>& friction) {
  const int pa = m.geom_priority[a], pb = m.geom_priority[b];
  for (int k = 0; k < 3; ++k) {
    friction[k] = pa > pb   ? m.geom_friction[3 * a + k]
                  : pb > pa ? m.geom_friction[3 * b + k]
                            : std::max(m.geom_friction[3 * a + k], m.geom_friction[3 * b + k]);
  }
  condim = pa > pb   ? m.geom_condim[a]
           : pb > pa ? m.geom_condim[b]
                     : std::max(m.geom_condim[a], m.geom_condim[b]);
}

// Scenes collide only their listed pairs (collision="predefined"): the list is exactly what the
// collision bits allow, and each pair has the condim and friction MuJoCo would mix for its geoms.
TEST(SceneBuilderTest, PredefinedPairsAreExactlyWhatTheCollisionBitsAllow) {
  const ModelPtr m = LoadMjcf(BuildSceneMjcf(SmallScenario()));
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->opt.collision, mjCOL_PAIR);
  std::set<std::pair<int, int>> allowed;
  std::set<std::pair<Kind, Kind>> kinds;
  for (int a = 0; a < m->ngeom; ++a) {
    for (int b = a + 1; b < m->ngeom; ++b) {
      // MuJoCo never collides geoms of one body, nor of a body and its parent.
      const int ba = m->geom_bodyid[a], bb = m->geom_bodyid[b];
      if (ba == bb || (ba > 0 && m->body_parentid[bb] == ba) ||
          (bb > 0 && m->body_parentid[ba] == bb)) {
        continue;
      }
      if ((m->geom_contype[a] & m->geom_conaffinity[b]) ||
          (m->geom_contype[b] & m->geom_conaffinity[a])) {
        allowed.insert({a, b});
        const Kind ka = KindOf(mj_id2name(m.get(), mjOBJ_GEOM, a));
        const Kind kb = KindOf(mj_id2name(m.get(), mjOBJ_GEOM, b));
        kinds.insert({std::min(ka, kb), std::max(ka, kb)});
      }
    }
  }
  const std::set<std::pair<Kind, Kind>> expected_kinds = {{Kind::kRobotBody, Kind::kRobotBody},
                                                          {Kind::kRobotBody, Kind::kEntity},
                                                          {Kind::kRobotBody, Kind::kWall},
                                                          {Kind::kFloorContact, Kind::kFloor}};
  EXPECT_EQ(kinds, expected_kinds);
  std::set<std::pair<int, int>> pairs;
  for (int p = 0; p < m->npair; ++p) {
    const int a = std::min(m->pair_geom1[p], m->pair_geom2[p]);
    const int b = std::max(m->pair_geom1[p], m->pair_geom2[p]);
    EXPECT_TRUE(pairs.insert({a, b}).second) << "pair listed twice: " << p;
    int condim = 0;
    std::array<double, 3> friction{};
    Mix(*m, a, b, condim, friction);
    const std::string what = std::string(mj_id2name(m.get(), mjOBJ_GEOM, a)) + " / " +
                             mj_id2name(m.get(), mjOBJ_GEOM, b);
    EXPECT_EQ(m->pair_dim[p], condim) << what;
    const mjtNum* f = m->pair_friction + 5 * p;
    EXPECT_DOUBLE_EQ(f[0], friction[0]) << what;
    EXPECT_DOUBLE_EQ(f[1], friction[0]) << what;
    EXPECT_DOUBLE_EQ(f[2], friction[1]) << what;
    EXPECT_DOUBLE_EQ(f[3], friction[2]) << what;
    EXPECT_DOUBLE_EQ(f[4], friction[2]) << what;
  }
  EXPECT_EQ(pairs, allowed);
}

// Contacts MuJoCo actually generates: a robot placed into an entity touches it, entities
// overlapping each other or a wall do not.
TEST(SceneBuilderTest, ContactsOnlyInvolveRobots) {
  Scenario s = SmallScenario();
  s.robots.resize(1);
  s.robots[0].start = Eigen::Vector2d(0.0, 0.0);
  s.entities.clear();
  EntitySpec overlapping_robot;
  overlapping_robot.role = Role::kPha;
  overlapping_robot.trajectory = TimedTrajectory{0.0, 0.4, {{0.45, 0.0}}};
  EntitySpec in_wall;
  in_wall.role = Role::kSsaa;
  in_wall.trajectory = TimedTrajectory{0.0, 0.4, {{9.5, 5.0}}};  // through the east wall
  EntitySpec on_car;
  on_car.role = Role::kPha;
  on_car.trajectory = TimedTrajectory{0.0, 0.4, {{9.5, 5.5}}};
  s.entities = {overlapping_robot, in_wall, on_car};
  const ModelPtr m = LoadMjcf(BuildSceneMjcf(s));
  ASSERT_NE(m, nullptr);
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  bool robot_entity = false;
  for (int c = 0; c < d->ncon; ++c) {
    const std::string a = mj_id2name(m.get(), mjOBJ_GEOM, d->contact[c].geom1);
    const std::string b = mj_id2name(m.get(), mjOBJ_GEOM, d->contact[c].geom2);
    const auto robot = [](Kind k) { return k == Kind::kRobotBody || k == Kind::kFloorContact; };
    EXPECT_TRUE(robot(KindOf(a)) || robot(KindOf(b))) << a << " / " << b;
    if ((KindOf(a) == Kind::kEntity) != (KindOf(b) == Kind::kEntity)) robot_entity = true;
  }
  EXPECT_TRUE(robot_entity);
}

TEST(SceneBuilderTest, MocapBodiesStartWhereTheEntitiesAreAtTimeZero) {
  const Scenario s = SmallScenario();
  const ModelPtr m = LoadMjcf(BuildSceneMjcf(s));
  ASSERT_NE(m, nullptr);
  const auto pos = [&](int k) {
    const int body = Id(m.get(), mjOBJ_BODY, EntityBodyName(k));
    return Eigen::Vector3d(m->body_pos[3 * body], m->body_pos[3 * body + 1],
                           m->body_pos[3 * body + 2]);
  };
  const auto yaw = [&](int k) {
    const int body = Id(m.get(), mjOBJ_BODY, EntityBodyName(k));
    const mjtNum* q = m->body_quat + 4 * body;
    return 2.0 * std::atan2(q[3], q[0]);
  };
  EXPECT_TRUE(pos(0).isApprox(Eigen::Vector3d(3.0, 3.0, 0.0)));     // behaviour start
  EXPECT_NEAR(std::remainder(yaw(0) - M_PI, 2 * M_PI), 0.0, 1e-9);  // towards (-3, 3)
  EXPECT_TRUE(pos(1).isApprox(Eigen::Vector3d(6.0, -6.0, 0.0)));    // waiting for t0 = 2 s
  EXPECT_NEAR(yaw(1), M_PI / 2, 1e-9);
  EXPECT_TRUE(pos(2).isApprox(Eigen::Vector3d(-3.0, -7.0, 0.0)));  // t = 0 is its 2nd point
  EXPECT_NEAR(std::remainder(yaw(2) - M_PI, 2 * M_PI), 0.0, 1e-9);

  // Shapes: the pedestrian a 1.7 m cylinder of diameter = width; vehicles boxes L x W.
  const int ped = Id(m.get(), mjOBJ_GEOM, EntityGeomName(0));
  EXPECT_EQ(m->geom_type[ped], mjGEOM_CYLINDER);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * ped], 0.25);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * ped + 1], 0.85);
  const int car = Id(m.get(), mjOBJ_GEOM, EntityGeomName(2));
  EXPECT_EQ(m->geom_type[car], mjGEOM_BOX);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * car], 2.0);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * car + 1], 0.8);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * car + 2], 0.75);
  const auto rgba = TraitsOf(Role::kSsaa).rgba;
  EXPECT_NEAR(m->geom_rgba[4 * car], rgba[0], 1e-4);
  EXPECT_NEAR(m->geom_rgba[4 * car + 1], rgba[1], 1e-4);
}

TEST(EntityInitialPoseTest, BehaviourStartWinsAndStandingEntitiesFaceTheirWay) {
  EntitySpec both;
  both.behaviour = SocialForceBehaviour{{1.0, 2.0}, {{1.0, 2.0}, {1.0, 5.0}}, 0.0, 0.0, false};
  both.trajectory = TimedTrajectory{0.0, 0.4, {{-4.0, -4.0}, {-5.0, -4.0}}};
  EntityPose pose = EntityInitialPose(both);
  EXPECT_EQ(pose.position, Eigen::Vector2d(1.0, 2.0));
  EXPECT_NEAR(pose.yaw, M_PI / 2, 1e-12);  // the first waypoint away from the start

  EntitySpec finished;  // its recording ended before t = 0: stands at the end, facing -y
  finished.trajectory = TimedTrajectory{-10.0, 0.4, {{0.0, 0.0}, {0.0, -1.0}, {0.0, -1.0}}};
  pose = EntityInitialPose(finished);
  EXPECT_EQ(pose.position, Eigen::Vector2d(0.0, -1.0));
  EXPECT_NEAR(pose.yaw, -M_PI / 2, 1e-12);

  EntitySpec still;
  still.trajectory = TimedTrajectory{0.0, 0.4, {{3.0, 3.0}}};
  pose = EntityInitialPose(still);
  EXPECT_EQ(pose.position, Eigen::Vector2d(3.0, 3.0));
  EXPECT_EQ(pose.yaw, 0.0);
}

TEST(SceneBuilderTest, OverviewCameraSeesTheWholeArena) {
  for (const LayoutType type : AllLayouts()) {
    SCOPED_TRACE(std::string(LayoutName(type)));
    Scenario s = SmallScenario();
    s.layout.type = type;
    s.robots.resize(1);
    s.robots[0].start = Eigen::Vector2d(MakeLayout(s.layout).min_corner.x() + 1.0, 0.0);
    s.entities.clear();
    SceneBuildOptions options;
    options.offscreen_width = 640;
    options.offscreen_height = 480;
    const ModelPtr m = LoadMjcf(BuildSceneMjcf(s, options));
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(m->vis.global.offwidth, 640);
    EXPECT_EQ(m->vis.global.offheight, 480);
    const int cam = Id(m.get(), mjOBJ_CAMERA, kOverviewCameraName);
    const double tan_half = std::tan(0.5 * m->cam_fovy[cam] * M_PI / 180.0);
    const double aspect = 640.0 / 480.0;
    const Layout layout = MakeLayout(s.layout);
    // The outer top corners of the walls (1 m high, 0.2 m thick) are inside the view.
    const double depth = m->cam_pos[3 * cam + 2] - 1.0;
    EXPECT_LE((layout.max_corner.y() + 0.2) / depth, tan_half);
    EXPECT_LE((layout.max_corner.x() + 0.2) / depth, tan_half * aspect);
  }
}

TEST(SceneBuilderTest, BuildIsDeterministicAndWritesAtomically) {
  const Scenario s = SmallScenario();
  const std::string xml = BuildSceneMjcf(s);
  EXPECT_EQ(BuildSceneMjcf(s), xml);
  ScratchDir dir;
  const std::string path = dir.File("scene.xml");
  WriteSceneMjcf(s, path);
  EXPECT_EQ(ReadText(path), xml);
  SceneBuildOptions bad;
  bad.offscreen_width = 0;
  EXPECT_THROW(BuildSceneMjcf(s, bad), std::invalid_argument);
  Scenario broken = s;
  broken.robot_model.wheel_radius = -1.0;
  EXPECT_THROW(BuildSceneMjcf(broken), ScenarioError);
}

TEST(SceneBuilderTest, CommittedRobotModelIsTheGeneratedOne) {
  const std::string committed = ReadText(std::string(SAGE_SOURCE_DIR) + "/mjcf/robot.xml");
  EXPECT_EQ(committed, BuildRobotMjcf(RobotModelSpec{}))
      << "regenerate with: sage_build_scene --robot-model -o mjcf/robot.xml";
  const ModelPtr m = LoadMjcf(committed);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->nu, 2);
  EXPECT_GE(Id(m.get(), mjOBJ_BODY, RobotBodyName(0)), 0);
}

// --- Physics of the robot model. ---

struct RobotState {
  Eigen::Vector3d position;
  Eigen::Vector3d velocity;  // world frame
  double yaw, yaw_rate;
  double up;  // z component of the chassis' z axis: 1 when upright
};

RobotState StateOf(const mjModel* m, const mjData* d) {
  const int body = Id(m, mjOBJ_BODY, RobotBodyName(0));
  const int root = Id(m, mjOBJ_JOINT, RobotRootJointName(0));
  const mjtNum* qvel = d->qvel + m->jnt_dofadr[root];
  const mjtNum* xmat = d->xmat + 9 * body;
  RobotState s;
  s.position = Eigen::Vector3d(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
  s.velocity = Eigen::Vector3d(qvel[0], qvel[1], qvel[2]);
  s.yaw = std::atan2(xmat[3], xmat[0]);
  s.yaw_rate = qvel[5];  // free joint angular velocity is in the body frame; z is up
  s.up = xmat[8];
  return s;
}

// Runs `seconds` of physics holding the wheel speed commands.
RobotState Roll(const mjModel* m, mjData* d, double left, double right, double seconds) {
  d->ctrl[Id(m, mjOBJ_ACTUATOR, RobotMotorName(0, WheelSide::kLeft))] = left;
  d->ctrl[Id(m, mjOBJ_ACTUATOR, RobotMotorName(0, WheelSide::kRight))] = right;
  const int steps = static_cast<int>(std::lround(seconds / m->opt.timestep));
  for (int i = 0; i < steps; ++i) mj_step(m, d);
  return StateOf(m, d);
}

TEST(RobotPhysicsTest, PassiveRobotStaysUprightAndAtRest) {
  const ModelPtr m = LoadMjcf(BuildRobotMjcf(RobotModelSpec{}));
  ASSERT_NE(m, nullptr);
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  const RobotState start = StateOf(m.get(), d.get());
  const RobotState end = Roll(m.get(), d.get(), 0.0, 0.0, 2.0);
  EXPECT_GT(end.up, 0.9999);
  EXPECT_LT(end.velocity.norm(), 1e-3);
  EXPECT_LT((end.position - start.position).head<2>().norm(), 2e-3);
  EXPECT_NEAR(end.position.z(), RobotModelSpec{}.wheel_radius, 3e-3);  // resting on its tyres
  EXPECT_NEAR(end.yaw, 0.0, 1e-3);
}

TEST(RobotPhysicsTest, EqualWheelSpeedsDriveStraightAtOmegaTimesRadius) {
  const RobotModelSpec spec;
  const ModelPtr m = LoadMjcf(BuildRobotMjcf(spec));
  ASSERT_NE(m, nullptr);
  DataPtr d(mj_makeData(m.get()));
  const RobotState s = Roll(m.get(), d.get(), 10.0, 10.0, 2.0);
  EXPECT_NEAR(s.velocity.x(), 10.0 * spec.wheel_radius, 0.05);
  EXPECT_NEAR(s.velocity.y(), 0.0, 0.01);
  EXPECT_NEAR(s.yaw_rate, 0.0, 0.01);
  EXPECT_GT(s.position.x(), 1.5);  // about 1 m/s for most of 2 s
  EXPECT_GT(s.up, 0.999);
}

TEST(RobotPhysicsTest, OppositeWheelSpeedsTurnInPlace) {
  const RobotModelSpec spec;
  const ModelPtr m = LoadMjcf(BuildRobotMjcf(spec));
  ASSERT_NE(m, nullptr);
  DataPtr d(mj_makeData(m.get()));
  // Right wheel forward, left backward: counter-clockwise, omega = r (w_r - w_l) / track.
  const RobotState s = Roll(m.get(), d.get(), -5.0, 5.0, 1.0);
  const double expected = spec.wheel_radius * 10.0 / spec.track_width;
  EXPECT_NEAR(s.yaw_rate, expected, 0.1 * expected);
  EXPECT_LT(s.position.head<2>().norm(), 0.05);
  EXPECT_GT(s.up, 0.999);
}

TEST(RobotPhysicsTest, RobotIsStoppedByAWall) {
  Scenario s = SmallScenario();
  s.robots.resize(1);
  s.robots[0].start = Eigen::Vector2d(8.5, 0.0);  // 1.5 m from the east wall, facing it
  s.entities.clear();
  const ModelPtr m = LoadMjcf(BuildSceneMjcf(s));
  ASSERT_NE(m, nullptr);
  DataPtr d(mj_makeData(m.get()));
  const RobotState end = Roll(m.get(), d.get(), 15.0, 15.0, 3.0);
  // The chassis front (0.3 m ahead of the axle) stops at the wall face, x = 10.
  EXPECT_LT(end.position.x(), 10.0 - 0.29);
  EXPECT_GT(end.position.x(), 10.0 - 0.35);
}

}  // namespace
}  // namespace sage
