#include "world/route.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

#include "world/plan_timing.h"

namespace sage {
namespace {

bool InSight(const Layout& layout, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
             double clearance, double resolution) {
  const double length = (b - a).norm();
  const int samples = std::max(1, static_cast<int>(std::ceil(length / (0.5 * resolution))));
  for (int i = 0; i <= samples; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / samples);
    if (layout.Clearance(p) < clearance) return false;
  }
  return true;
}

// A* from the start cell to the goal cell over free cells; the cell sequence, empty if none.
std::vector<int> SearchGrid(const RouteGrid& grid, const std::vector<char>& free, int start,
                            int goal) {
  const int n = grid.size();
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<char> closed(n, 0);
  using Entry = std::tuple<double, int>;  // (f, cell): ties go to the lower cell index
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const Eigen::Vector2d target = grid.Center(goal);
  cost[start] = 0.0;
  open.emplace((grid.Center(start) - target).norm(), start);
  while (!open.empty()) {
    const int cell = std::get<1>(open.top());
    open.pop();
    if (closed[cell]) continue;
    closed[cell] = 1;
    if (cell == goal) break;
    const int x = cell % grid.nx(), y = cell / grid.nx();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= grid.nx() || ny >= grid.ny()) continue;
        const int next = ny * grid.nx() + nx;
        if (!free[next] || closed[next]) continue;
        // No corner cutting: a diagonal step needs both of its side cells free.
        if (dx != 0 && dy != 0 && (!free[y * grid.nx() + nx] || !free[ny * grid.nx() + x])) {
          continue;
        }
        const double step = grid.resolution() * ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
        const double c = cost[cell] + step;
        if (c < cost[next]) {
          cost[next] = c;
          parent[next] = cell;
          open.emplace(c + (grid.Center(next) - target).norm(), next);
        }
      }
    }
  }
  if (!closed[goal]) return {};
  std::vector<int> cells;
  for (int c = goal; c != -1; c = parent[c]) cells.push_back(c);
  std::reverse(cells.begin(), cells.end());
  return cells;
}

}  // namespace

RouteGrid::RouteGrid(const Layout& layout, double resolution)
    : origin_(layout.min_corner), resolution_(resolution) {
  const Eigen::Vector2d extent = layout.max_corner - layout.min_corner;
  nx_ = std::max(1, static_cast<int>(std::ceil(extent.x() / resolution)));
  ny_ = std::max(1, static_cast<int>(std::ceil(extent.y() / resolution)));
  clearance_.resize(static_cast<size_t>(nx_) * ny_);
  for (int c = 0; c < size(); ++c) clearance_[c] = layout.Clearance(Center(c));
}

Eigen::Vector2d RouteGrid::Center(int cell) const {
  return origin_ + resolution_ * Eigen::Vector2d(cell % nx_ + 0.5, cell / nx_ + 0.5);
}

int RouteGrid::CellOf(const Eigen::Vector2d& p) const {
  const int ix = std::clamp(static_cast<int>((p.x() - origin_.x()) / resolution_), 0, nx_ - 1);
  const int iy = std::clamp(static_cast<int>((p.y() - origin_.y()) / resolution_), 0, ny_ - 1);
  return iy * nx_ + ix;
}

bool SegmentClear(const Layout& layout, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                  double clearance, double resolution) {
  return InSight(layout, a, b, clearance, resolution);
}

double Route::Length() const {
  double length = 0.0;
  for (size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

std::optional<Route> PlanRoute(const Layout& layout, const Eigen::Vector2d& start,
                               const Eigen::Vector2d& goal, const RoutePlannerOptions& options) {
  return PlanRoute(layout, start, goal, options, nullptr);
}

std::optional<Route> PlanRoute(const Layout& layout, const Eigen::Vector2d& start,
                               const Eigen::Vector2d& goal, const RoutePlannerOptions& options,
                               const RouteGrid* cached) {
  if (!start.allFinite() || !goal.allFinite()) return std::nullopt;
  // The ends may sit closer to a wall than the clearance; segments touching them need only
  // keep what the end itself has.
  const auto sight = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double need =
        std::min({options.clearance, layout.Clearance(a), layout.Clearance(b)}) - 1e-9;
    return need >= 0.0 && InSight(layout, a, b, need, options.resolution);
  };
  if (sight(start, goal)) return Route{{start, goal}};

  std::optional<RouteGrid> own;
  if (cached == nullptr || cached->resolution() != options.resolution) {
    own.emplace(layout, options.resolution);
  }
  const RouteGrid& grid = own ? *own : *cached;
  std::vector<char> free(grid.size());
  for (int c = 0; c < grid.size(); ++c) free[c] = grid.clearance(c) >= options.clearance;
  const int start_cell = grid.CellOf(start), goal_cell = grid.CellOf(goal);
  free[start_cell] = free[goal_cell] = 1;
  const std::vector<int> cells = SearchGrid(grid, free, start_cell, goal_cell);
  if (cells.empty()) return std::nullopt;

  std::vector<Eigen::Vector2d> path = {start};
  for (size_t i = 1; i + 1 < cells.size(); ++i) path.push_back(grid.Center(cells[i]));
  path.push_back(goal);
  // Keep a waypoint only where the line of sight from the last kept one breaks.
  Route route;
  route.points.push_back(path.front());
  size_t anchor = 0;
  while (anchor + 1 < path.size()) {
    size_t next = anchor + 1;
    while (next + 1 < path.size() && sight(path[anchor], path[next + 1])) ++next;
    route.points.push_back(path[next]);
    anchor = next;
  }
  return route;
}

double LocalGoalLookahead(double cruise_speed) { return cruise_speed * kPlanHorizon; }

namespace {

// The point `distance` metres along the route from arc position (segment, along).
Eigen::Vector2d Advance(const Route& route, size_t segment, double along, double distance) {
  double remaining = distance;
  for (size_t i = segment; i + 1 < route.points.size(); ++i) {
    const Eigen::Vector2d a = route.points[i], b = route.points[i + 1];
    const double length = (b - a).norm();
    const double from = i == segment ? along : 0.0;
    if (from + remaining <= length && length > 0.0) {
      return a + (b - a) * ((from + remaining) / length);
    }
    remaining -= length - from;
  }
  return route.points.back();
}

}  // namespace

Eigen::Vector2d LocalGoal(const Route& route, const Eigen::Vector2d& position, double lookahead,
                          const Layout* layout, double clearance) {
  if (route.points.empty()) return position;
  if (route.points.size() == 1) return route.points.front();
  // The nearest point of the polyline (the first segment wins ties).
  size_t segment = 0;
  double along = 0.0, best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < route.points.size(); ++i) {
    const Eigen::Vector2d a = route.points[i], d = route.points[i + 1] - a;
    const double length2 = d.squaredNorm();
    const double s = length2 > 0.0 ? std::clamp((position - a).dot(d) / length2, 0.0, 1.0) : 0.0;
    const double distance = (a + s * d - position).norm();
    if (distance < best) {
      best = distance;
      segment = i;
      along = s * std::sqrt(length2);
    }
  }
  const Eigen::Vector2d ahead = Advance(route, segment, along, lookahead);
  if (layout == nullptr) return ahead;
  const double need = std::min(clearance, layout->Clearance(position)) - 1e-9;
  if (need < 0.0) return ahead;  // a robot inside a wall: nothing is in sight
  const double step = 0.1;       // m between the candidates tried, farthest first
  for (double d = lookahead; d > 0.0; d -= step) {
    const Eigen::Vector2d candidate = Advance(route, segment, along, d);
    if (InSight(*layout, position, candidate, need, step)) return candidate;
  }
  return Advance(route, segment, along, 0.0);
}

}  // namespace sage
