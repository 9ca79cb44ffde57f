#include "world/layout.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/number_format.h"

namespace sage {
namespace {

// Every wall is a box of this thickness and height (the roundabout island shares the height).
constexpr double kWallThickness = 0.2;
constexpr double kWallHeight = 1.0;
// A dividing wall keeps at least this much solid wall on each side of its gap or door.
constexpr double kMinWallPiece = 0.2;

struct LayoutDefaults {
  LayoutType type;
  std::string_view name;
  double size_x, size_y;  // walkable arena (m)
  double passage_width;   // 0 where the layout has no passage
  double island_radius;   // 0 except the roundabout
};

// The default dimensions; world/SCENARIO.md lists them for users.
constexpr std::array<LayoutDefaults, 9> kDefaults = {{
    {LayoutType::kOpen, "open", 20.0, 20.0, 0.0, 0.0},
    {LayoutType::kCrossing, "crossing", 20.0, 20.0, 0.0, 0.0},
    {LayoutType::kCorridor, "corridor", 24.0, 4.0, 4.0, 0.0},
    {LayoutType::kBottleneck, "bottleneck", 20.0, 12.0, 1.6, 0.0},
    {LayoutType::kIntersection, "intersection", 20.0, 20.0, 4.0, 0.0},
    {LayoutType::kDoorway, "doorway", 20.0, 10.0, 1.2, 0.0},
    {LayoutType::kHallway, "hallway", 20.0, 3.0, 3.0, 0.0},
    {LayoutType::kRoundabout, "roundabout", 20.0, 20.0, 0.0, 3.0},
    {LayoutType::kOpenCrowd, "open-crowd", 24.0, 24.0, 0.0, 0.0},
}};

const LayoutDefaults& DefaultsOf(LayoutType type) {
  for (const LayoutDefaults& d : kDefaults) {
    if (d.type == type) return d;
  }
  throw std::invalid_argument("type: unknown layout type");
}

[[noreturn]] void Invalid(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field + ": " + what);
}

Obstacle Box(double cx, double cy, double half_x, double half_y) {
  Obstacle box;
  box.shape = Obstacle::Shape::kBox;
  box.center = Eigen::Vector2d(cx, cy);
  box.half_extents = Eigen::Vector2d(half_x, half_y);
  box.height = kWallHeight;
  return box;
}

// Four walls whose inner faces lie on the arena boundary; the horizontal ones run over the
// corners so that the enclosure has no gaps.
void AddBoundary(const Eigen::Vector2d& size, std::vector<Obstacle>& out) {
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y(), t = 0.5 * kWallThickness;
  out.push_back(Box(0.0, -hy - t, hx + kWallThickness, t));  // south
  out.push_back(Box(0.0, hy + t, hx + kWallThickness, t));   // north
  out.push_back(Box(-hx - t, 0.0, t, hy));                   // west
  out.push_back(Box(hx + t, 0.0, t, hy));                    // east
}

// A wall along y at x = 0 across the whole arena, with an opening of `gap` centred on y = 0.
void AddDividerWithGap(const Eigen::Vector2d& size, double gap, std::vector<Obstacle>& out) {
  const double hy = 0.5 * size.y();
  const double piece = 0.5 * (hy - 0.5 * gap);  // half length of each solid piece
  const double t = 0.5 * kWallThickness;
  out.push_back(Box(0.0, -0.5 * gap - piece, t, piece));
  out.push_back(Box(0.0, 0.5 * gap + piece, t, piece));
}

// Solid blocks filling the four corners, leaving two perpendicular roads of width w.
void AddCornerBlocks(const Eigen::Vector2d& size, double w, std::vector<Obstacle>& out) {
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y();
  const double bx = 0.5 * (hx - 0.5 * w), by = 0.5 * (hy - 0.5 * w);  // block half extents
  const double cx = 0.5 * w + bx, cy = 0.5 * w + by;
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) out.push_back(Box(sx * cx, sy * cy, bx, by));
  }
}

// Fills zeros with defaults and rejects geometry that cannot be built.
LayoutSpec Resolve(const LayoutSpec& in) {
  const LayoutDefaults& d = DefaultsOf(in.type);
  const std::string name(d.name);
  if (!in.size.allFinite() || in.size.x() < 0.0 || in.size.y() < 0.0) {
    Invalid("size", "must be two non-negative numbers");
  }
  if (!std::isfinite(in.passage_width) || in.passage_width < 0.0) {
    Invalid("passage_width", "must be a non-negative number");
  }
  if (!std::isfinite(in.island_radius) || in.island_radius < 0.0) {
    Invalid("island_radius", "must be a non-negative number");
  }
  if (in.passage_width > 0.0 && d.passage_width == 0.0) {
    Invalid("passage_width", "layout '" + name + "' has no passage");
  }
  if (in.island_radius > 0.0 && d.island_radius == 0.0) {
    Invalid("island_radius", "layout '" + name + "' has no island");
  }
  LayoutSpec out = in;
  out.size.x() = in.size.x() > 0.0 ? in.size.x() : d.size_x;
  out.size.y() = in.size.y() > 0.0 ? in.size.y() : d.size_y;
  out.passage_width = in.passage_width > 0.0 ? in.passage_width : d.passage_width;
  out.island_radius = in.island_radius > 0.0 ? in.island_radius : d.island_radius;

  const bool is_tube = in.type == LayoutType::kCorridor || in.type == LayoutType::kHallway;
  if (is_tube) {
    // The corridor is its own arena: its width is the arena's y extent.
    if (in.passage_width > 0.0 && in.size.y() > 0.0 && in.passage_width != in.size.y()) {
      Invalid("passage_width", FormatNumber(in.passage_width) + " m disagrees with size[1] = " +
                                   FormatNumber(in.size.y()) + " m (the " + name + "'s width)");
    }
    if (in.passage_width > 0.0) out.size.y() = in.passage_width;
    if (in.size.y() > 0.0) out.passage_width = in.size.y();
  }
  if (out.size.x() < 1.0 || out.size.y() < 1.0) Invalid("size", "each side must be at least 1 m");

  switch (in.type) {
    case LayoutType::kBottleneck:
    case LayoutType::kDoorway:
      if (out.passage_width > out.size.y() - 2.0 * kMinWallPiece) {
        Invalid("passage_width", FormatNumber(out.passage_width) + " m leaves no wall in a " +
                                     FormatNumber(out.size.y()) + " m wide arena");
      }
      break;
    case LayoutType::kIntersection:
      if (out.passage_width >= std::min(out.size.x(), out.size.y()) - 2.0 * kMinWallPiece) {
        Invalid("passage_width",
                FormatNumber(out.passage_width) + " m roads leave no corner blocks");
      }
      break;
    case LayoutType::kRoundabout:
      if (out.island_radius > 0.5 * std::min(out.size.x(), out.size.y()) - 1.0) {
        Invalid("island_radius", FormatNumber(out.island_radius) +
                                     " m leaves less than 1 m of road around the island");
      }
      break;
    default:
      break;
  }
  return out;
}

}  // namespace

std::string_view LayoutName(LayoutType type) { return DefaultsOf(type).name; }

std::optional<LayoutType> ParseLayout(std::string_view name) {
  for (const LayoutDefaults& d : kDefaults) {
    if (d.name == name) return d.type;
  }
  return std::nullopt;
}

const std::vector<LayoutType>& AllLayouts() {
  static const std::vector<LayoutType> kAll = [] {
    std::vector<LayoutType> all;
    for (const LayoutDefaults& d : kDefaults) all.push_back(d.type);
    return all;
  }();
  return kAll;
}

double SignedDistance(const Obstacle& obstacle, const Eigen::Vector2d& p) {
  if (obstacle.shape == Obstacle::Shape::kCylinder) {
    return (p - obstacle.center).norm() - obstacle.radius;
  }
  // Box: express p in the box frame, then the usual rectangle distance. Most boxes are axis
  // aligned, where the rotation is the identity (and its sine and cosine the cost of the call).
  const Eigen::Vector2d local = obstacle.yaw == 0.0
                                    ? Eigen::Vector2d(p - obstacle.center)
                                    : Eigen::Rotation2Dd(-obstacle.yaw) * (p - obstacle.center);
  const Eigen::Vector2d excess = local.cwiseAbs() - obstacle.half_extents;
  const double outside = excess.cwiseMax(0.0).norm();
  const double inside = std::min(excess.maxCoeff(), 0.0);
  return outside + inside;
}

bool Layout::IsFree(const Eigen::Vector2d& p, double radius) const {
  if (!p.allFinite()) return false;
  if (p.x() - radius < min_corner.x() || p.x() + radius > max_corner.x() ||
      p.y() - radius < min_corner.y() || p.y() + radius > max_corner.y()) {
    return false;
  }
  return Clearance(p) >= radius;
}

double Layout::Clearance(const Eigen::Vector2d& p) const { return sage::Clearance(obstacles, p); }

double Clearance(const std::vector<Obstacle>& obstacles, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Obstacle& o : obstacles) best = std::min(best, SignedDistance(o, p));
  return best;
}

double FreeWidthAcross(const std::vector<Obstacle>& obstacles, const Eigen::Vector2d& p,
                       const Eigen::Vector2d& across, double cap) {
  if (Clearance(obstacles, p) <= 0.0) return 0.0;
  // Sphere tracing: the clearance is a safe step, so each ray stops within 1 mm of the first
  // surface it meets; the iteration cap bounds grazing rays that creep along a wall.
  const auto ray = [&](const Eigen::Vector2d& direction) {
    double t = 0.0;
    for (int i = 0; i < 256 && t < cap; ++i) {
      const double d = Clearance(obstacles, p + t * direction);
      if (d < 1e-3) break;
      t += d;
    }
    return std::min(t, cap);
  };
  return ray(across) + ray(-across);
}

double PassageWidth(const std::vector<Obstacle>& obstacles, const Eigen::Vector2d& p, double cap) {
  double narrowest = 2.0 * cap;
  for (int k = 0; k < 12 && narrowest > 0.0; ++k) {
    const double angle = k * M_PI / 12.0;
    narrowest =
        std::min(narrowest, FreeWidthAcross(obstacles, p, {std::cos(angle), std::sin(angle)}, cap));
  }
  return narrowest;
}

Layout MakeLayout(const LayoutSpec& spec) {
  Layout layout;
  layout.spec = Resolve(spec);
  const Eigen::Vector2d& size = layout.spec.size;
  layout.min_corner = -0.5 * size;
  layout.max_corner = 0.5 * size;
  AddBoundary(size, layout.obstacles);
  switch (spec.type) {
    case LayoutType::kOpen:
    case LayoutType::kCrossing:
    case LayoutType::kCorridor:
    case LayoutType::kHallway:
    case LayoutType::kOpenCrowd:
      break;  // the boundary is the whole layout
    case LayoutType::kBottleneck:
    case LayoutType::kDoorway:
      AddDividerWithGap(size, layout.spec.passage_width, layout.obstacles);
      break;
    case LayoutType::kIntersection:
      AddCornerBlocks(size, layout.spec.passage_width, layout.obstacles);
      break;
    case LayoutType::kRoundabout: {
      Obstacle island;
      island.shape = Obstacle::Shape::kCylinder;
      island.radius = layout.spec.island_radius;
      island.height = kWallHeight;
      layout.obstacles.push_back(island);
      break;
    }
  }
  return layout;
}

}  // namespace sage
