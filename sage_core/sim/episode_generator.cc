#include "sage_core/sim/episode_generator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

#include "common/split_mix64.h"
#include "sage_core/observation.h"
#include "sage_core/sim/waypoint_follower.h"
#include "world/safety_profile.h"

namespace sage {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWallHalfThickness = 0.1;  // of the bottleneck/doorway divider (world/layout.cc)
constexpr double kGapApproach = 1.2;        // via-points this far either side of a gap (m)
constexpr double kCrossingBand = 4.0;       // half width of the crossing streams (m)
constexpr int kRobotAttempts = 200;
constexpr int kEntityAttempts = 60;

// Draws built on the engine's raw 64-bit output only: the standard distributions are
// implementation-defined, and the episodes must not depend on the standard library's version.
class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  int Int(int lo, int hi) {  // inclusive
    return lo + static_cast<int>(engine_() % static_cast<uint64_t>(hi - lo + 1));
  }
  bool Chance(double p) { return Uniform() < p; }
  double Normal() {  // Box-Muller
    const double u1 = 1.0 - Uniform();
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937_64 engine_;
};

double RoleRadius(Role role) {
  const RoleTraits& t = TraitsOf(role);
  return CircumscribedRadius(t.length, t.width);
}

// The narrowest passage an entity's flow goes through in a layout (m).
double NarrowestPassage(const Layout& layout) {
  const LayoutSpec& s = layout.spec;
  switch (s.type) {
    case LayoutType::kCorridor:
    case LayoutType::kHallway:
      return s.size.y();
    case LayoutType::kBottleneck:
    case LayoutType::kDoorway:
    case LayoutType::kIntersection:
      return s.passage_width;
    case LayoutType::kRoundabout:
      return 0.5 * std::min(s.size.x(), s.size.y()) - s.island_radius;
    default:
      return std::numeric_limits<double>::infinity();
  }
}

// A role whose body fits the layout's flows: vehicles and riders that do not fit (with 0.2 m
// to spare) become the next smaller role, so that nobody is spawned where it cannot move.
Role FittingRole(Role role, const Layout& layout) {
  const double passage = NarrowestPassage(layout);
  while (role != Role::kPha && 2.0 * RoleRadius(role) + 0.2 > passage) {
    role = static_cast<Role>(RoleId(role) - 1);
  }
  return role;
}

double WalkableArea(const Layout& layout) {
  constexpr double kCell = 0.25;
  int free = 0;
  for (double x = layout.min_corner.x() + 0.5 * kCell; x < layout.max_corner.x(); x += kCell) {
    for (double y = layout.min_corner.y() + 0.5 * kCell; y < layout.max_corner.y(); y += kCell) {
      free += layout.Clearance(Eigen::Vector2d(x, y)) > 0.0;
    }
  }
  return free * kCell * kCell;
}

struct Route {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> waypoints;  // for robots: via-points, then the goal
  bool loop = false;
};

// Routes that follow the structure of each layout (arena centred on the origin).
class RouteMaker {
 public:
  RouteMaker(const Layout& layout, Random& rng)
      : layout_(layout), rng_(rng), hx_(layout.max_corner.x()), hy_(layout.max_corner.y()) {}

  Route Entity(Role role, double radius) {
    const double m = radius + 0.2;
    switch (layout_.spec.type) {
      case LayoutType::kOpen:
      case LayoutType::kOpenCrowd:
        return Wander(m);
      case LayoutType::kCrossing:
        return CrossingStream(m, rng_.Int(0, 1), rng_.Chance(0.5) ? 1.0 : -1.0);
      case LayoutType::kCorridor:
      case LayoutType::kHallway:
        return Tube(m);
      case LayoutType::kBottleneck:
      case LayoutType::kDoorway:
        return ThroughGap(m);
      case LayoutType::kIntersection:
        return Roads(radius);
      case LayoutType::kRoundabout:
        return AroundIsland(m, role == Role::kPha && rng_.Chance(0.2) ? -1.0 : 1.0);
    }
    return Wander(m);
  }

  // Two robots that swap sides: the second starts near the first's goal and vice versa, and
  // their paths cross those of the other pairs.
  std::pair<Route, Route> RobotPair(double radius, int pair_index) {
    const double m = radius + 0.3;
    Route a, b;
    switch (layout_.spec.type) {
      case LayoutType::kOpen:
      case LayoutType::kOpenCrowd: {
        const double h = std::min(hx_, hy_);
        const double phi = rng_.Uniform(-kPi, kPi);
        const double rho = rng_.Uniform(0.5 * h, h - m);
        a.start = rho * Eigen::Vector2d(std::cos(phi), std::sin(phi));
        const double psi = phi + kPi + rng_.Uniform(-0.4, 0.4);
        const double rho2 = rng_.Uniform(0.5 * h, h - m);
        const Eigen::Vector2d goal = rho2 * Eigen::Vector2d(std::cos(psi), std::sin(psi));
        a.waypoints = {goal};
        b.start = goal;
        b.waypoints = {a.start};
        break;
      }
      case LayoutType::kCrossing: {
        const int axis = pair_index % 2;
        const double dir = (pair_index / 2) % 2 == 0 ? 1.0 : -1.0;
        const double h = axis == 0 ? hx_ : hy_;
        const double band = std::min(kCrossingBand, (axis == 0 ? hy_ : hx_) - m);
        const Eigen::Vector2d s =
            Along(axis, -dir * (h - m - rng_.Uniform(0.0, 3.0)), rng_.Uniform(-band, band));
        const Eigen::Vector2d g =
            Along(axis, dir * (h - m - rng_.Uniform(0.0, 3.0)), rng_.Uniform(-band, band));
        a.start = s;
        a.waypoints = {g};
        b.start = g;
        b.waypoints = {s};
        break;
      }
      case LayoutType::kCorridor:
      case LayoutType::kHallway: {
        const double span = 0.4 * hx_;
        const Eigen::Vector2d s(-(hx_ - m - rng_.Uniform(0.0, span)),
                                rng_.Uniform(-hy_ + m, hy_ - m));
        const Eigen::Vector2d g(hx_ - m - rng_.Uniform(0.0, span), rng_.Uniform(-hy_ + m, hy_ - m));
        a.start = s;
        a.waypoints = {g};
        b.start = g;
        b.waypoints = {s};
        break;
      }
      case LayoutType::kBottleneck:
      case LayoutType::kDoorway: {
        const Eigen::Vector2d s = InRoom(-1.0, m);
        const Eigen::Vector2d g = InRoom(1.0, m);
        a.start = s;
        a.waypoints = {GapSide(-1.0), GapSide(1.0), g};
        b.start = g;
        b.waypoints = {GapSide(1.0), GapSide(-1.0), s};
        break;
      }
      case LayoutType::kIntersection: {
        const int arm_a = rng_.Int(0, 3);
        const int arm_b = (arm_a + rng_.Int(1, 3)) % 4;
        const double w = layout_.spec.passage_width;
        const double lo = 0.5 * w + m + 1.0, hi = hx_ - m;
        const double rho_a = rng_.Uniform(lo, hi), rho_b = rng_.Uniform(lo, hi);
        const double lane = 0.25 * w;
        a.start = LanePoint(arm_a, rho_a, -lane);
        a.waypoints = {LanePoint(arm_a, 0.5 * w, -lane), LanePoint(arm_b, 0.5 * w, lane),
                       LanePoint(arm_b, rho_b, lane)};
        b.start = LanePoint(arm_b, rho_b, -lane);
        b.waypoints = {LanePoint(arm_b, 0.5 * w, -lane), LanePoint(arm_a, 0.5 * w, lane),
                       LanePoint(arm_a, rho_a, lane)};
        break;
      }
      case LayoutType::kRoundabout: {
        const double r_lo = layout_.spec.island_radius + m + 0.5;
        const double r_hi = std::min(hx_, hy_) - m;
        const double alpha = rng_.Uniform(-kPi, kPi);
        const double beta = alpha + kPi + rng_.Uniform(-0.5, 0.5);
        const double ra = rng_.Uniform(r_lo, r_hi), rb = rng_.Uniform(r_lo, r_hi);
        a = Arc(alpha, ra, beta, rb);
        b = Arc(beta, rb, alpha + 2.0 * kPi, ra);
        break;
      }
    }
    return {a, b};
  }

  // Anywhere to anywhere at least 3 m away: used when a layout-specific pair cannot be placed.
  Route RobotFallback(double radius) {
    const double m = radius + 0.3;
    Route r;
    r.start = Box(m);
    Eigen::Vector2d g = Box(m);
    for (int i = 0; i < 20 && (g - r.start).norm() < 3.0; ++i) g = Box(m);
    r.waypoints = {g};
    return r;
  }

 private:
  Eigen::Vector2d Box(double m) {
    return Eigen::Vector2d(rng_.Uniform(-hx_ + m, hx_ - m), rng_.Uniform(-hy_ + m, hy_ - m));
  }
  static Eigen::Vector2d Along(int axis, double u, double c) {
    return axis == 0 ? Eigen::Vector2d(u, c) : Eigen::Vector2d(c, u);
  }
  Eigen::Vector2d InRoom(double side, double m) {
    return Eigen::Vector2d(side * rng_.Uniform(kWallHalfThickness + m, hx_ - m),
                           rng_.Uniform(-hy_ + m, hy_ - m));
  }
  static Eigen::Vector2d GapSide(double side) { return Eigen::Vector2d(side * kGapApproach, 0.0); }

  // Arm k of the intersection points along (1,0), (0,1), (-1,0), (0,-1). `offset` > 0 is the
  // right-hand lane of outbound travel, < 0 that of inbound travel.
  static Eigen::Vector2d LanePoint(int arm, double rho, double offset) {
    const double angle = 0.5 * kPi * arm;
    const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d right(d.y(), -d.x());
    return rho * d + offset * right;
  }

  Route Wander(double m) {
    Route r;
    r.start = Box(m);
    Eigen::Vector2d last = r.start;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector2d p = Box(m);
      for (int i = 0; i < 10 && (p - last).norm() < 4.0; ++i) p = Box(m);
      r.waypoints.push_back(p);
      last = p;
    }
    r.loop = true;
    return r;
  }

  Route CrossingStream(double m, int axis, double dir) {
    const double h = axis == 0 ? hx_ : hy_;
    const double band = std::max(0.0, std::min(kCrossingBand, (axis == 0 ? hy_ : hx_) - m));
    Route r;
    r.start = Along(axis, rng_.Uniform(-h + m, h - m), rng_.Uniform(-band, band));
    r.waypoints = {Along(axis, dir * (h - m), rng_.Uniform(-band, band)),
                   Along(axis, -dir * (h - m), rng_.Uniform(-band, band))};
    r.loop = true;
    return r;
  }

  Route Tube(double m) {
    const double dir = rng_.Chance(0.5) ? 1.0 : -1.0;
    const double lat = std::max(0.0, hy_ - m);
    Route r;
    r.start = Eigen::Vector2d(rng_.Uniform(-hx_ + m, hx_ - m), rng_.Uniform(-lat, lat));
    r.waypoints = {Eigen::Vector2d(dir * (hx_ - m), rng_.Uniform(-lat, lat)),
                   Eigen::Vector2d(-dir * (hx_ - m), rng_.Uniform(-lat, lat))};
    r.loop = true;
    return r;
  }

  Route ThroughGap(double m) {
    const double side = rng_.Chance(0.5) ? 1.0 : -1.0;
    Route r;
    r.start = InRoom(side, m);
    r.waypoints = {GapSide(side),  GapSide(-side), InRoom(-side, m),
                   GapSide(-side), GapSide(side),  InRoom(side, m)};
    r.loop = true;
    return r;
  }

  // Commuting between two arms on the right-hand lanes, through the junction.
  Route Roads(double radius) {
    const double w = layout_.spec.passage_width;
    const double lane = 0.25 * w;
    const double jitter = std::max(0.0, 0.25 * w - radius - 0.05);
    const double hi = hx_ - radius - 0.5;
    const int arm_a = rng_.Int(0, 3);
    const int arm_b = (arm_a + rng_.Int(1, 3)) % 4;
    auto lane_offset = [&](double sign) { return sign * lane + rng_.Uniform(-jitter, jitter); };
    std::vector<Eigen::Vector2d> loop = {
        LanePoint(arm_a, hi, lane_offset(-1.0)),     LanePoint(arm_a, 0.5 * w, lane_offset(-1.0)),
        LanePoint(arm_b, 0.5 * w, lane_offset(1.0)), LanePoint(arm_b, hi, lane_offset(1.0)),
        LanePoint(arm_b, hi, lane_offset(-1.0)),     LanePoint(arm_b, 0.5 * w, lane_offset(-1.0)),
        LanePoint(arm_a, 0.5 * w, lane_offset(1.0)), LanePoint(arm_a, hi, lane_offset(1.0))};
    // Start anywhere along the commute (lanes, junction), heading for the next corner.
    const int n = static_cast<int>(loop.size());
    const int leg = rng_.Int(0, n - 1);
    Route r;
    r.start = loop[leg] + rng_.Uniform() * (loop[(leg + 1) % n] - loop[leg]);
    for (int k = 1; k <= n; ++k) r.waypoints.push_back(loop[(leg + k) % n]);
    r.loop = true;
    return r;
  }

  Route AroundIsland(double m, double dir) {
    const double r_lo = layout_.spec.island_radius + m + 0.3;
    const double r_hi = std::min(hx_, hy_) - m - 0.3;
    const double ring = rng_.Uniform(r_lo, std::max(r_lo, r_hi));
    const double alpha = rng_.Uniform(-kPi, kPi);
    Route r;
    r.start = ring * Eigen::Vector2d(std::cos(alpha), std::sin(alpha));
    for (int k = 1; k <= 8; ++k) {
      const double angle = alpha + dir * k * 0.25 * kPi;
      const double rho = std::clamp(ring + rng_.Uniform(-0.3, 0.3), r_lo, std::max(r_lo, r_hi));
      r.waypoints.push_back(rho * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
    }
    r.loop = true;
    return r;
  }

  // Counter-clockwise around the island from angle a0 (radius ra) to a1 > a0 (radius rb).
  static Route Arc(double a0, double ra, double a1, double rb) {
    Route r;
    r.start = ra * Eigen::Vector2d(std::cos(a0), std::sin(a0));
    const int n = std::max(1, static_cast<int>(std::ceil((a1 - a0) / (0.25 * kPi))));
    for (int k = 1; k <= n; ++k) {
      const double f = static_cast<double>(k) / n;
      const double angle = a0 + f * (a1 - a0);
      const double rho = ra + f * (rb - ra);
      r.waypoints.push_back(rho * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
    }
    return r;
  }

  const Layout& layout_;
  Random& rng_;
  double hx_, hy_;
};

class Quantiser {
 public:
  explicit Quantiser(double resolution) : resolution_(resolution) {}
  Eigen::Vector2d operator()(const Eigen::Vector2d& p) const {
    if (resolution_ <= 0.0) return p;
    // Divide by an exact integer count per metre so that printing gives short decimals.
    const double per_metre = std::round(1.0 / resolution_);
    return Eigen::Vector2d(std::round(p.x() * per_metre) / per_metre,
                           std::round(p.y() * per_metre) / per_metre);
  }
  void Apply(Route& r) const {
    r.start = (*this)(r.start);
    for (Eigen::Vector2d& w : r.waypoints) w = (*this)(w);
  }

 private:
  double resolution_;
};

struct Body {
  Eigen::Vector2d position;
  double radius;
};

// Clear of every body by `gap`, of robots (the first `robots` bodies) by `robot_gap`.
bool ClearOf(const std::vector<Body>& bodies, const Eigen::Vector2d& p, double radius, double gap,
             size_t robots = 0, double robot_gap = 0.0) {
  for (size_t i = 0; i < bodies.size(); ++i) {
    const Body& b = bodies[i];
    const double need = b.radius + radius + (i < robots ? std::max(gap, robot_gap) : gap);
    if ((b.position - p).squaredNorm() < need * need) return false;
  }
  return true;
}

bool RouteFree(const Layout& layout, const Route& route, double start_radius,
               double waypoint_radius) {
  if (!layout.IsFree(route.start, start_radius)) return false;
  for (const Eigen::Vector2d& w : route.waypoints) {
    if (!layout.IsFree(w, waypoint_radius)) return false;
  }
  return true;
}

std::string Format(const char* pattern, uint64_t a, uint64_t b) {
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), pattern, static_cast<unsigned long long>(a),
                static_cast<unsigned long long>(b));
  return buffer;
}

}  // namespace

std::string_view EpisodeSetName(EpisodeSet set) {
  return set == EpisodeSet::kControlled ? "controlled" : "socialgym";
}

std::optional<EpisodeSet> ParseEpisodeSet(std::string_view name) {
  if (name == "controlled") return EpisodeSet::kControlled;
  if (name == "socialgym") return EpisodeSet::kSocialGym;
  return std::nullopt;
}

const std::vector<LayoutType>& EpisodeSetLayouts(EpisodeSet set) {
  static const std::vector<LayoutType> kControlled = {
      LayoutType::kOpen, LayoutType::kCrossing, LayoutType::kCorridor, LayoutType::kBottleneck,
      LayoutType::kIntersection};
  static const std::vector<LayoutType> kSocialGym = {
      LayoutType::kDoorway, LayoutType::kHallway, LayoutType::kIntersection,
      LayoutType::kRoundabout, LayoutType::kOpenCrowd};
  return set == EpisodeSet::kControlled ? kControlled : kSocialGym;
}

std::string_view EpisodeSplitName(EpisodeSplit split) {
  return split == EpisodeSplit::kTrain ? "train" : "test";
}

std::optional<EpisodeSplit> ParseEpisodeSplit(std::string_view name) {
  if (name == "train") return EpisodeSplit::kTrain;
  if (name == "test") return EpisodeSplit::kTest;
  return std::nullopt;
}

std::string EpisodeJsonLine(const Scenario& scenario) {
  // ScenarioToJson minus the whitespace between tokens (a parse and dump would cost as much as
  // generating the episode).
  const std::string pretty = ScenarioToJson(scenario);
  std::string line;
  line.reserve(pretty.size());
  bool in_string = false, escaped = false;
  for (const char c : pretty) {
    if (in_string) {
      line += c;
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
      line += c;
    } else if (c != ' ' && c != '\n' && c != '\r' && c != '\t') {
      line += c;
    }
  }
  return line;
}

int DefaultEpisodeCount(EpisodeSplit split) { return split == EpisodeSplit::kTrain ? 8192 : 1024; }

void ValidateEpisodeGeneratorConfig(const EpisodeGeneratorConfig& c) {
  auto fail = [](const std::string& field, const std::string& what) {
    throw std::invalid_argument("episode config: " + field + ": " + what);
  };
  if (c.min_robots < 1 || c.max_robots < c.min_robots || c.max_robots > 64) {
    fail("robots", "need 1 <= min <= max <= 64");
  }
  if (c.entities < 0 || c.entities > 1000) fail("entities", "need 0..1000");
  double mix = 0.0;
  for (double p : c.role_mix) {
    if (!std::isfinite(p) || p < 0.0) fail("role_mix", "shares must be finite and >= 0");
    mix += p;
  }
  if (!(mix > 0.0)) fail("role_mix", "shares must not all be zero");
  if (c.steps < 2 || c.steps > 100000) fail("steps", "need 2..100000");
  const double ratio = kStepDt / c.sim_dt;
  if (!(c.sim_dt > 0.0) || std::abs(ratio - std::round(ratio)) > 1e-9) {
    fail("sim_dt", "must divide 0.4 s");
  }
  if (!(c.max_density > 0.0)) fail("max_density", "must be > 0");
  if (!(c.spawn_gap >= 0.0)) fail("spawn_gap", "must be >= 0");
  if (!(c.entity_gap >= 0.0)) fail("entity_gap", "must be >= 0");
  if (!(c.position_resolution >= 0.0) || c.position_resolution > 0.01) {
    fail("position_resolution", "must be in [0, 0.01] m");
  }
  if (!(c.robot_speed_min > 0.0) || c.robot_speed_max < c.robot_speed_min) {
    fail("robot_speed", "need 0 < min <= max");
  }
}

EpisodeGenerator::EpisodeGenerator(EpisodeGeneratorConfig config) : config_(std::move(config)) {
  ValidateEpisodeGeneratorConfig(config_);
  for (LayoutType type : EpisodeSetLayouts(config_.set)) {
    LayoutSpec spec;
    spec.type = type;
    layouts_.push_back(MakeLayout(spec));
    free_area_.push_back(WalkableArea(layouts_.back()));
  }
}

LayoutType EpisodeGenerator::LayoutOf(uint64_t index) const {
  return layouts_[index % layouts_.size()].spec.type;
}

uint64_t EpisodeGenerator::EpisodeSeed(uint64_t index) const {
  // Distinct streams per split; SplitMix64 decorrelates neighbouring indices and seeds.
  const uint64_t split_tag = config_.split == EpisodeSplit::kTrain ? 0x5452414Eull : 0x54455354ull;
  return SplitMix64(SplitMix64(config_.seed ^ SplitMix64(split_tag)) ^ SplitMix64(index + 1));
}

Scenario EpisodeGenerator::Generate(uint64_t index) const {
  const size_t layout_index = index % layouts_.size();
  const Layout& layout = layouts_[layout_index];
  const uint64_t episode_seed = EpisodeSeed(index);
  Random rng(episode_seed);
  RouteMaker routes(layout, rng);
  const SocialForceModel model(config_.forces);
  const double robot_radius = CircumscribedRadius(0.6, 0.5);
  const double gap = config_.spawn_gap;
  const Quantiser quantise(config_.position_resolution);

  Scenario scenario;
  scenario.seed = episode_seed;
  scenario.name = std::string(EpisodeSetName(config_.set)) + "_" +
                  std::string(EpisodeSplitName(config_.split)) +
                  Format("_s%llu_%06llu_", config_.seed, index) +
                  std::string(LayoutName(layout.spec.type));
  scenario.duration = (config_.steps - 1) * kStepDt;
  scenario.profile = *ProfileByName("sim");
  scenario.layout = layout.spec;

  // Robots first, in swapping pairs; then entities clear of them and of each other.
  const int num_robots = rng.Int(config_.min_robots, config_.max_robots);
  std::vector<Body> bodies;
  std::vector<Route> robot_routes;
  std::vector<Eigen::Vector2d> goals;
  auto robot_ok = [&](const Route& r, const std::vector<Body>& placed,
                      const std::vector<Eigen::Vector2d>& taken) {
    if (!RouteFree(layout, r, robot_radius + 0.1, robot_radius + 0.1)) return false;
    if (!ClearOf(placed, r.start, robot_radius, gap)) return false;
    const Eigen::Vector2d& g = r.waypoints.back();
    if ((g - r.start).norm() < 3.0) return false;
    for (const Eigen::Vector2d& t : taken) {
      if ((t - g).norm() < 2.0 * robot_radius + gap) return false;
    }
    return true;
  };
  for (int pair = 0; static_cast<int>(robot_routes.size()) < num_robots; ++pair) {
    const bool want_two = num_robots - static_cast<int>(robot_routes.size()) >= 2;
    bool placed = false;
    for (int attempt = 0; attempt < kRobotAttempts && !placed; ++attempt) {
      auto [a, b] = routes.RobotPair(robot_radius, pair);
      quantise.Apply(a);
      quantise.Apply(b);
      if (!robot_ok(a, bodies, goals)) continue;
      if (!want_two) {
        robot_routes.push_back(a);
        bodies.push_back({a.start, robot_radius});
        goals.push_back(a.waypoints.back());
        placed = true;
        break;
      }
      std::vector<Body> with_a = bodies;
      with_a.push_back({a.start, robot_radius});
      std::vector<Eigen::Vector2d> goals_a = goals;
      goals_a.push_back(a.waypoints.back());
      if (!robot_ok(b, with_a, goals_a)) continue;
      robot_routes.push_back(a);
      robot_routes.push_back(b);
      bodies = with_a;
      bodies.push_back({b.start, robot_radius});
      goals = goals_a;
      goals.push_back(b.waypoints.back());
      placed = true;
    }
    for (int attempt = 0; attempt < 20 * kRobotAttempts && !placed; ++attempt) {
      Route r = routes.RobotFallback(robot_radius);
      quantise.Apply(r);
      if (!robot_ok(r, bodies, goals)) continue;
      robot_routes.push_back(r);
      bodies.push_back({r.start, robot_radius});
      goals.push_back(r.waypoints.back());
      placed = true;
    }
    if (!placed) {
      throw std::runtime_error(
          scenario.name + ": cannot place robot " + std::to_string(robot_routes.size()) + " of " +
          std::to_string(num_robots) + " in layout " + std::string(LayoutName(layout.spec.type)));
    }
  }

  const double mix_total = config_.role_mix[0] + config_.role_mix[1] + config_.role_mix[2];
  const int capacity = static_cast<int>(std::floor(config_.max_density * free_area_[layout_index]));
  const int num_entities = std::min(config_.entities, capacity);
  std::vector<Route> entity_routes;
  std::vector<Role> entity_roles;
  std::vector<double> entity_speeds;
  for (int e = 0; e < num_entities; ++e) {
    const double u = rng.Uniform() * mix_total;
    Role role = u < config_.role_mix[0]                         ? Role::kPha
                : u < config_.role_mix[0] + config_.role_mix[1] ? Role::kHnaa
                                                                : Role::kSsaa;
    role = FittingRole(role, layout);
    const double radius = RoleRadius(role);
    // Desired speeds spread +-20 % (one sigma) around the role's nominal speed, as the
    // Gaussian speed distribution of Helbing and Molnar (1995) for pedestrians.
    const double nominal = TraitsOf(role).nominal_speed;
    const double speed =
        std::clamp(nominal * (1.0 + 0.2 * rng.Normal()), 0.5 * nominal, 1.5 * nominal);
    for (int attempt = 0; attempt < kEntityAttempts; ++attempt) {
      Route r = routes.Entity(role, radius);
      quantise.Apply(r);
      if (!RouteFree(layout, r, radius + 0.05, radius)) continue;
      if (!ClearOf(bodies, r.start, radius, config_.entity_gap, robot_routes.size(), gap)) {
        continue;
      }
      entity_routes.push_back(r);
      entity_roles.push_back(role);
      entity_speeds.push_back(speed);
      bodies.push_back({r.start, radius});
      break;
    }
  }

  // Behaviours as the scenario stores them (the followers point into these).
  std::vector<SocialForceBehaviour> entity_behaviour(entity_routes.size());
  std::vector<SocialForceBehaviour> robot_behaviour(robot_routes.size());
  for (size_t e = 0; e < entity_routes.size(); ++e) {
    SocialForceBehaviour& b = entity_behaviour[e];
    b.start = entity_routes[e].start;
    b.waypoints = entity_routes[e].waypoints;
    b.desired_speed = entity_speeds[e];
    b.loop = entity_routes[e].loop;
  }
  std::vector<double> robot_speed(robot_routes.size());
  for (size_t r = 0; r < robot_routes.size(); ++r) {
    robot_behaviour[r].start = robot_routes[r].start;
    robot_behaviour[r].waypoints = robot_routes[r].waypoints;
    robot_speed[r] = rng.Uniform(config_.robot_speed_min, config_.robot_speed_max);
  }

  // Agents: robots first (moved by the expert), then entities (moved by the social force).
  const size_t nr = robot_routes.size();
  std::vector<SocialForceAgent> agents;
  std::vector<WaypointFollower> followers;
  std::vector<UnicycleState> robot_state(nr);
  std::vector<double> initial_yaw(nr, 0.0);
  UnicycleExpertParams expert = config_.expert;
  expert.period = kStepDt;
  for (size_t r = 0; r < nr; ++r) {
    SocialForceAgent a;
    a.position = robot_routes[r].start;
    a.radius = robot_radius;
    a.role = Role::kRobot;
    a.reactive = false;
    a.desired_speed = robot_speed[r];
    agents.push_back(a);
    followers.emplace_back(robot_behaviour[r],
                           WaypointSwitchRadius(config_.forces, Role::kRobot, robot_speed[r]));
    const Eigen::Vector2d heading = robot_routes[r].waypoints.front() - robot_routes[r].start;
    robot_state[r].position = robot_routes[r].start;
    robot_state[r].yaw =
        std::remainder(std::atan2(heading.y(), heading.x()) + rng.Uniform(-0.2, 0.2), 2.0 * kPi);
    initial_yaw[r] = robot_state[r].yaw;
  }
  for (size_t e = 0; e < entity_routes.size(); ++e) {
    SocialForceAgent a;
    a.position = entity_routes[e].start;
    a.radius = RoleRadius(entity_roles[e]);
    a.role = entity_roles[e];
    a.desired_speed = entity_speeds[e];
    agents.push_back(a);
    followers.emplace_back(entity_behaviour[e],
                           WaypointSwitchRadius(config_.forces, entity_roles[e], entity_speeds[e]));
  }

  const int steps = config_.steps;
  std::vector<std::vector<Eigen::Vector2d>> track(agents.size());
  for (auto& t : track) t.reserve(steps);
  auto record = [&] {
    for (size_t i = 0; i < agents.size(); ++i) track[i].push_back(quantise(agents[i].position));
  };
  record();

  const int substeps = static_cast<int>(std::lround(kStepDt / config_.sim_dt));
  const double tau_robot = config_.forces.role[RoleId(Role::kRobot)].relaxation_time;
  const double c_bias = std::cos(config_.pass_right_bias);
  const double s_bias = std::sin(config_.pass_right_bias);
  std::vector<Eigen::Vector2d> scratch;
  std::vector<UnicycleCommand> command(nr);
  // Robots react at every fine step like the entities, but through an intent: the social-force
  // velocity of a robot-parameter agent at the robot's (actual) position, integrated at sim_dt
  // (the relaxation filters the crowd's forces). Every recording step the unicycle projection
  // turns the intent into the (v, omega) command held until the next one.
  std::vector<Eigen::Vector2d> intent(nr, Eigen::Vector2d::Zero());
  for (size_t r = 0; r < nr; ++r) {
    agents[r].reactive = true;
    followers[r].Update(0.0, robot_speed[r], agents[r]);
    intent[r] = DesiredVelocity(agents[r], config_.forces);  // a robot at rest wants to go
  }
  const double dt = config_.sim_dt;
  for (int k = 0; k + 1 < steps; ++k) {
    const double t_k = k * kStepDt;
    for (size_t r = 0; r < nr; ++r) {
      command[r] =
          ProjectToUnicycle(robot_state[r], intent[r], robot_routes[r].waypoints.back(), expert);
    }
    for (int s = 0; s < substeps; ++s) {
      const double t = t_k + s * dt;
      for (size_t i = 0; i < agents.size(); ++i) {
        followers[i].Update(t, i < nr ? robot_speed[i] : entity_speeds[i - nr], agents[i]);
      }
      model.Accelerations(agents, layout.obstacles, scratch);
      for (size_t r = 0; r < nr; ++r) {
        // The interaction part of the force (the model's drive term uses the actual velocity),
        // rotated for passing on the right, drives the intent with its own relaxation.
        const Eigen::Vector2d desired = DesiredVelocity(agents[r], config_.forces);
        const Eigen::Vector2d f = scratch[r] - (desired - agents[r].velocity) / tau_robot;
        const Eigen::Vector2d rotated(c_bias * f.x() - s_bias * f.y(),
                                      s_bias * f.x() + c_bias * f.y());
        intent[r] += dt * ((desired - intent[r]) / tau_robot + rotated);
        const double speed = intent[r].norm();
        if (speed > robot_speed[r]) intent[r] *= robot_speed[r] / speed;
      }
      // Entities: the model's semi-implicit Euler step with its speed caps.
      for (size_t e = nr; e < agents.size(); ++e) {
        SocialForceAgent& a = agents[e];
        a.velocity += dt * scratch[e];
        const double cap = model.SpeedCap(a);
        const double speed = a.velocity.norm();
        if (speed > cap) a.velocity *= cap / speed;
        a.position += dt * a.velocity;
      }
      for (size_t r = 0; r < nr; ++r) {
        const UnicycleState now = AdvanceUnicycle(robot_state[r], command[r], (s + 1) * dt);
        agents[r].position = now.position;
        agents[r].velocity = now.Velocity();
      }
    }
    for (size_t r = 0; r < nr; ++r) {
      robot_state[r] = AdvanceUnicycle(robot_state[r], command[r], kStepDt);
      agents[r].position = robot_state[r].position;
      agents[r].velocity = robot_state[r].Velocity();
    }
    record();
  }

  for (size_t r = 0; r < nr; ++r) {
    RobotSpec spec;
    spec.name = "robot" + std::to_string(r);
    spec.start = robot_routes[r].start;
    spec.yaw = initial_yaw[r];
    spec.goal = robot_routes[r].waypoints.back();
    TimedTrajectory expert_track;
    expert_track.t0 = 0.0;
    expert_track.dt = kStepDt;
    expert_track.points = track[r];
    spec.expert = expert_track;
    scenario.robots.push_back(spec);
  }
  for (size_t e = 0; e < entity_routes.size(); ++e) {
    EntitySpec spec;
    spec.role = entity_roles[e];
    spec.name = "e" + std::to_string(e) + "_" + std::string(TraitsOf(spec.role).name);
    spec.geometry = Eigen::Vector2d(TraitsOf(spec.role).length, TraitsOf(spec.role).width);
    TimedTrajectory recorded;
    recorded.t0 = 0.0;
    recorded.dt = kStepDt;
    recorded.points = track[nr + e];
    spec.trajectory = recorded;
    spec.behaviour = entity_behaviour[e];
    scenario.entities.push_back(spec);
  }
  return scenario;
}

}  // namespace sage
