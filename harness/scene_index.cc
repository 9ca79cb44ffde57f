#include "harness/scene_index.h"

#include <cmath>
#include <string>

#include "harness/mujoco_handles.h"
#include "mjcf/scene_names.h"

namespace sage {
namespace {

int RequireId(const mjModel& m, mjtObj type, const std::string& name, const char* what) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0) throw HarnessError("model: missing " + std::string(what) + " '" + name + "'");
  return id;
}

// Writes owner/index into every geom of the body subtree rooted at `root`.
void ClassifySubtree(const mjModel& m, int root, GeomOwner owner, int index,
                     std::vector<GeomClass>& geoms) {
  for (int g = 0; g < m.ngeom; ++g) {
    int body = m.geom_bodyid[g];
    while (body > 0 && body != root) body = m.body_parentid[body];
    if (body == root) geoms[g] = {owner, index};
  }
}

}  // namespace

SceneIndex IndexScene(const mjModel& m, int num_robots, int num_entities) {
  SceneIndex index;
  index.geoms.assign(m.ngeom, GeomClass{});
  for (int i = 0; i < num_robots; ++i) {
    constexpr WheelSide kLeft = WheelSide::kLeft, kRight = WheelSide::kRight;
    RobotIds ids;
    ids.body = RequireId(m, mjOBJ_BODY, RobotBodyName(i), "robot body");
    const std::string root_name = RobotRootJointName(i);
    const int root = RequireId(m, mjOBJ_JOINT, root_name, "robot freejoint");
    if (m.jnt_type[root] != mjJNT_FREE) throw HarnessError("model: " + root_name + " is not free");
    ids.qpos = m.jnt_qposadr[root];
    ids.qvel = m.jnt_dofadr[root];
    ids.left_actuator = RequireId(m, mjOBJ_ACTUATOR, RobotMotorName(i, kLeft), "actuator");
    ids.right_actuator = RequireId(m, mjOBJ_ACTUATOR, RobotMotorName(i, kRight), "actuator");
    const int left_joint = RequireId(m, mjOBJ_JOINT, RobotWheelJointName(i, kLeft), "wheel joint");
    const int right_joint =
        RequireId(m, mjOBJ_JOINT, RobotWheelJointName(i, kRight), "wheel joint");
    ids.left_wheel_qvel = m.jnt_dofadr[left_joint];
    ids.right_wheel_qvel = m.jnt_dofadr[right_joint];

    // The controller's wheel radius and track width are the simulated geometry itself.
    const int left_geom = RequireId(m, mjOBJ_GEOM, RobotWheelGeomName(i, kLeft), "wheel geom");
    const int left_body = RequireId(m, mjOBJ_BODY, RobotWheelBodyName(i, kLeft), "wheel body");
    const int right_body = RequireId(m, mjOBJ_BODY, RobotWheelBodyName(i, kRight), "wheel body");
    ids.drive.wheel_radius = m.geom_size[3 * left_geom];
    const mjtNum* pl = m.body_pos + 3 * left_body;
    const mjtNum* pr = m.body_pos + 3 * right_body;
    ids.drive.track_width = std::hypot(pl[0] - pr[0], pl[1] - pr[1]);
    const int act = ids.left_actuator;
    ids.drive.wheel_max_speed =
        m.actuator_ctrllimited[act] ? m.actuator_ctrlrange[2 * act + 1] : 1e9;
    ClassifySubtree(m, ids.body, GeomOwner::kRobot, i, index.geoms);
    index.robots.push_back(ids);
  }
  for (int k = 0; k < num_entities; ++k) {
    const std::string name = EntityBodyName(k);
    const int body = RequireId(m, mjOBJ_BODY, name, "entity body");
    if (m.body_mocapid[body] < 0) throw HarnessError("model: " + name + " is not a mocap body");
    index.entity_mocap.push_back(m.body_mocapid[body]);
    ClassifySubtree(m, body, GeomOwner::kEntity, k, index.geoms);
  }
  for (int g = 0; g < m.ngeom; ++g) {
    const char* geom_name = mj_id2name(&m, mjOBJ_GEOM, g);
    if (geom_name == nullptr) continue;
    const std::string n(geom_name);
    if (n == kFloorGeomName) {
      index.geoms[g] = {GeomOwner::kFloor, 0};
    } else if (n.rfind(kWallGeomPrefix, 0) == 0) {
      index.geoms[g] = {GeomOwner::kWall, std::atoi(n.c_str() + sizeof(kWallGeomPrefix) - 1)};
    }
  }
  return index;
}

}  // namespace sage
