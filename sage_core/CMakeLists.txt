# SAGE in LibTorch: data, scene graph, HGT encoder, joint diffusion, guidance, metrics, planners.
# Never depends on MuJoCo.
add_library(sage_core
  plan.cc
)
target_include_directories(sage_core PUBLIC ${PROJECT_SOURCE_DIR} ${SAGE_BUILD_INFO_DIR})
target_link_libraries(sage_core PUBLIC sage_mjcf torch Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(sage_core PUBLIC ${TORCH_CXX_FLAGS})
add_dependencies(sage_core sage_build_info_header)
