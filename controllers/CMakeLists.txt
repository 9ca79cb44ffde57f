# Tracking control of differential-drive robots: plain C++ and Eigen, neither MuJoCo nor Torch.
add_library(sage_controllers
  velocity_kinematics.cc
)
target_include_directories(sage_controllers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sage_controllers PUBLIC Eigen3::Eigen)
