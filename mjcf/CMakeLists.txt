# The MJCF scene builder: robot and entity models, walls and cameras of a scenario written with
# tinyxml2; no MuJoCo and no Torch (the harness loads what this writes).
add_library(sage_mjcf scene_builder.cc)
target_include_directories(sage_mjcf PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sage_mjcf PUBLIC sage_world PRIVATE tinyxml2::tinyxml2)
