#include "harness/mujoco_scene.h"

#include <cmath>
#include <limits>

#include "mjcf/scene_names.h"

namespace sage {
namespace {

double YawOf(const mjtNum* quat) {
  // quat = (w, x, y, z); yaw of the body about the world z axis.
  return std::atan2(2.0 * (quat[0] * quat[3] + quat[1] * quat[2]),
                    1.0 - 2.0 * (quat[2] * quat[2] + quat[3] * quat[3]));
}

}  // namespace

MujocoScene::MujocoScene(const Scenario& scenario, const std::string& scene_path,
                         const SceneBuildOptions& build, double physics_dt) {
  WriteSceneMjcf(scenario, scene_path, build);
  model_ = LoadMjcf(scene_path);
  model_->opt.timestep = physics_dt;
  data_ = MakeData(*model_);
  const int num_robots = static_cast<int>(scenario.robots.size());
  const int num_entities = static_cast<int>(scenario.entities.size());
  index_ = IndexScene(*model_, num_robots, num_entities);
  for (int j = 0; j < num_robots; ++j) {
    const RobotSpec& r = scenario.robots[j];
    mjtNum* q = data_->qpos + index_.robots[j].qpos;
    q[0] = r.start.x();
    q[1] = r.start.y();
    q[3] = std::cos(0.5 * r.yaw);
    q[4] = 0.0;
    q[5] = 0.0;
    q[6] = std::sin(0.5 * r.yaw);
  }
  for (int k = 0; k < num_entities; ++k) {
    const int body = mj_name2id(model_.get(), mjOBJ_BODY, EntityBodyName(k).c_str());
    entity_z_.push_back(model_->body_pos[3 * body + 2]);
  }
  entity_heading_.assign(num_entities, std::numeric_limits<double>::quiet_NaN());
}

void MujocoScene::PlaceEntity(int k, const Eigen::Vector2d& position, double heading) {
  mjtNum* pos = data_->mocap_pos + 3 * index_.entity_mocap[k];
  pos[0] = position.x();
  pos[1] = position.y();
  pos[2] = entity_z_[k];
  // Headings change at control ticks only: the quaternion is rewritten when one does.
  if (heading == entity_heading_[k]) return;
  entity_heading_[k] = heading;
  mjtNum* quat = data_->mocap_quat + 4 * index_.entity_mocap[k];
  quat[0] = std::cos(0.5 * heading);
  quat[1] = quat[2] = 0.0;
  quat[3] = std::sin(0.5 * heading);
}

void MujocoScene::Forward() { mj_forward(model_.get(), data_.get()); }

void MujocoScene::Step() { mj_step(model_.get(), data_.get()); }

void MujocoScene::ReadRobots(const Scenario& scenario, std::vector<RobotTickState>& robots) const {
  for (size_t j = 0; j < index_.robots.size(); ++j) {
    const RobotIds& ids = index_.robots[j];
    const mjtNum* q = data_->qpos + ids.qpos;
    const mjtNum* v = data_->qvel + ids.qvel;  // world linear, body angular
    RobotTickState& r = robots[j];
    r.pose.position = {q[0], q[1]};
    r.pose.yaw = YawOf(q + 3);
    r.velocity = {v[0], v[1]};
    const double c = std::cos(r.pose.yaw), s = std::sin(r.pose.yaw);
    r.forward = c * v[0] + s * v[1];
    r.lateral = -s * v[0] + c * v[1];
    r.yaw_rate = v[5];
    r.left_wheel = data_->qvel[ids.left_wheel_qvel];
    r.right_wheel = data_->qvel[ids.right_wheel_qvel];
    r.goal_distance = (scenario.robots[j].goal - r.pose.position).norm();
    r.reached = r.reached || r.goal_distance < scenario.profile.d_goal;
  }
}

void MujocoScene::SetWheelTargets(int robot, const WheelSpeeds& wheels) {
  const RobotIds& ids = index_.robots[robot];
  data_->ctrl[ids.left_actuator] = wheels.left;
  data_->ctrl[ids.right_actuator] = wheels.right;
}

}  // namespace sage
