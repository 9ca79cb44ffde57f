// The nine scene layouts (open, crossing, corridor, bottleneck, intersection, doorway, hallway,
// roundabout, open-crowd) as static obstacles in the plane, with a free-space query.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sage {

enum class LayoutType {
  kOpen,
  kCrossing,
  kCorridor,
  kBottleneck,
  kIntersection,
  kDoorway,
  kHallway,
  kRoundabout,
  kOpenCrowd,
};

std::string_view LayoutName(LayoutType type);  // "open", ..., "open-crowd"
std::optional<LayoutType> ParseLayout(std::string_view name);
const std::vector<LayoutType>& AllLayouts();

// A static obstacle: an oriented box (walls) or an upright cylinder (the roundabout island).
struct Obstacle {
  enum class Shape { kBox, kCylinder };
  Shape shape = Shape::kBox;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d half_extents = Eigen::Vector2d::Zero();  // box only
  double yaw = 0.0;                                        // box only
  double radius = 0.0;                                     // cylinder only
  double height = 1.0;                                     // for rendering and contacts
};

// Signed distance from p to the obstacle boundary (negative inside).
double SignedDistance(const Obstacle& obstacle, const Eigen::Vector2d& p);

// Smallest signed distance from p to any of the obstacles (+infinity when there are none).
double Clearance(const std::vector<Obstacle>& obstacles, const Eigen::Vector2d& p);

// The free width across p along the unit direction `across`: the distance from the first
// obstacle hit along -across to the first along +across, each ray capped at `cap` (so the result
// is at most 2 cap). 0 when p lies inside an obstacle. Tells a passage from open floor.
double FreeWidthAcross(const std::vector<Obstacle>& obstacles, const Eigen::Vector2d& p,
                       const Eigen::Vector2d& across, double cap);

// The narrowest free chord through p: the smallest FreeWidthAcross over 12 directions 15 degrees
// apart (the axes among them), so a door or gap reads as its width from any point in it, whatever
// the direction from which it is approached. 0 inside an obstacle; at most 2 cap.
double PassageWidth(const std::vector<Obstacle>& obstacles, const Eigen::Vector2d& p, double cap);

// Parameters of a layout; zero means "the default of this layout type".
struct LayoutSpec {
  LayoutType type = LayoutType::kOpen;
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  // arena extent along x and y (m)
  double passage_width = 0.0;                      // corridor/hallway width, gap, door, lanes
  double island_radius = 0.0;                      // roundabout only
};

// The realised layout: every wall (the arena boundary included) and the arena bounds.
struct Layout {
  LayoutSpec spec;  // with defaults filled in
  std::vector<Obstacle> obstacles;
  Eigen::Vector2d min_corner, max_corner;  // axis-aligned bounds of the walkable arena

  // True when a disc of the given radius at p lies inside the arena and clear of every obstacle.
  bool IsFree(const Eigen::Vector2d& p, double radius) const;
  // Smallest signed distance from p to any obstacle (arena walls included).
  double Clearance(const Eigen::Vector2d& p) const;
};

Layout MakeLayout(const LayoutSpec& spec);

}  // namespace sage
