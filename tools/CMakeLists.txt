# The general programs: every tools/<name>_main.cc becomes `sage_<name>` (run an episode or a
# plan file, plan once, train, inspect the data, generate simulated episodes, build a scene).
file(GLOB program_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_main.cc)
foreach(source ${program_sources})
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "_main$" "" name ${stem})
  add_executable(sage_${name} ${source})
  target_compile_definitions(sage_${name} PRIVATE SAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(name STREQUAL "build_scene")
    # Scenario JSON to MJCF: the scene builder alone, without Torch or the harness.
    target_link_libraries(sage_${name} PRIVATE sage_mjcf sage_command_line)
  else()
    target_link_libraries(sage_${name} PRIVATE sage_harness sage_core sage_command_line)
    target_precompile_headers(sage_${name} REUSE_FROM sage_torch_pch)
  endif()
endforeach()
