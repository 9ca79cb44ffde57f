// A robot's global route over its layout: waypoints from start to goal around the static
// obstacles, and the local goal a planner steers for at each planning instant.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "world/layout.h"

namespace sage {

// The polyline start, waypoints..., goal.
struct Route {
  std::vector<Eigen::Vector2d> points;
  double Length() const;
};

struct RoutePlannerOptions {
  // Every point of the route keeps at least this clearance from every obstacle, the arena walls
  // included: the robot's circumscribed radius plus a margin.
  double clearance = 0.49;
  double resolution = 0.1;  // m, the A* grid
};

// PlanRoute's grid over a layout at one resolution with every cell centre's clearance, computed
// once: the entities re-plan detours on one layout every 0.5 s, and the clearance of the whole
// arena is most of a plan's cost.
class RouteGrid {
 public:
  RouteGrid(const Layout& layout, double resolution);
  int size() const { return nx_ * ny_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double resolution() const { return resolution_; }
  Eigen::Vector2d Center(int cell) const;
  int CellOf(const Eigen::Vector2d& p) const;  // clamped into the grid
  double clearance(int cell) const { return clearance_[cell]; }

 private:
  Eigen::Vector2d origin_;
  double resolution_;
  int nx_ = 1, ny_ = 1;
  std::vector<double> clearance_;
};

// The shortest route on an 8-connected grid (A*, deterministic ties), shortened by keeping only
// the waypoints that break the line of sight; a straight line when the goal is in sight. The
// start and goal themselves may be closer to a wall than `clearance` (a robot parked by a
// wall). Nullopt when no route exists (the goal is walled off or every passage is too narrow).
std::optional<Route> PlanRoute(const Layout& layout, const Eigen::Vector2d& start,
                               const Eigen::Vector2d& goal, const RoutePlannerOptions& options);
// The same route, on `grid` (built from `layout`) where its resolution is options.resolution.
std::optional<Route> PlanRoute(const Layout& layout, const Eigen::Vector2d& start,
                               const Eigen::Vector2d& goal, const RoutePlannerOptions& options,
                               const RouteGrid* grid);

// True when every point of segment a-b keeps `clearance` from every obstacle (sampled every
// resolution / 2 along it).
bool SegmentClear(const Layout& layout, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                  double clearance, double resolution = 0.1);

// The lookahead of LocalGoal: what a robot at its cruise speed covers in the plan horizon.
double LocalGoalLookahead(double cruise_speed);

// The point `lookahead` metres along the route ahead of the route point nearest to `position`,
// or the goal when less route than that remains. With a layout, the farthest such point that
// is also in sight of `position` with `clearance` (less where the robot itself has less): a
// robot pushed off its route steers back to it instead of into a wall. Every planner (and the
// training windows) take their local goal from this one function.
Eigen::Vector2d LocalGoal(const Route& route, const Eigen::Vector2d& position, double lookahead,
                          const Layout* layout = nullptr, double clearance = 0.0);

}  // namespace sage
