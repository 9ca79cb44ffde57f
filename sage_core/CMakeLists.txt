# SAGE: data, simulation, scene graph, HGT encoder, joint diffusion, guidance, metrics and
# planners. Never depends on MuJoCo. One library per folder, in two tiers:
#   Torch-free: sage_core_api (observation, plan, planner interface), sage_core_data,
#               sage_core_sim -- what the harness links;
#   LibTorch:   sage_core_runtime (threads, allocator), sage_core_guidance, sage_core_metrics,
#               sage_core_model, sage_core_planners (every planner and the registry).
# The module target `sage_core` bundles them all.
add_library(sage_core_api plan.cc)
target_include_directories(sage_core_api PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sage_core_api PUBLIC sage_world Eigen3::Eigen)

# sage_core_component(<folder> [deps...]): a Torch-free library of sage_core/<folder>/*.cc.
function(sage_core_component folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cc)
  add_library(sage_core_${folder} ${sources})
  target_link_libraries(sage_core_${folder} PUBLIC sage_core_api ${ARGN}
                        PRIVATE nlohmann_json::nlohmann_json)
endfunction()

sage_core_component(data sage_common)
sage_core_component(sim sage_core_data)

add_library(sage_core_runtime runtime.cc)
target_include_directories(sage_core_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sage_core_runtime PUBLIC torch)
target_compile_options(sage_core_runtime PUBLIC ${TORCH_CXX_FLAGS})

# <torch/torch.h> costs about 25 s per translation unit on two cores: compile it once as a
# precompiled header and reuse it in every Torch component (and the tests that use Torch).
add_library(sage_torch_pch OBJECT pch.cc)
target_link_libraries(sage_torch_pch PUBLIC sage_core_runtime sage_core_api)
target_precompile_headers(sage_torch_pch PRIVATE <torch/torch.h>)

# sage_torch_component(<folder> [deps...]): a LibTorch library of sage_core/<folder>/*.cc.
function(sage_torch_component folder)
  sage_core_component(${folder} sage_core_runtime ${ARGN})
  target_precompile_headers(sage_core_${folder} REUSE_FROM sage_torch_pch)
endfunction()

sage_torch_component(guidance)
sage_torch_component(metrics sage_core_guidance sage_core_data)
sage_torch_component(model sage_common sage_core_data sage_core_guidance sage_core_metrics)
target_link_libraries(sage_core_model PRIVATE DNNL::dnnl ${OpenMP_CXX_LIBRARIES})
# The fused token kernels: OpenMP, so that ATen's inline at::parallel_for splits their rows over
# the configured threads; floating-point operations may be reordered (sums, dot products) and
# are assumed not to trap (if-converted clamps), without which they do not vectorise (NaN and
# infinity keep their meaning); -Wno-psabi: GCC notes that vector arguments would change the
# calling convention between clones, but the helpers taking them are always inlined. No
# precompiled header there: its flags would differ.
separate_arguments(sage_openmp_flags UNIX_COMMAND "${OpenMP_CXX_FLAGS}")
set_source_files_properties(model/token_kernels.cc PROPERTIES
  COMPILE_OPTIONS "${sage_openmp_flags};-fno-trapping-math;-fno-signed-zeros;-fassociative-math;-Wno-psabi"
  SKIP_PRECOMPILE_HEADERS ON)
# The hand-written guidance gradient splits its rows with at::parallel_for likewise (OpenMP, no
# reordering of its sums: it matches autograd's rounding).
set_source_files_properties(guidance/energy_gradient.cc PROPERTIES
  COMPILE_OPTIONS "${sage_openmp_flags}" SKIP_PRECOMPILE_HEADERS ON)
target_link_libraries(sage_core_guidance PRIVATE ${OpenMP_CXX_LIBRARIES})
# Every planner (Constant Velocity, Social Force, ORCA, SAGE) and the registry that builds them.
sage_torch_component(planners sage_core_sim sage_core_model)

add_library(sage_core INTERFACE)
target_link_libraries(sage_core INTERFACE sage_core_api sage_core_data sage_core_sim
                      sage_core_runtime sage_core_guidance sage_core_metrics sage_core_model
                      sage_core_planners)
