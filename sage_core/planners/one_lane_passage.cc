#include "sage_core/planners/one_lane_passage.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "common/number_format.h"
#include "world/layout.h"

namespace sage {
namespace {

constexpr double kSampleStep = 0.1;  // m between the points read along a course
constexpr double kMaxBackOut = 3.0;  // m searched behind a robot inside a passage for its mouth
constexpr double kOpposite = -0.3;   // courses this far apart (cosine) come the other way
constexpr double kShortestCourse = 0.05;  // m: a robot at its local goal has no course

// The stretch of a robot's course that lies in a one-lane passage.
struct PassageOnCourse {
  double entry = 0.0;  // m along the course to the first one-lane point (0: inside already)
  double exit = 0.0;   // m along the course to the first point past it
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::Zero();  // unit, along the course

  Eigen::Vector2d At(double s) const { return from + s * direction; }
};

bool OneLane(const std::vector<Obstacle>& obstacles, const Eigen::Vector2d& p, double width) {
  const double w = PassageWidth(obstacles, p, width);
  return w > 0.0 && w < width;  // 0: inside a wall, where the course does not go
}

std::optional<PassageOnCourse> FindPassage(const std::vector<Obstacle>& obstacles,
                                           const RobotObservation& robot, double width) {
  const Eigen::Vector2d to = robot.LocalOrFinalGoal();
  const double length = (to - robot.position).norm();
  if (length < kShortestCourse) return std::nullopt;
  PassageOnCourse passage;
  passage.from = robot.position;
  passage.direction = (to - robot.position) / length;
  const int samples = static_cast<int>(std::ceil(length / kSampleStep));
  bool found = false;
  for (int i = 0; i <= samples; ++i) {
    const double s = std::min(i * kSampleStep, length);
    const bool narrow = OneLane(obstacles, passage.At(s), width);
    if (narrow && !found) {
      found = true;
      passage.entry = s;
    } else if (!narrow && found) {
      passage.exit = s;
      return passage;
    }
  }
  if (!found) return std::nullopt;
  passage.exit = length;
  return passage;
}

double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double Cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

double SegmentDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const double d1 = Cross(b - a, c - a), d2 = Cross(b - a, d - a);
  const double d3 = Cross(d - c, a - c), d4 = Cross(d - c, b - c);
  if (((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) &&
      ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))) {
    return 0.0;  // they cross
  }
  return std::min({PointSegmentDistance(a, c, d), PointSegmentDistance(b, c, d),
                   PointSegmentDistance(c, a, b), PointSegmentDistance(d, a, b)});
}

// Where a robot gives way before `passage`: hold_back short of its mouth (behind the robot when it
// is inside) and hold_aside to the right, keeping the clearance from the walls; less aside, then
// none, then its own position where the walls leave no such room.
Eigen::Vector2d GiveWayPoint(const std::vector<Obstacle>& obstacles, const PassageOnCourse& passage,
                             const OneLanePassageRule& rule) {
  double back = rule.hold_back - passage.entry;  // m behind the robot's position, when positive
  if (passage.entry <= 0.0) {
    double inside = 0.0;  // how far the passage reaches behind the robot
    while (inside < kMaxBackOut &&
           OneLane(obstacles, passage.At(-(inside + kSampleStep)), rule.width)) {
      inside += kSampleStep;
    }
    back = inside + rule.hold_back;
  }
  const Eigen::Vector2d mouth_back = passage.At(-back);
  const Eigen::Vector2d right(passage.direction.y(), -passage.direction.x());
  for (const double aside : {rule.hold_aside, 0.5 * rule.hold_aside, 0.0}) {
    const Eigen::Vector2d point = mouth_back + aside * right;
    if (Clearance(obstacles, point) >= rule.clearance) return point;
  }
  return passage.from;
}

}  // namespace

void OneLanePassageRule::Validate(const char* prefix) const {
  const std::string p(prefix);
  for (const auto& [value, field, hi] :
       {std::tuple{width, "passage_width", 10.0}, std::tuple{hold_back, "passage_hold_back", 10.0},
        std::tuple{hold_aside, "passage_hold_aside", 5.0},
        std::tuple{same_passage, "passage_same_passage", 5.0},
        std::tuple{clearance, "passage_clearance", 5.0}}) {
    if (!std::isfinite(value) || value < 0.0 || value > hi) {
      throw std::invalid_argument(p + field + ": must be in [0, " + FormatNumber(hi) + "] m");
    }
  }
}

std::vector<std::optional<Eigen::Vector2d>> PassageGiveWayPoints(const Observation& observation,
                                                                 const OneLanePassageRule& rule) {
  const size_t n = observation.robots.size();
  std::vector<std::optional<Eigen::Vector2d>> give_way(n);
  if (rule.width <= 0.0 || n < 2) return give_way;
  std::vector<std::optional<PassageOnCourse>> passages(n);
  for (size_t r = 0; r < n; ++r) {
    passages[r] = FindPassage(observation.obstacles, observation.robots[r], rule.width);
  }
  // The right of way: inside first, then nearer the mouth, then the lower index.
  const auto precedes = [&](size_t q, size_t r) {
    return std::pair(passages[q]->entry, q) < std::pair(passages[r]->entry, r);
  };
  for (size_t r = 0; r < n; ++r) {
    if (!passages[r]) continue;
    const PassageOnCourse& mine = *passages[r];
    for (size_t q = 0; q < n; ++q) {
      if (q == r || !passages[q] || !precedes(q, r)) continue;
      const PassageOnCourse& theirs = *passages[q];
      if (mine.direction.dot(theirs.direction) > kOpposite) continue;
      if (SegmentDistance(mine.At(mine.entry), mine.At(mine.exit), theirs.At(theirs.entry),
                          theirs.At(theirs.exit)) > rule.same_passage) {
        continue;
      }
      give_way[r] = GiveWayPoint(observation.obstacles, mine, rule);
      break;
    }
  }
  return give_way;
}

}  // namespace sage
