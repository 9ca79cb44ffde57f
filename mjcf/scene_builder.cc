#include "mjcf/scene_builder.h"

#include <tinyxml2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <stdexcept>

#include "common/atomic_file.h"
#include "mjcf/scene_names.h"
#include "world/layout.h"
#include "world/robot_model.h"

namespace sage {
namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

constexpr double kCameraFovyDeg = 45.0;
constexpr double kWallHeightForCamera = 1.0;

// Entity bodies are kinematic (mocap), so their mass never enters the dynamics; these are
// plausible values for anyone reading the model: a person, a rider with a bike, a car.
struct EntityLook {
  double height;
  double mass;
};
constexpr std::array<EntityLook, 3> kEntityLooks = {{{1.7, 70.0}, {1.5, 90.0}, {1.5, 1500.0}}};

// Marker and goal colours that tell the robots apart in recordings.
constexpr std::array<std::array<double, 3>, 6> kRobotPalette = {{
    {0.10, 0.80, 0.95},
    {0.98, 0.82, 0.10},
    {0.25, 0.85, 0.35},
    {0.95, 0.35, 0.75},
    {1.00, 0.55, 0.05},
    {0.60, 0.60, 1.00},
}};

// Ten significant digits: sub-micrometre for arenas of tens of metres, and stable text.
std::string Num(double v) {
  if (v == 0.0) v = 0.0;  // no "-0"
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

std::string Vec(std::initializer_list<double> values) {
  std::string out;
  for (const double v : values) out += (out.empty() ? "" : " ") + Num(v);
  return out;
}

std::string YawQuat(double yaw) {
  return Vec({std::cos(0.5 * yaw), 0.0, 0.0, std::sin(0.5 * yaw)});
}

XMLElement* Add(XMLElement* parent, const char* tag) {
  XMLElement* child = parent->GetDocument()->NewElement(tag);
  parent->InsertEndChild(child);
  return child;
}

// Sets attributes given as (name, text) pairs.
XMLElement* Set(XMLElement* element,
                std::initializer_list<std::pair<const char*, std::string>> attributes) {
  for (const auto& [name, value] : attributes) element->SetAttribute(name, value.c_str());
  return element;
}

// A geom's contact parameters. Scenes collide only predefined pairs, whose parameters MuJoCo
// takes from the <pair> element, not from its geoms: PairAttributes mixes them as MuJoCo would
// for the two geoms (the higher priority's own; at equal priority the larger condim and the
// larger of each friction coefficient), so the pairs behave as the geoms say.
struct Surface {
  int condim;
  std::array<double, 3> friction;  // sliding, torsional, rolling
  int priority;
};
constexpr Surface kChassisSurface = {3, {0.3, 0.005, 0.0001}, 0};
constexpr Surface kEntitySurface = {3, {0.5, 0.005, 0.0001}, 0};
constexpr Surface kWallSurface = {3, {1.0, 0.005, 0.0001}, 0};  // MuJoCo's default geom
constexpr Surface kFloorSurface = {3, {1.0, 0.005, 0.0001}, 0};
// Frictionless ball casters (condim 1): they carry weight but never resist motion.
constexpr Surface kCasterSurface = {1, {0.0, 0.0, 0.0}, 1};

Surface TyreSurface(const RobotModelSpec& spec) {
  return {3, {spec.wheel_friction, 0.005, 0.0001}, 1};
}

// Role colours are floats: round them so that 0.15f prints as 0.15, not 0.150000006.
std::string Rgba(const std::array<float, 4>& c) {
  const auto r = [](float v) { return std::round(static_cast<double>(v) * 1e4) / 1e4; };
  return Vec({r(c[0]), r(c[1]), r(c[2]), r(c[3])});
}

std::string FrictionText(const Surface& s) {
  return Vec({s.friction[0], s.friction[1], s.friction[2]});
}

void AddPair(XMLElement* contact, const std::string& geom1, const Surface& a,
             const std::string& geom2, const Surface& b) {
  Surface mixed = a;
  if (b.priority > a.priority) {
    mixed = b;
  } else if (b.priority == a.priority) {
    mixed.condim = std::max(a.condim, b.condim);
    for (size_t k = 0; k < 3; ++k) mixed.friction[k] = std::max(a.friction[k], b.friction[k]);
  }
  const auto& f = mixed.friction;
  Set(Add(contact, "pair"), {{"geom1", geom1},
                             {"geom2", geom2},
                             {"condim", std::to_string(mixed.condim)},
                             {"friction", Vec({f[0], f[0], f[1], f[2], f[2]})}});
}

// Every pair that can touch: each robot's tyre contact spheres and casters with the floor, its
// chassis and tyre boxes with the other robots' and with every entity and every wall.
void AddContactPairs(XMLElement* root, const RobotModelSpec& spec, int robots, int entities,
                     int walls) {
  XMLElement* contact = Add(root, "contact");
  const auto body_geoms = [](int i) {
    return std::array<std::string, 3>{RobotChassisGeomName(i),
                                      RobotTyreBoxGeomName(i, WheelSide::kLeft),
                                      RobotTyreBoxGeomName(i, WheelSide::kRight)};
  };
  for (int i = 0; i < robots; ++i) {
    for (const WheelSide side : {WheelSide::kLeft, WheelSide::kRight}) {
      AddPair(contact, RobotWheelGeomName(i, side), TyreSurface(spec), kFloorGeomName,
              kFloorSurface);
    }
    for (const bool front : {true, false}) {
      AddPair(contact, RobotCasterGeomName(i, front), kCasterSurface, kFloorGeomName,
              kFloorSurface);
    }
    for (const std::string& geom : body_geoms(i)) {
      for (int other = i + 1; other < robots; ++other) {
        for (const std::string& other_geom : body_geoms(other)) {
          AddPair(contact, geom, kChassisSurface, other_geom, kChassisSurface);
        }
      }
      for (int k = 0; k < entities; ++k) {
        AddPair(contact, geom, kChassisSurface, EntityGeomName(k), kEntitySurface);
      }
      for (int n = 0; n < walls; ++n) {
        AddPair(contact, geom, kChassisSurface, WallGeomName(n), kWallSurface);
      }
    }
  }
}

std::string PaletteRgba(int robot, double alpha) {
  const auto& c = kRobotPalette[static_cast<size_t>(robot) % kRobotPalette.size()];
  return Vec({c[0], c[1], c[2], alpha});
}

// compiler, option, size, visual, statistic, assets and the default classes that carry the
// collision bits of scene_names.h.
void AddPreamble(XMLElement* root, const SceneBuildOptions& options, double extent, size_t robots) {
  Set(Add(root, "compiler"), {{"angle", "radian"}, {"inertiafromgeom", "true"}});
  Set(Add(root, "option"), {{"timestep", Num(kPhysicsTimestep)},
                            {"collision", "predefined"},
                            {"integrator", "Euler"},
                            {"cone", "pyramidal"},
                            {"gravity", "0 0 -9.81"}});
  // MuJoCo 2.2.2 allocates contacts and constraint rows once, at load time, and its dense
  // solver matrices grow with njmax squared: size them by the robots, the only bodies that make
  // contacts (a robot at rest has 6 contacts and 18 rows; pushing entities or walls adds some).
  Set(Add(root, "size"), {{"njmax", std::to_string(300 + 150 * robots)},
                          {"nconmax", std::to_string(100 + 40 * robots)}});

  XMLElement* visual = Add(root, "visual");
  Set(Add(visual, "global"), {{"offwidth", std::to_string(options.offscreen_width)},
                              {"offheight", std::to_string(options.offscreen_height)},
                              {"fovy", Num(kCameraFovyDeg)}});
  Set(Add(visual, "quality"), {{"shadowsize", "4096"}, {"offsamples", "4"}});
  Set(Add(visual, "headlight"),
      {{"ambient", "0.35 0.35 0.35"}, {"diffuse", "0.45 0.45 0.45"}, {"specular", "0.1 0.1 0.1"}});
  Set(Add(visual, "map"), {{"znear", "0.01"}, {"zfar", "100"}});
  Set(Add(root, "statistic"), {{"center", "0 0 0.5"}, {"extent", Num(extent)}});

  XMLElement* asset = Add(root, "asset");
  Set(Add(asset, "texture"), {{"name", "sky"},
                              {"type", "skybox"},
                              {"builtin", "gradient"},
                              {"rgb1", "0.55 0.70 0.88"},
                              {"rgb2", "0.12 0.16 0.22"},
                              {"width", "256"},
                              {"height", "256"}});
  Set(Add(asset, "texture"), {{"name", "floor_tex"},
                              {"type", "2d"},
                              {"builtin", "checker"},
                              {"rgb1", "0.80 0.80 0.78"},
                              {"rgb2", "0.70 0.70 0.68"},
                              {"width", "512"},
                              {"height", "512"}});
  // A 2 x 2 checker repeated every 2 m: 1 m squares to judge distances in recordings.
  Set(Add(asset, "material"), {{"name", "floor_mat"},
                               {"texture", "floor_tex"},
                               {"texrepeat", "0.5 0.5"},
                               {"texuniform", "true"},
                               {"reflectance", "0.05"}});
  Set(Add(asset, "material"), {{"name", "wall_mat"}, {"rgba", "0.55 0.56 0.60 1"}});
  Set(Add(asset, "material"),
      {{"name", "chassis_mat"}, {"rgba", Rgba(TraitsOf(Role::kRobot).rgba)}, {"specular", "0.3"}});
  Set(Add(asset, "material"), {{"name", "tyre_mat"}, {"rgba", "0.08 0.08 0.08 1"}});
  Set(Add(asset, "material"), {{"name", "caster_mat"}, {"rgba", "0.65 0.65 0.65 1"}});

  XMLElement* defaults = Add(root, "default");
  const auto add_class = [&](const char* name, int contype, int conaffinity) {
    return Set(
        Add(Set(Add(defaults, "default"), {{"class", name}}), "geom"),
        {{"contype", std::to_string(contype)}, {"conaffinity", std::to_string(conaffinity)}});
  };
  add_class("robot", kRobotContype, kRobotConaffinity);
  add_class("robot_floor", kRobotFloorContype, kRobotFloorConaffinity);
  add_class("entity", kEntityContype, kEntityConaffinity)
      ->SetAttribute("friction", FrictionText(kEntitySurface).c_str());
  add_class("static", kStaticContype, kStaticConaffinity);
  add_class("floor", kFloorContype, 0);
  Set(add_class("visual", 0, 0), {{"group", "2"}, {"mass", "0"}});
}

void AddFloorAndLight(XMLElement* worldbody, const Eigen::Vector2d& half_extent) {
  Set(Add(worldbody, "light"), {{"name", "sun"},
                                {"directional", "true"},
                                {"castshadow", "true"},
                                {"pos", "0 0 30"},
                                {"dir", "0.25 0.15 -1"},
                                {"diffuse", "0.55 0.55 0.55"},
                                {"specular", "0.1 0.1 0.1"}});
  Set(Add(worldbody, "geom"), {{"name", kFloorGeomName},
                               {"class", "floor"},
                               {"type", "plane"},
                               {"size", Vec({half_extent.x() + 2.0, half_extent.y() + 2.0, 0.5})},
                               {"material", "floor_mat"},
                               {"friction", FrictionText(kFloorSurface)}});
}

// The robot's kinematic tree: chassis with casters on a freejoint, two wheels on hinges. The
// robot collides with robots, entities and walls as its chassis box and a box around each tyre
// (the outline seen from above that the tyre cylinders have), and touches the floor with its
// tyres and the two casters: every pair is then solved analytically (a cylinder against a box
// needs MuJoCo's general convex solver, which the tyres met every step against the arena walls,
// whose bounding spheres span the arena). Tyres and casters have contact priority 1 so that
// their own friction and condim apply against the floor.
void AddRobot(XMLElement* worldbody, XMLElement* actuator, const RobotModelSpec& spec, int i,
              const Eigen::Vector2d& position, double yaw) {
  const RobotModelGeometry g = RobotGeometryOf(spec);
  XMLElement* body =
      Set(Add(worldbody, "body"), {{"name", RobotBodyName(i)},
                                   {"pos", Vec({position.x(), position.y(), spec.wheel_radius})},
                                   {"quat", YawQuat(yaw)}});
  Set(Add(body, "freejoint"), {{"name", RobotRootJointName(i)}});
  // trackcom: follows the robot's centre of mass with its initial orientation. Steep (1.8 m
  // behind, 3 m up, aimed 0.8 m ahead of the robot) so that a 1 m wall behind a robot that
  // starts next to it does not block the view.
  Set(Add(body, "camera"), {{"name", RobotChaseCameraName(i)},
                            {"mode", "trackcom"},
                            {"pos", "-1.8 0 3"},
                            {"xyaxes", "0 -1 0 3 0 2.6"}});
  const Eigen::Vector3d& h = g.chassis_half_size;
  Set(Add(body, "geom"), {{"name", RobotChassisGeomName(i)},
                          {"class", "robot"},
                          {"type", "box"},
                          {"size", Vec({h.x(), h.y(), h.z()})},
                          {"pos", Vec({0.0, 0.0, g.chassis_center_z})},
                          {"mass", Num(spec.chassis_mass)},
                          {"material", "chassis_mat"},
                          {"friction", FrictionText(kChassisSurface)}});
  for (const WheelSide side : {WheelSide::kLeft, WheelSide::kRight}) {
    const double y = (side == WheelSide::kLeft ? 0.5 : -0.5) * spec.track_width;
    Set(Add(body, "geom"),
        {{"name", RobotTyreBoxGeomName(i, side)},
         {"class", "robot"},
         {"type", "box"},
         {"size", Vec({spec.wheel_radius, 0.5 * spec.wheel_width, spec.wheel_radius})},
         {"pos", Vec({0.0, y, 0.0})},
         {"mass", "0"},
         {"group", std::to_string(kCollisionOnlyGroup)},
         {"rgba", "1 0.5 0 0.3"},
         {"friction", FrictionText(kChassisSurface)}});
  }
  Set(Add(body, "geom"), {{"name", RobotMarkerGeomName(i)},
                          {"class", "visual"},
                          {"type", "cylinder"},
                          {"size", Vec({0.12, 0.004})},
                          {"pos", Vec({0.0, 0.0, g.chassis_center_z + h.z() + 0.004})},
                          {"rgba", PaletteRgba(i, 1.0)}});
  for (const bool front : {true, false}) {
    Set(Add(body, "geom"), {{"name", RobotCasterGeomName(i, front)},
                            {"class", "robot_floor"},
                            {"type", "sphere"},
                            {"size", Num(spec.caster_radius)},
                            {"pos", Vec({front ? g.caster_x : -g.caster_x, 0.0, g.caster_z})},
                            {"mass", Num(spec.caster_mass)},
                            {"condim", std::to_string(kCasterSurface.condim)},
                            {"priority", std::to_string(kCasterSurface.priority)},
                            {"friction", FrictionText(kCasterSurface)},
                            {"material", "caster_mat"}});
  }
  const Surface tyre = TyreSurface(spec);
  for (const WheelSide side : {WheelSide::kLeft, WheelSide::kRight}) {
    const double y = (side == WheelSide::kLeft ? 0.5 : -0.5) * spec.track_width;
    XMLElement* wheel = Set(Add(body, "body"),
                            {{"name", RobotWheelBodyName(i, side)}, {"pos", Vec({0.0, y, 0.0})}});
    // Both hinges turn about +y, so a positive speed drives the robot forward on either side.
    Set(Add(wheel, "joint"), {{"name", RobotWheelJointName(i, side)},
                              {"type", "hinge"},
                              {"axis", "0 1 0"},
                              {"armature", Num(spec.wheel_armature)},
                              {"damping", "0"}});
    // The tyre touches the floor; the rest of the world meets its box (above).
    Set(Add(wheel, "geom"), {{"name", RobotWheelGeomName(i, side)},
                             {"class", "robot_floor"},
                             {"type", "cylinder"},
                             {"size", Vec({spec.wheel_radius, 0.5 * spec.wheel_width})},
                             {"zaxis", "0 1 0"},
                             {"mass", Num(spec.wheel_mass)},
                             {"priority", std::to_string(tyre.priority)},
                             {"condim", std::to_string(tyre.condim)},
                             {"friction", FrictionText(tyre)},
                             {"material", "tyre_mat"}});
    Set(Add(actuator, "velocity"),
        {{"name", RobotMotorName(i, side)},
         {"joint", RobotWheelJointName(i, side)},
         {"kv", Num(spec.wheel_kv)},
         {"ctrllimited", "true"},
         {"ctrlrange", Vec({-spec.wheel_max_speed, spec.wheel_max_speed})},
         {"forcelimited", "true"},
         {"forcerange", Vec({-spec.wheel_max_torque, spec.wheel_max_torque})}});
  }
}

void AddRobotNumerics(XMLElement* root, const RobotModelSpec& spec) {
  XMLElement* custom = Add(root, "custom");
  Set(Add(custom, "numeric"),
      {{"name", kWheelRadiusNumericName}, {"data", Num(spec.wheel_radius)}});
  Set(Add(custom, "numeric"), {{"name", kTrackWidthNumericName}, {"data", Num(spec.track_width)}});
}

void AddObstacle(XMLElement* worldbody, const Obstacle& o, int n) {
  XMLElement* geom = Add(worldbody, "geom");
  if (o.shape == Obstacle::Shape::kCylinder) {
    Set(geom, {{"name", WallGeomName(n)},
               {"class", "static"},
               {"type", "cylinder"},
               {"size", Vec({o.radius, 0.5 * o.height})},
               {"pos", Vec({o.center.x(), o.center.y(), 0.5 * o.height})},
               {"material", "wall_mat"}});
  } else {
    Set(geom, {{"name", WallGeomName(n)},
               {"class", "static"},
               {"type", "box"},
               {"size", Vec({o.half_extents.x(), o.half_extents.y(), 0.5 * o.height})},
               {"pos", Vec({o.center.x(), o.center.y(), 0.5 * o.height})},
               {"quat", YawQuat(o.yaw)},
               {"material", "wall_mat"}});
  }
}

void AddEntity(XMLElement* worldbody, const EntitySpec& entity, int k) {
  const EntityPose pose = EntityInitialPose(entity);
  const Eigen::Vector2d geometry = EntityGeometry(entity);
  const EntityLook& look = kEntityLooks.at(static_cast<size_t>(RoleId(entity.role)));
  XMLElement* body =
      Set(Add(worldbody, "body"), {{"name", EntityBodyName(k)},
                                   {"mocap", "true"},
                                   {"pos", Vec({pose.position.x(), pose.position.y(), 0.0})},
                                   {"quat", YawQuat(pose.yaw)}});
  XMLElement* geom = Set(Add(body, "geom"), {{"name", EntityGeomName(k)},
                                             {"class", "entity"},
                                             {"rgba", Rgba(TraitsOf(entity.role).rgba)},
                                             {"mass", Num(look.mass)},
                                             {"pos", Vec({0.0, 0.0, 0.5 * look.height})}});
  if (entity.role == Role::kPha) {
    // A person: an upright cylinder as wide as the footprint.
    Set(geom, {{"type", "cylinder"}, {"size", Vec({0.5 * geometry.y(), 0.5 * look.height})}});
  } else {
    Set(geom, {{"type", "box"},
               {"size", Vec({0.5 * geometry.x(), 0.5 * geometry.y(), 0.5 * look.height})}});
  }
}

// A top-down camera that sees the whole arena, walls included, at the offscreen aspect ratio.
void AddOverviewCamera(XMLElement* worldbody, const Eigen::Vector2d& half_extent,
                       const SceneBuildOptions& options) {
  const double aspect = static_cast<double>(options.offscreen_width) / options.offscreen_height;
  const double half_view = 1.08 * std::max(half_extent.y(), half_extent.x() / aspect);
  const double height =
      half_view / std::tan(0.5 * kCameraFovyDeg * M_PI / 180.0) + kWallHeightForCamera;
  Set(Add(worldbody, "camera"), {{"name", kOverviewCameraName},
                                 {"mode", "fixed"},
                                 {"pos", Vec({0.0, 0.0, height})},
                                 {"xyaxes", "1 0 0 0 1 0"},
                                 {"fovy", Num(kCameraFovyDeg)}});
}

void CheckOptions(const SceneBuildOptions& options) {
  if (options.offscreen_width <= 0 || options.offscreen_height <= 0 ||
      options.offscreen_width > 16384 || options.offscreen_height > 16384) {
    throw std::invalid_argument("offscreen size " + std::to_string(options.offscreen_width) + "x" +
                                std::to_string(options.offscreen_height) +
                                " must be between 1x1 and 16384x16384");
  }
}

// XML comments cannot hold "--".
std::string CommentSafe(std::string text) {
  for (size_t at = text.find("--"); at != std::string::npos; at = text.find("--", at)) {
    text.replace(at, 2, "- -");
  }
  return text;
}

std::string Print(const XMLDocument& doc) {
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

}  // namespace

double EntityHeight(Role role) {
  if (role == Role::kRobot) return 0.0;
  return kEntityLooks.at(static_cast<size_t>(RoleId(role))).height;
}

EntityPose EntityInitialPose(const EntitySpec& entity) {
  EntityPose pose;
  Eigen::Vector2d heading = Eigen::Vector2d::Zero();
  // The harness simulates an entity that has a behaviour (its default motion mode) and replays
  // the others, so the behaviour's start wins when an entity has both.
  if (entity.behaviour) {
    pose.position = entity.behaviour->start;
    for (const Eigen::Vector2d& w : entity.behaviour->waypoints) {
      if ((w - pose.position).norm() > 1e-6) {
        heading = w - pose.position;
        break;
      }
    }
  } else if (entity.trajectory && !entity.trajectory->points.empty()) {
    const TimedTrajectory& t = *entity.trajectory;
    pose.position = t.PositionAt(0.0);
    heading = t.VelocityAt(0.0);
    // Standing at t = 0 (before its start, after its end, or pausing): face the way it will
    // go next, else the way it came.
    const size_t n = t.points.size();
    const size_t now = t.t0 >= 0.0 ? 0 : std::min(static_cast<size_t>(-t.t0 / t.dt), n - 1);
    for (size_t i = now; i < n && heading.norm() == 0.0; ++i) {
      if ((t.points[i] - pose.position).norm() > 1e-9) heading = t.points[i] - pose.position;
    }
    for (size_t i = now + 1; i-- > 0 && heading.norm() == 0.0;) {
      if ((t.points[i] - pose.position).norm() > 1e-9) heading = pose.position - t.points[i];
    }
  }
  if (heading.norm() > 0.0) pose.yaw = std::atan2(heading.y(), heading.x());
  return pose;
}

std::string BuildSceneMjcf(const Scenario& scenario, const SceneBuildOptions& options) {
  CheckOptions(options);
  const std::string who = "scenario '" + scenario.name + "'";
  Layout layout;
  try {
    ValidateRobotModel(scenario.robot_model);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(who + ": robot_model." + e.what());
  }
  try {
    layout = MakeLayout(scenario.layout);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(who + ": layout." + e.what());
  }
  const Eigen::Vector2d half_extent =
      0.5 * (layout.max_corner - layout.min_corner) + Eigen::Vector2d::Constant(0.2);

  XMLDocument doc;
  doc.InsertEndChild(doc.NewComment(
      CommentSafe(" Generated by sage's mjcf/scene_builder from scenario '" + scenario.name +
                  "' (layout " + std::string(LayoutName(scenario.layout.type)) +
                  "). Names and collision bits: world/SCENARIO.md ")
          .c_str()));
  XMLElement* root = doc.NewElement("mujoco");
  doc.InsertEndChild(root);
  root->SetAttribute("model", scenario.name.c_str());
  AddPreamble(root, options, 2.0 * half_extent.maxCoeff(), scenario.robots.size());
  AddRobotNumerics(root, scenario.robot_model);

  XMLElement* worldbody = Add(root, "worldbody");
  AddFloorAndLight(worldbody, half_extent);
  AddOverviewCamera(worldbody, half_extent, options);
  for (size_t n = 0; n < layout.obstacles.size(); ++n) {
    AddObstacle(worldbody, layout.obstacles[n], static_cast<int>(n));
  }
  XMLElement* actuator = doc.NewElement("actuator");
  for (size_t i = 0; i < scenario.robots.size(); ++i) {
    const RobotSpec& robot = scenario.robots[i];
    AddRobot(worldbody, actuator, scenario.robot_model, static_cast<int>(i), robot.start,
             robot.yaw);
    if (options.goal_markers) {
      // Sites never collide: a disc of radius d_goal, the goal tolerance.
      Set(Add(worldbody, "site"), {{"name", RobotGoalSiteName(static_cast<int>(i))},
                                   {"type", "cylinder"},
                                   {"pos", Vec({robot.goal.x(), robot.goal.y(), 0.003})},
                                   {"size", Vec({scenario.profile.d_goal, 0.003})},
                                   {"rgba", PaletteRgba(static_cast<int>(i), 0.45)}});
    }
  }
  for (size_t k = 0; k < scenario.entities.size(); ++k) {
    AddEntity(worldbody, scenario.entities[k], static_cast<int>(k));
  }
  root->InsertEndChild(actuator);
  AddContactPairs(root, scenario.robot_model, static_cast<int>(scenario.robots.size()),
                  static_cast<int>(scenario.entities.size()),
                  static_cast<int>(layout.obstacles.size()));
  return Print(doc);
}

void WriteSceneMjcf(const Scenario& scenario, const std::string& path,
                    const SceneBuildOptions& options) {
  WriteFileAtomically(path, BuildSceneMjcf(scenario, options));
}

std::string BuildRobotMjcf(const RobotModelSpec& spec, const SceneBuildOptions& options) {
  CheckOptions(options);
  ValidateRobotModel(spec);
  XMLDocument doc;
  doc.InsertEndChild(doc.NewComment(
      "\n  SAGE differential-drive robot (0.6 x 0.5 m footprint) on a floor. Generated by\n"
      "  `sage_build_scene --robot-model -o mjcf/robot.xml` from the defaults of RobotModelSpec\n"
      "  (world/scenario.h); every scene embeds this model once per robot, renamed robot<i>.\n"
      "  Body origin: the wheel axle midpoint, x forward, z up. Both wheel hinges turn about +y,\n"
      "  so positive motor speeds (rad/s, velocity servos) drive forward. It touches the floor\n"
      "  with its tyres (their own friction, contact priority 1) and two frictionless ball\n"
      "  casters (condim 1), and everything else as its chassis and a box around each tyre\n"
      "  (group 3); the pairs that collide are listed in <contact> (collision=\"predefined\").\n"
      "  Open it with MuJoCo's viewer (simulate mjcf/robot.xml).\n"));
  XMLElement* root = doc.NewElement("mujoco");
  doc.InsertEndChild(root);
  root->SetAttribute("model", "sage_robot");
  AddPreamble(root, options, 3.0, 1);
  AddRobotNumerics(root, spec);
  XMLElement* worldbody = Add(root, "worldbody");
  AddFloorAndLight(worldbody, Eigen::Vector2d(3.0, 3.0));
  XMLElement* actuator = Add(root, "actuator");  // after the worldbody that defines its joints
  AddRobot(worldbody, actuator, spec, 0, Eigen::Vector2d::Zero(), 0.0);
  AddContactPairs(root, spec, 1, 0, 0);
  return Print(doc);
}

}  // namespace sage
