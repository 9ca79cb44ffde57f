# Generates build_info.h with the git revision at every build (not only at configure time), so
# that results and checkpoints record the revision that produced them.
set(SAGE_BUILD_INFO_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(sage_build_info_header ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${SAGE_BUILD_INFO_DIR}/sage_build_info.h
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteBuildInfo.cmake
  BYPRODUCTS ${SAGE_BUILD_INFO_DIR}/sage_build_info.h
  COMMENT "Recording the git revision")
