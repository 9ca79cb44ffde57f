#include "world/scenario.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "common/atomic_file.h"
#include "common/input_error.h"
#include "common/input_file.h"
#include "common/json_document.h"
#include "common/json_reader.h"
#include "common/number_format.h"
#include "world/robot_model.h"

namespace sage {

// ---------------------------------------------------------------------------------------------
// Timed trajectories.

Eigen::Vector2d TimedTrajectory::PositionAt(double t) const {
  if (points.empty()) return Eigen::Vector2d::Zero();
  if (points.size() == 1 || !(t > t0)) return points.front();
  if (t >= EndTime()) return points.back();
  const double s = (t - t0) / dt;
  const size_t i = std::min(static_cast<size_t>(s), points.size() - 2);
  const double frac = s - static_cast<double>(i);
  return (1.0 - frac) * points[i] + frac * points[i + 1];
}

Eigen::Vector2d TimedTrajectory::VelocityAt(double t) const {
  if (points.size() < 2 || t < t0 || t > EndTime()) return Eigen::Vector2d::Zero();
  const double s = (t - t0) / dt;
  const size_t i = std::min(static_cast<size_t>(s), points.size() - 2);
  return (points[i + 1] - points[i]) / dt;
}

Eigen::Vector2d EntityGeometry(const EntitySpec& entity) {
  const RoleTraits& traits = TraitsOf(entity.role);
  return Eigen::Vector2d(entity.geometry.x() > 0.0 ? entity.geometry.x() : traits.length,
                         entity.geometry.y() > 0.0 ? entity.geometry.y() : traits.width);
}

namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

constexpr char kSchema[] = "sage-scenario/1";

std::string FormatPoint(const Eigen::Vector2d& p) {
  return "(" + FormatNumber(p.x()) + ", " + FormatNumber(p.y()) + ")";
}

std::string Child(const std::string& path, std::string_view key) {
  return JsonChild(path, std::string(key));
}

std::string Element(const std::string& path, size_t index) { return JsonElement(path, index); }

// ---------------------------------------------------------------------------------------------
// DOM to Scenario: every accessor names the field it reads in its errors.

using Reader = JsonReader;

Eigen::Vector2d ReadPoint(const Reader& r, const Json& value, const std::string& path) {
  const std::array<double, 2> p = r.Pair(value, path);
  return Eigen::Vector2d(p[0], p[1]);
}

std::vector<Eigen::Vector2d> ReadPoints(const Reader& r, const Json& value,
                                        const std::string& path) {
  std::vector<Eigen::Vector2d> points;
  const Json& array = r.Array(value, path);
  points.reserve(array.size());
  for (size_t i = 0; i < array.size(); ++i)
    points.push_back(ReadPoint(r, array[i], Element(path, i)));
  return points;
}

// Rethrows "<field>: <what>" from MakeLayout and ValidateRobotModel under `path`.
[[noreturn]] void FailNested(const Reader& r, const std::string& path,
                             const std::invalid_argument& e) {
  const std::string message = e.what();
  const size_t colon = message.find(": ");
  if (colon == std::string::npos) r.Fail(path, message);
  r.Fail(Child(path, message.substr(0, colon)), message.substr(colon + 2));
}

// The SafetyProfile fields a file may override, in file order.
struct ProfileField {
  const char* name;
  double SafetyProfile::*member;
  bool zero_allowed;
};
constexpr ProfileField kProfileFields[] = {
    {"d_safe", &SafetyProfile::d_safe, true},
    {"v_max", &SafetyProfile::v_max, false},
    {"d_goal", &SafetyProfile::d_goal, false},
    {"v_lat_max", &SafetyProfile::v_lat_max, false},
    {"omega_max", &SafetyProfile::omega_max, false},
    {"personal_radius", &SafetyProfile::personal_radius, false},
    {"w_r2r", &SafetyProfile::w_r2r, true},
};

struct RobotModelField {
  const char* name;
  double RobotModelSpec::*member;
};
constexpr RobotModelField kRobotModelFields[] = {
    {"wheel_radius", &RobotModelSpec::wheel_radius},
    {"track_width", &RobotModelSpec::track_width},
    {"chassis_mass", &RobotModelSpec::chassis_mass},
    {"wheel_max_speed", &RobotModelSpec::wheel_max_speed},
    {"wheel_max_torque", &RobotModelSpec::wheel_max_torque},
    {"wheel_width", &RobotModelSpec::wheel_width},
    {"wheel_mass", &RobotModelSpec::wheel_mass},
    {"wheel_friction", &RobotModelSpec::wheel_friction},
    {"wheel_kv", &RobotModelSpec::wheel_kv},
    {"wheel_armature", &RobotModelSpec::wheel_armature},
    {"chassis_height", &RobotModelSpec::chassis_height},
    {"ground_clearance", &RobotModelSpec::ground_clearance},
    {"caster_radius", &RobotModelSpec::caster_radius},
    {"caster_mass", &RobotModelSpec::caster_mass},
    {"linear_acceleration_max", &RobotModelSpec::linear_acceleration_max},
    {"angular_acceleration_max", &RobotModelSpec::angular_acceleration_max},
};

constexpr std::string_view kKnownProfiles = "sim, eth_ucy, sdd";

SafetyProfile ReadProfile(const Reader& r, const Json& value, const std::string& path) {
  if (value.is_string()) {
    const std::string name = value.get<std::string>();
    const auto profile = ProfileByName(name);
    if (!profile) {
      r.Fail(path, "unknown profile '" + name + "' (known: " + std::string(kKnownProfiles) + ")");
    }
    return *profile;
  }
  if (!value.is_object()) {
    r.Fail(path, std::string("expected a profile name or an object, got ") + JsonTypeName(value));
  }
  r.CheckKeys(value, path,
              {"name", "base", "d_safe", "v_max", "d_goal", "v_lat_max", "omega_max",
               "personal_radius", "w_r2r"});
  const std::string name = r.NonEmptyString(r.Required(value, path, "name"), Child(path, "name"));
  std::optional<SafetyProfile> base;
  if (const Json* b = Reader::Optional(value, "base")) {
    const std::string base_name = r.String(*b, Child(path, "base"));
    base = ProfileByName(base_name);
    if (!base) {
      r.Fail(Child(path, "base"),
             "unknown profile '" + base_name + "' (known: " + std::string(kKnownProfiles) + ")");
    }
  } else {
    base = ProfileByName(name);
    if (!base) {
      r.Fail(Child(path, "name"), "unknown profile '" + name + "' (known: " +
                                      std::string(kKnownProfiles) + "; or give \"base\")");
    }
  }
  SafetyProfile profile = *base;
  profile.name = name;
  for (const ProfileField& f : kProfileFields) {
    if (const Json* v = Reader::Optional(value, f.name)) {
      const std::string field = Child(path, f.name);
      profile.*f.member = f.zero_allowed ? r.NonNegative(*v, field) : r.Positive(*v, field);
    }
  }
  return profile;
}

LayoutSpec ReadLayout(const Reader& r, const Json& value, const std::string& path) {
  r.ExpectObject(value, path);
  r.CheckKeys(value, path, {"type", "size", "passage_width", "island_radius"});
  LayoutSpec spec;
  const std::string type = r.String(r.Required(value, path, "type"), Child(path, "type"));
  const auto parsed = ParseLayout(type);
  if (!parsed) {
    std::string known;
    for (const LayoutType t : AllLayouts())
      known += (known.empty() ? "" : ", ") + std::string(LayoutName(t));
    r.Fail(Child(path, "type"), "unknown layout '" + type + "' (known: " + known + ")");
  }
  spec.type = *parsed;
  if (const Json* v = Reader::Optional(value, "size")) {
    spec.size = ReadPoint(r, *v, Child(path, "size"));
    for (int i = 0; i < 2; ++i) {
      if (spec.size[i] < 0.0) {
        r.Fail(Element(Child(path, "size"), i),
               FormatNumber(spec.size[i]) + " must not be negative");
      }
    }
  }
  if (const Json* v = Reader::Optional(value, "passage_width")) {
    spec.passage_width = r.NonNegative(*v, Child(path, "passage_width"));
  }
  if (const Json* v = Reader::Optional(value, "island_radius")) {
    spec.island_radius = r.NonNegative(*v, Child(path, "island_radius"));
  }
  return spec;
}

RobotModelSpec ReadRobotModel(const Reader& r, const Json& value, const std::string& path) {
  r.ExpectObject(value, path);
  RobotModelSpec spec;
  for (const auto& item : value.items()) {
    const auto it = std::find_if(std::begin(kRobotModelFields), std::end(kRobotModelFields),
                                 [&](const RobotModelField& f) { return item.key() == f.name; });
    if (it == std::end(kRobotModelFields)) {
      std::string list;
      for (const RobotModelField& f : kRobotModelFields)
        list += (list.empty() ? "" : ", ") + std::string(f.name);
      r.Fail(Child(path, item.key()), "unknown key (allowed: " + list + ")");
    }
    spec.*it->member = r.Number(item.value(), Child(path, item.key()));
  }
  try {
    ValidateRobotModel(spec);
  } catch (const std::invalid_argument& e) {
    FailNested(r, path, e);
  }
  return spec;
}

TimeLimitSpec ReadTimeLimit(const Reader& r, const Json& value, const std::string& path) {
  r.ExpectObject(value, path);
  r.CheckKeys(value, path, {"factor", "min_seconds"});
  TimeLimitSpec spec;
  if (const Json* v = Reader::Optional(value, "factor")) {
    spec.factor = r.Positive(*v, Child(path, "factor"));
  }
  if (const Json* v = Reader::Optional(value, "min_seconds")) {
    spec.min_seconds = r.NonNegative(*v, Child(path, "min_seconds"));
  }
  return spec;
}

TimedTrajectory ReadTrajectory(const Reader& r, const Json& value, const std::string& path) {
  r.ExpectObject(value, path);
  r.CheckKeys(value, path, {"t0", "dt", "points"});
  TimedTrajectory trajectory;
  if (const Json* v = Reader::Optional(value, "t0"))
    trajectory.t0 = r.Number(*v, Child(path, "t0"));
  if (const Json* v = Reader::Optional(value, "dt"))
    trajectory.dt = r.Positive(*v, Child(path, "dt"));
  const std::string points_path = Child(path, "points");
  trajectory.points = ReadPoints(r, r.Required(value, path, "points"), points_path);
  if (trajectory.points.empty()) r.Fail(points_path, "must hold at least one point");
  return trajectory;
}

// The behaviour's named options, in enum order (the first is the default).
constexpr std::array<std::pair<RobotAwareness, const char*>, 2> kRobotAwarenessNames = {{
    {RobotAwareness::kAware, "aware"},
    {RobotAwareness::kInvisible, "invisible"},
}};
constexpr std::array<std::pair<Attention, const char*>, 3> kAttentionNames = {{
    {Attention::kAttentive, "attentive"},
    {Attention::kDistracted, "distracted"},
    {Attention::kHurried, "hurried"},
}};

template <class Enum, size_t N>
Enum ReadNamed(const Reader& r, const Json& value, const std::string& path, const char* what,
               const std::array<std::pair<Enum, const char*>, N>& names) {
  const std::string name = r.String(value, path);
  std::string known;
  for (const auto& [option, option_name] : names) {
    if (name == option_name) return option;
    known += (known.empty() ? "" : ", ") + std::string(option_name);
  }
  r.Fail(path, "unknown " + std::string(what) + " '" + name + "' (known: " + known + ")");
}

template <class Enum, size_t N>
const char* NameOf(Enum option, const std::array<std::pair<Enum, const char*>, N>& names) {
  for (const auto& [o, name] : names) {
    if (o == option) return name;
  }
  return "?";
}

SocialForceBehaviour ReadBehaviour(const Reader& r, const Json& value, const std::string& path) {
  r.ExpectObject(value, path);
  r.CheckKeys(value, path,
              {"type", "start", "waypoints", "desired_speed", "start_time", "loop",
               "robot_awareness", "attention"});
  const std::string type = r.String(r.Required(value, path, "type"), Child(path, "type"));
  if (type != "social_force") {
    r.Fail(Child(path, "type"), "unknown behaviour '" + type + "' (known: social_force)");
  }
  SocialForceBehaviour b;
  b.start = ReadPoint(r, r.Required(value, path, "start"), Child(path, "start"));
  if (const Json* v = Reader::Optional(value, "waypoints")) {
    b.waypoints = ReadPoints(r, *v, Child(path, "waypoints"));
  }
  if (const Json* v = Reader::Optional(value, "desired_speed")) {
    b.desired_speed = r.NonNegative(*v, Child(path, "desired_speed"));
  }
  if (const Json* v = Reader::Optional(value, "start_time")) {
    b.start_time = r.NonNegative(*v, Child(path, "start_time"));
  }
  if (const Json* v = Reader::Optional(value, "loop")) b.loop = r.Bool(*v, Child(path, "loop"));
  if (b.loop && b.waypoints.size() < 2) {
    r.Fail(Child(path, "loop"), "a loop needs at least two waypoints");
  }
  if (const Json* v = Reader::Optional(value, "robot_awareness")) {
    b.robot_awareness =
        ReadNamed(r, *v, Child(path, "robot_awareness"), "robot awareness", kRobotAwarenessNames);
  }
  if (const Json* v = Reader::Optional(value, "attention")) {
    b.attention = ReadNamed(r, *v, Child(path, "attention"), "attention", kAttentionNames);
  }
  return b;
}

RobotSpec ReadRobot(const Reader& r, const Json& value, const std::string& path, size_t index) {
  r.ExpectObject(value, path);
  r.CheckKeys(value, path, {"name", "start", "yaw", "goal", "waypoints", "expert"});
  RobotSpec robot;
  robot.name = "robot" + std::to_string(index);
  if (const Json* v = Reader::Optional(value, "name"))
    robot.name = r.NonEmptyString(*v, Child(path, "name"));
  robot.start = ReadPoint(r, r.Required(value, path, "start"), Child(path, "start"));
  if (const Json* v = Reader::Optional(value, "yaw")) robot.yaw = r.Number(*v, Child(path, "yaw"));
  robot.goal = ReadPoint(r, r.Required(value, path, "goal"), Child(path, "goal"));
  if (const Json* v = Reader::Optional(value, "waypoints")) {
    robot.waypoints = ReadPoints(r, *v, Child(path, "waypoints"));
  }
  if (const Json* v = Reader::Optional(value, "expert")) {
    robot.expert = ReadTrajectory(r, *v, Child(path, "expert"));
  }
  return robot;
}

EntitySpec ReadEntity(const Reader& r, const Json& value, const std::string& path, size_t index) {
  r.ExpectObject(value, path);
  r.CheckKeys(value, path, {"name", "role", "geometry", "trajectory", "behaviour"});
  EntitySpec entity;
  entity.name = "entity" + std::to_string(index);
  if (const Json* v = Reader::Optional(value, "name"))
    entity.name = r.NonEmptyString(*v, Child(path, "name"));
  const std::string role_path = Child(path, "role");
  const std::string role = r.String(r.Required(value, path, "role"), role_path);
  const auto parsed = ParseRole(role);
  if (!parsed) r.Fail(role_path, "unknown role '" + role + "' (known: PHA, HNAA, SSAA)");
  if (*parsed == Role::kRobot) {
    r.Fail(role_path, "robots are listed under \"robots\"; entities are PHA, HNAA or SSAA");
  }
  entity.role = *parsed;
  if (const Json* v = Reader::Optional(value, "geometry")) {
    const std::string geometry_path = Child(path, "geometry");
    entity.geometry = ReadPoint(r, *v, geometry_path);
    for (int i = 0; i < 2; ++i) {
      if (!(entity.geometry[i] > 0.0)) {
        r.Fail(Element(geometry_path, i), FormatNumber(entity.geometry[i]) + " must be positive");
      }
    }
  }
  if (const Json* v = Reader::Optional(value, "trajectory")) {
    entity.trajectory = ReadTrajectory(r, *v, Child(path, "trajectory"));
  }
  if (const Json* v = Reader::Optional(value, "behaviour")) {
    entity.behaviour = ReadBehaviour(r, *v, Child(path, "behaviour"));
  }
  if (!entity.trajectory && !entity.behaviour) {
    r.Fail(path, "needs a \"trajectory\", a \"behaviour\" or both");
  }
  return entity;
}

// Checks that need the realised layout: robots clear of walls and of each other, behaviours
// inside the arena.
void CheckPlacement(const Reader& r, const Scenario& s, const Layout& layout) {
  const double robot_radius =
      CircumscribedRadius(TraitsOf(Role::kRobot).length, TraitsOf(Role::kRobot).width);
  const std::string bounds = "[" + FormatNumber(layout.min_corner.x()) + ", " +
                             FormatNumber(layout.max_corner.x()) + "] x [" +
                             FormatNumber(layout.min_corner.y()) + ", " +
                             FormatNumber(layout.max_corner.y()) + "]";
  const auto inside_arena = [&](const Eigen::Vector2d& p) {
    return p.x() >= layout.min_corner.x() && p.x() <= layout.max_corner.x() &&
           p.y() >= layout.min_corner.y() && p.y() <= layout.max_corner.y();
  };
  const auto check_robot_point = [&](const Eigen::Vector2d& p, const std::string& path) {
    if (!inside_arena(p)) r.Fail(path, FormatPoint(p) + " is outside the arena " + bounds);
    const double clearance = layout.Clearance(p);
    if (clearance < robot_radius) {
      r.Fail(path, FormatPoint(p) +
                       (clearance < 0.0 ? " is inside a wall" : " is too close to a wall") +
                       " (clearance " + FormatNumber(clearance) + " m < robot radius " +
                       FormatNumber(robot_radius) + " m)");
    }
  };
  for (size_t i = 0; i < s.robots.size(); ++i) {
    const std::string path = Element("robots", i);
    check_robot_point(s.robots[i].start, Child(path, "start"));
    check_robot_point(s.robots[i].goal, Child(path, "goal"));
    for (size_t w = 0; w < s.robots[i].waypoints.size(); ++w) {
      check_robot_point(s.robots[i].waypoints[w], Element(Child(path, "waypoints"), w));
    }
    for (size_t j = 0; j < i; ++j) {
      const double d = (s.robots[i].start - s.robots[j].start).norm();
      if (d < 2.0 * robot_radius) {
        r.Fail(Child(path, "start"), "overlaps robots[" + std::to_string(j) + "] (starts " +
                                         FormatNumber(d) + " m apart, need " +
                                         FormatNumber(2.0 * robot_radius) + " m)");
      }
    }
  }
  for (size_t k = 0; k < s.entities.size(); ++k) {
    if (!s.entities[k].behaviour) continue;
    const std::string path = Child(Element("entities", k), "behaviour");
    const SocialForceBehaviour& b = *s.entities[k].behaviour;
    const auto check = [&](const Eigen::Vector2d& p, const std::string& field) {
      if (!inside_arena(p)) r.Fail(field, FormatPoint(p) + " is outside the arena " + bounds);
      if (layout.Clearance(p) < 0.0) r.Fail(field, FormatPoint(p) + " is inside a wall");
    };
    check(b.start, Child(path, "start"));
    for (size_t w = 0; w < b.waypoints.size(); ++w) {
      check(b.waypoints[w], Element(Child(path, "waypoints"), w));
    }
  }
}

template <class Spec>
void CheckUniqueNames(const Reader& r, const std::vector<Spec>& specs, const std::string& list) {
  std::map<std::string, size_t> seen;
  for (size_t i = 0; i < specs.size(); ++i) {
    const auto [it, inserted] = seen.emplace(specs[i].name, i);
    if (!inserted) {
      r.Fail(Child(Element(list, i), "name"),
             "duplicate name '" + specs[i].name + "' (also " + Element(list, it->second) + ")");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Scenario to text.

// Refuses non-finite numbers, which JSON cannot represent (nlohmann would write null).
class Writer {
 public:
  explicit Writer(const std::string& name) : name_(name) {}
  double Number(double v, const std::string& path) const {
    if (!std::isfinite(v)) {
      throw ScenarioError("scenario '" + name_ + "': " + path + ": not a finite number");
    }
    return v;
  }
  OrderedJson Pair(const Eigen::Vector2d& p, const std::string& path) const {
    return OrderedJson::array({Number(p.x(), Element(path, 0)), Number(p.y(), Element(path, 1))});
  }
  OrderedJson Points(const std::vector<Eigen::Vector2d>& points, const std::string& path) const {
    OrderedJson array = OrderedJson::array();
    for (size_t i = 0; i < points.size(); ++i) array.push_back(Pair(points[i], Element(path, i)));
    return array;
  }
  OrderedJson Trajectory(const TimedTrajectory& t, const std::string& path) const {
    OrderedJson j = OrderedJson::object();
    j["t0"] = Number(t.t0, Child(path, "t0"));
    j["dt"] = Number(t.dt, Child(path, "dt"));
    j["points"] = Points(t.points, Child(path, "points"));
    return j;
  }

 private:
  const std::string& name_;
};

bool SameProfile(const SafetyProfile& a, const SafetyProfile& b) {
  if (a.name != b.name) return false;
  for (const ProfileField& f : kProfileFields) {
    if (a.*f.member != b.*f.member) return false;
  }
  return true;
}

OrderedJson ProfileToJson(const Writer& w, const SafetyProfile& profile) {
  const auto named = ProfileByName(profile.name);
  if (named && SameProfile(*named, profile)) return profile.name;
  // An override object: only the fields that differ from its base.
  const SafetyProfile base = named ? *named : *ProfileByName("sim");
  OrderedJson j = OrderedJson::object();
  j["name"] = profile.name;
  if (!named) j["base"] = base.name;
  for (const ProfileField& f : kProfileFields) {
    if (profile.*f.member != base.*f.member) {
      j[f.name] = w.Number(profile.*f.member, Child("profile", f.name));
    }
  }
  return j;
}

bool IsScalar(const OrderedJson& j) { return !j.is_structured(); }

// Two-space indentation, with arrays of scalars (points, sizes) kept on one line so that
// trajectories read as one point per line.
void Print(const OrderedJson& j, int indent, std::string& out) {
  const std::string pad(indent + 2, ' ');
  if (j.is_object()) {
    if (j.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    size_t n = 0;
    for (const auto& item : j.items()) {
      out += pad + OrderedJson(item.key()).dump() + ": ";
      Print(item.value(), indent + 2, out);
      out += ++n < j.size() ? ",\n" : "\n";
    }
    out += std::string(indent, ' ') + "}";
  } else if (j.is_array()) {
    if (j.empty()) {
      out += "[]";
      return;
    }
    if (std::all_of(j.begin(), j.end(), IsScalar)) {
      out += "[";
      for (size_t i = 0; i < j.size(); ++i) out += (i ? ", " : "") + j[i].dump();
      out += "]";
      return;
    }
    out += "[\n";
    for (size_t i = 0; i < j.size(); ++i) {
      out += pad;
      Print(j[i], indent + 2, out);
      out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out += std::string(indent, ' ') + "]";
  } else {
    out += j.dump();
  }
}

Scenario ReadScenario(const Json& root, const std::string& source) {
  const Reader r(source);
  r.ExpectObject(root, "");
  r.CheckKeys(root, "",
              {"schema", "name", "seed", "duration", "time_limit", "profile", "layout",
               "robot_model", "robots", "entities"});
  const std::string schema = r.String(r.Required(root, "", "schema"), "schema");
  if (schema != kSchema) {
    r.Fail("schema", "unsupported schema '" + schema + "' (expected '" + kSchema + "')");
  }

  Scenario s;
  s.name = r.NonEmptyString(r.Required(root, "", "name"), "name");
  if (const Json* v = Reader::Optional(root, "seed")) s.seed = r.Unsigned(*v, "seed");
  s.duration = r.Positive(r.Required(root, "", "duration"), "duration");
  if (s.duration > kMaxScenarioDuration) {
    r.Fail("duration", "must be at most " + std::to_string(static_cast<int>(kMaxScenarioDuration)) +
                           " s (the schema's limit)");
  }
  if (const Json* v = Reader::Optional(root, "time_limit")) {
    s.time_limit = ReadTimeLimit(r, *v, "time_limit");
  }
  s.profile = *ProfileByName("sim");
  if (const Json* v = Reader::Optional(root, "profile")) s.profile = ReadProfile(r, *v, "profile");
  s.layout = ReadLayout(r, r.Required(root, "", "layout"), "layout");
  if (const Json* v = Reader::Optional(root, "robot_model")) {
    s.robot_model = ReadRobotModel(r, *v, "robot_model");
  }

  const Json& robots = r.Array(r.Required(root, "", "robots"), "robots");
  if (robots.empty()) r.Fail("robots", "must list at least one robot");
  if (robots.size() > static_cast<size_t>(kMaxScenarioRobots)) {
    r.Fail("robots", std::to_string(robots.size()) + " robots, the schema's limit is " +
                         std::to_string(kMaxScenarioRobots));
  }
  for (size_t i = 0; i < robots.size(); ++i) {
    s.robots.push_back(ReadRobot(r, robots[i], Element("robots", i), i));
  }
  if (const Json* v = Reader::Optional(root, "entities")) {
    const Json& entities = r.Array(*v, "entities");
    if (entities.size() > static_cast<size_t>(kMaxScenarioEntities)) {
      r.Fail("entities", std::to_string(entities.size()) + " entities, the schema's limit is " +
                             std::to_string(kMaxScenarioEntities));
    }
    for (size_t k = 0; k < entities.size(); ++k) {
      s.entities.push_back(ReadEntity(r, entities[k], Element("entities", k), k));
    }
  }
  CheckUniqueNames(r, s.robots, "robots");
  CheckUniqueNames(r, s.entities, "entities");

  Layout layout;
  try {
    layout = MakeLayout(s.layout);
  } catch (const std::invalid_argument& e) {
    FailNested(r, "layout", e);
  }
  CheckPlacement(r, s, layout);
  return s;
}

}  // namespace

Scenario ParseScenario(const std::string& json_text, const std::string& source) {
  return ReadAs<ScenarioError>(
      [&] { return ReadScenario(ParseJsonDocument(json_text, source), source); });
}

Scenario LoadScenario(const std::string& path) {
  return ParseScenario(ReadAs<ScenarioError>([&] { return ReadInputFile(path); }), path);
}

std::string ScenarioToJson(const Scenario& s) {
  const Writer w(s.name);
  OrderedJson root = OrderedJson::object();
  root["schema"] = kSchema;
  root["name"] = s.name;
  root["seed"] = s.seed;
  root["duration"] = w.Number(s.duration, "duration");
  const TimeLimitSpec default_limit;
  if (s.time_limit.factor != default_limit.factor ||
      s.time_limit.min_seconds != default_limit.min_seconds) {
    OrderedJson limit = OrderedJson::object();
    limit["factor"] = w.Number(s.time_limit.factor, "time_limit.factor");
    limit["min_seconds"] = w.Number(s.time_limit.min_seconds, "time_limit.min_seconds");
    root["time_limit"] = limit;
  }
  root["profile"] = ProfileToJson(w, s.profile);

  OrderedJson layout = OrderedJson::object();
  layout["type"] = std::string(LayoutName(s.layout.type));
  if (s.layout.size.x() != 0.0 || s.layout.size.y() != 0.0) {
    layout["size"] = w.Pair(s.layout.size, "layout.size");
  }
  if (s.layout.passage_width != 0.0) {
    layout["passage_width"] = w.Number(s.layout.passage_width, "layout.passage_width");
  }
  if (s.layout.island_radius != 0.0) {
    layout["island_radius"] = w.Number(s.layout.island_radius, "layout.island_radius");
  }
  root["layout"] = layout;

  // Only the parameters that differ from the defaults, so that files stay short.
  const RobotModelSpec defaults;
  OrderedJson model = OrderedJson::object();
  for (const RobotModelField& f : kRobotModelFields) {
    if (s.robot_model.*f.member != defaults.*f.member) {
      model[f.name] = w.Number(s.robot_model.*f.member, Child("robot_model", f.name));
    }
  }
  if (!model.empty()) root["robot_model"] = model;

  OrderedJson robots = OrderedJson::array();
  for (size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSpec& robot = s.robots[i];
    const std::string path = Element("robots", i);
    OrderedJson j = OrderedJson::object();
    j["name"] = robot.name;
    j["start"] = w.Pair(robot.start, Child(path, "start"));
    j["yaw"] = w.Number(robot.yaw, Child(path, "yaw"));
    j["goal"] = w.Pair(robot.goal, Child(path, "goal"));
    if (!robot.waypoints.empty()) {
      j["waypoints"] = w.Points(robot.waypoints, Child(path, "waypoints"));
    }
    if (robot.expert) j["expert"] = w.Trajectory(*robot.expert, Child(path, "expert"));
    robots.push_back(j);
  }
  root["robots"] = robots;

  OrderedJson entities = OrderedJson::array();
  for (size_t k = 0; k < s.entities.size(); ++k) {
    const EntitySpec& entity = s.entities[k];
    const std::string path = Element("entities", k);
    OrderedJson j = OrderedJson::object();
    j["name"] = entity.name;
    j["role"] = std::string(TraitsOf(entity.role).name);
    if (entity.geometry.x() != 0.0 || entity.geometry.y() != 0.0) {
      j["geometry"] = w.Pair(entity.geometry, Child(path, "geometry"));
    }
    if (entity.trajectory)
      j["trajectory"] = w.Trajectory(*entity.trajectory, Child(path, "trajectory"));
    if (entity.behaviour) {
      const SocialForceBehaviour& b = *entity.behaviour;
      const std::string bpath = Child(path, "behaviour");
      OrderedJson jb = OrderedJson::object();
      jb["type"] = "social_force";
      jb["start"] = w.Pair(b.start, Child(bpath, "start"));
      jb["waypoints"] = w.Points(b.waypoints, Child(bpath, "waypoints"));
      jb["desired_speed"] = w.Number(b.desired_speed, Child(bpath, "desired_speed"));
      jb["start_time"] = w.Number(b.start_time, Child(bpath, "start_time"));
      jb["loop"] = b.loop;
      // Only options that differ from their defaults, so that older files stay byte-identical.
      if (b.robot_awareness != RobotAwareness::kAware) {
        jb["robot_awareness"] = NameOf(b.robot_awareness, kRobotAwarenessNames);
      }
      if (b.attention != Attention::kAttentive) {
        jb["attention"] = NameOf(b.attention, kAttentionNames);
      }
      j["behaviour"] = jb;
    }
    entities.push_back(j);
  }
  root["entities"] = entities;

  std::string out;
  Print(root, 0, out);
  out += "\n";
  return out;
}

void SaveScenario(const Scenario& scenario, const std::string& path) {
  WriteFileAtomically(path, ScenarioToJson(scenario));
}

}  // namespace sage
