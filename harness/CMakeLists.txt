# The MuJoCo closed loop: world, entity drivers, observer, monitors, logs (sage_harness), and the
# headless EGL recording of episodes (sage_harness_recording, harness/recording/). Links the
# Torch-free planner API only: planners reach it through the Planner interface.
file(GLOB recording_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/recording/*.cc)
add_library(sage_harness_recording ${recording_sources})
target_include_directories(sage_harness_recording PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sage_harness_recording
  PUBLIC sage_mjcf sage_world mujoco::mujoco Eigen3::Eigen
  PRIVATE OpenGL::EGL OpenGL::OpenGL PNG::PNG Threads::Threads)

file(GLOB harness_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(sage_harness ${harness_sources})
target_include_directories(sage_harness PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sage_harness
  PUBLIC sage_core_api sage_core_sim sage_controllers sage_mjcf sage_world sage_common
         sage_harness_recording mujoco::mujoco Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
