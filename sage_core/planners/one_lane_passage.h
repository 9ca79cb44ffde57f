// Right of way in passages too narrow for two robots to pass (a door, a gap in a wall): the team's
// robots take turns, as at a one-lane bridge, instead of meeting face to face inside one.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "sage_core/observation.h"

namespace sage {

// A robot's course is the segment from its position to its local goal (in sight of it, clear of
// the walls: world/route.h LocalGoal). Where that course enters a one-lane passage, the robot gives
// way to every robot of the team coming the other way through the same passage that has the right
// of way: one already inside it, or one nearer its mouth (ties to the lower index). Giving way
// means waiting short of the mouth and to the right of the course, clear of the robot coming out;
// a robot already inside backs out to that point. Entities never give way: the crowd reacts to
// the robots by itself.
struct OneLanePassageRule {
  // Passages whose narrowest free chord (world/layout.h PassageWidth) is below this are one-lane:
  // two robots (circles of 0.78 m) with their margins pass in 2 m (the bottleneck's gap is 1.6 m,
  // the doorway's door 1.2 m, the hallway 3 m, the corridor and the intersection's roads 4 m).
  // 0 disables the rule.
  double width = 2.0;
  double hold_back = 1.5;  // m short of the passage's mouth, along the course
  // m to the right of the course (less where a wall is nearer): the robot coming out, keeping to
  // its own right, passes its left side 0.4 m clear (two circles of 0.39 m).
  double hold_aside = 1.2;
  // m: two courses cross the same passage when their one-lane stretches come this close.
  double same_passage = 0.5;
  double clearance = 0.49;  // m a give-way point keeps from the walls (the routes' clearance)

  // Throws std::invalid_argument("<prefix>passage_<field>: <what>") for bad values.
  void Validate(const char* prefix) const;
};

// Where each robot of `observation` gives way (world frame), or nullopt where it goes on. Pure:
// the same observation gives the same answer, so every planner of the team agrees on the order.
std::vector<std::optional<Eigen::Vector2d>> PassageGiveWayPoints(const Observation& observation,
                                                                 const OneLanePassageRule& rule);

}  // namespace sage
