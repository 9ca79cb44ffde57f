#include "harness/recording/camera.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "harness/recording/recording_error.h"
#include "mjcf/scene_names.h"

namespace sage {
namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;

bool StartsWith(const char* text, const char* prefix) {
  return std::strncmp(text, prefix, std::strlen(prefix)) == 0;
}

}  // namespace

ArenaBounds ArenaBoundsFromWalls(const mjModel* model) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  double top = 0.0;
  bool any = false;
  for (int g = 0; g < model->ngeom; ++g) {
    if (model->geom_bodyid[g] != 0) continue;
    if (!StartsWith(model->names + model->name_geomadr[g], kWallGeomPrefix)) continue;
    const mjtNum* pos = model->geom_pos + 3 * g;
    const mjtNum* size = model->geom_size + 3 * g;
    mjtNum mat[9];
    mju_quat2Mat(mat, model->geom_quat + 4 * g);
    // Half extents along the geom's own axes; other shapes by their bounding sphere.
    double half[3] = {model->geom_rbound[g], model->geom_rbound[g], model->geom_rbound[g]};
    if (model->geom_type[g] == mjGEOM_BOX) {
      half[0] = size[0], half[1] = size[1], half[2] = size[2];
    } else if (model->geom_type[g] == mjGEOM_CYLINDER) {
      half[0] = size[0], half[1] = size[0], half[2] = size[1];
    }
    for (int corner = 0; corner < 8; ++corner) {
      double local[3];
      for (int k = 0; k < 3; ++k) local[k] = ((corner >> k) & 1) ? half[k] : -half[k];
      double world[3];
      for (int r = 0; r < 3; ++r) {
        world[r] =
            pos[r] + mat[3 * r] * local[0] + mat[3 * r + 1] * local[1] + mat[3 * r + 2] * local[2];
      }
      lo = lo.cwiseMin(Eigen::Vector2d(world[0], world[1]));
      hi = hi.cwiseMax(Eigen::Vector2d(world[0], world[1]));
      top = std::max(top, world[2]);
    }
    any = true;
  }
  if (!any) {
    throw RecordingError(
        "recording: overview camera: the model has no world geom named \"wall*\"; pass "
        "CameraSpec::arena");
  }
  return {lo, hi, top};
}

mjvCamera OverviewCamera(const ArenaBounds& bounds, double margin, double fovy_deg, double aspect) {
  const Eigen::Vector2d center = 0.5 * (bounds.min + bounds.max);
  const Eigen::Vector2d half =
      0.5 * (bounds.max - bounds.min).cwiseAbs() + Eigen::Vector2d::Constant(std::max(0.0, margin));
  const double tan_half = std::tan(0.5 * fovy_deg / kDegreesPerRadian);
  // Distance from the camera to the plane z = top at which both half extents fit.
  const double to_top = std::max(half.y() / tan_half, half.x() / (tan_half * aspect));
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FREE;
  camera.lookat[0] = center.x();
  camera.lookat[1] = center.y();
  camera.lookat[2] = 0.0;
  camera.distance = bounds.top + to_top;
  camera.elevation = -90.0;
  camera.azimuth = 90.0;  // with elevation -90 this puts +y up in the image and +x right
  return camera;
}

int FollowedBodyId(const mjModel* model, const CameraSpec& spec) {
  const std::string name =
      spec.robot_body.empty() ? RobotBodyName(spec.robot_index) : spec.robot_body;
  const int id = mj_name2id(model, mjOBJ_BODY, name.c_str());
  if (id < 0) {
    throw RecordingError("recording: follow camera: the model has no body \"" + name + "\"");
  }
  return id;
}

mjvCamera FollowCamera(const mjModel* model, const mjData* data, int body_id,
                       const CameraSpec& spec) {
  (void)model;
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FREE;
  const mjtNum* pos = data->xpos + 3 * body_id;
  const mjtNum* mat = data->xmat + 9 * body_id;
  camera.lookat[0] = pos[0];
  camera.lookat[1] = pos[1];
  camera.lookat[2] = pos[2];
  camera.distance = spec.follow_distance;
  camera.elevation = spec.follow_elevation_deg;
  // The body's x axis is the first column of its rotation matrix.
  camera.azimuth = spec.follow_heading ? std::atan2(mat[3], mat[0]) * kDegreesPerRadian : 90.0;
  return camera;
}

}  // namespace sage
