# The MuJoCo closed loop: world, entity drivers, observer, monitors, logs and EGL recording.
add_library(sage_harness
  harness_placeholder.cc
)
target_include_directories(sage_harness PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sage_harness
  PUBLIC sage_core sage_controllers sage_mjcf mujoco::mujoco Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json OpenGL::EGL OpenGL::OpenGL PNG::PNG Threads::Threads)
