# Tracking control of differential-drive robots: plain C++, Eigen and the world's vocabulary,
# neither MuJoCo nor Torch.
add_library(sage_controllers
  collision_monitor.cc
  diff_drive.cc
  diff_drive_tracker.cc
  reference_trajectory.cc
  robot_limits.cc
  velocity_kinematics.cc
)
target_include_directories(sage_controllers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sage_controllers PUBLIC sage_world Eigen3::Eigen)
