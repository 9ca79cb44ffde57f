// Where the recording looks from: a top-down overview that fits the arena, or a chase camera
// that follows one robot ("robot<i>"), as MuJoCo free cameras computed from plain data.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <optional>
#include <string>

namespace sage {

// The region the overview must show: the arena's footprint and the height of its tallest wall
// (a wall top is nearer to a camera above it than the floor, so it needs the wider view).
struct ArenaBounds {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
  double top = 0.0;
};

struct CameraSpec {
  enum class Mode { kOverview, kFollowRobot };
  Mode mode = Mode::kOverview;

  // Overview: the bounds to fit; by default those of the model's world geoms named "wall*".
  std::optional<ArenaBounds> arena;
  double margin = 0.5;  // floor shown around the bounds (m)

  // Follow: the robot's body, "robot<robot_index>" unless robot_body names another.
  int robot_index = 0;
  std::string robot_body;
  double follow_distance = 6.0;         // m from the robot's body origin
  double follow_elevation_deg = -35.0;  // below the horizon
  bool follow_heading = true;           // look along the robot's heading (else from -y)
};

// The axis-aligned footprint of the world-body geoms whose names start with "wall" (boxes and
// cylinders), from the model alone; throws RecordingError when the model has none.
ArenaBounds ArenaBoundsFromWalls(const mjModel* model);

// A free camera looking straight down (image right = +x, image up = +y) whose view of the
// plane z = bounds.top contains the bounds plus the margin, for a viewport of the given aspect
// (width / height) and vertical field of view.
mjvCamera OverviewCamera(const ArenaBounds& bounds, double margin, double fovy_deg, double aspect);

// A free camera behind the body, looking at its origin; reads data only.
mjvCamera FollowCamera(const mjModel* model, const mjData* data, int body_id,
                       const CameraSpec& spec);

// The body that CameraSpec::kFollowRobot follows; throws RecordingError naming it when absent.
int FollowedBodyId(const mjModel* model, const CameraSpec& spec);

}  // namespace sage
