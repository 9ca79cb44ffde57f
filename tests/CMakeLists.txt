# One GoogleTest executable per suite, from tests/<suite>/*_test.cc. Tests that run the
# command-line programs find them under SAGE_BINARY_DIR and fixtures under SAGE_SOURCE_DIR.
function(sage_add_test_suite suite)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/*_test.cc)
  if(NOT sources)
    return()
  endif()
  add_executable(${suite}_tests ${sources})
  target_link_libraries(${suite}_tests PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${suite}_tests PRIVATE
    SAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SAGE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(suite IN_LIST sage_torch_test_suites)
    target_precompile_headers(${suite}_tests REUSE_FROM sage_torch_pch)
  endif()
  gtest_discover_tests(${suite}_tests
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    DISCOVERY_TIMEOUT 120
    PROPERTIES TIMEOUT 600 LABELS ${suite})
endfunction()

# The suites that use LibTorch share its precompiled header; the others build without Torch.
set(sage_torch_test_suites sim guidance model planners harness experiments)

sage_add_test_suite(common sage_common sage_command_line)
sage_add_test_suite(world sage_world)
sage_add_test_suite(controllers sage_controllers)
sage_add_test_suite(mjcf sage_mjcf mujoco::mujoco)
sage_add_test_suite(data sage_core_data)
sage_add_test_suite(sim sage_core_sim sage_core_planners sage_controllers)
sage_add_test_suite(planners sage_core_planners sage_controllers)
sage_add_test_suite(guidance sage_core_guidance sage_core_metrics)
sage_add_test_suite(model sage_core_model)
sage_add_test_suite(harness sage_harness sage_core_planners sage_core_sim PNG::PNG)
sage_add_test_suite(recording sage_harness_recording sage_mjcf)
sage_add_test_suite(experiments sage_experiments)
# The README's and the docs' command blocks against the built programs (no library).
sage_add_test_suite(docs)

# The layers of the source tree: no header or source of a lower layer includes a higher one
# (scripts/check_layers.sh), and the check itself rejects a planted violation.
add_test(NAME LayerDependencies COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh
         ${PROJECT_SOURCE_DIR})
add_test(NAME LayerDependencies.RejectsAnUpwardInclude
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh --self-test)

# The Python package's tests (pytest), one ctest test per file, against the build tree's package.
if(SAGE_PYTHON)
  file(GLOB sage_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test_file ${sage_python_tests})
    get_filename_component(name ${test_file} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
    set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SAGE_SOURCE_DIR=${PROJECT_SOURCE_DIR};SAGE_BINARY_DIR=${PROJECT_BINARY_DIR}")
  endforeach()
endif()
