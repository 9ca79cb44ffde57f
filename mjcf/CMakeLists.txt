# Scenarios, layouts and the MJCF scene builder: tinyxml2 and JSON, no MuJoCo and no Torch
# (the harness loads what this writes).
add_library(sage_mjcf
  atomic_file.cc
  json_document.cc
  layout.cc
  robot_model.cc
  roles.cc
  safety_profile.cc
  scenario.cc
  scene_builder.cc
)
target_include_directories(sage_mjcf PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sage_mjcf PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json tinyxml2::tinyxml2)
