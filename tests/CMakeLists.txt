# One GoogleTest executable per module, from tests/<module>/*_test.cc. Tests that run the
# command-line programs find them under SAGE_BINARY_DIR and fixtures under SAGE_SOURCE_DIR.
function(sage_add_test_suite module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cc)
  if(NOT sources)
    return()
  endif()
  add_executable(${module}_tests ${sources})
  target_link_libraries(${module}_tests PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${module}_tests PRIVATE
    SAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SAGE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${module}_tests
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    DISCOVERY_TIMEOUT 120
    PROPERTIES TIMEOUT 600)
endfunction()

sage_add_test_suite(controllers sage_controllers)
sage_add_test_suite(mjcf sage_mjcf)
sage_add_test_suite(sage_core sage_core)
sage_add_test_suite(harness sage_harness)
