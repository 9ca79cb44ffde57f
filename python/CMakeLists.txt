# The Python package sage_harness: the pybind11 extension sage_harness._core over the harness
# (Torch-free) and the pure-Python modules beside it, assembled in <build>/python so that
# `PYTHONPATH=<build>/python` imports it from the build tree; `cmake --install` copies it to
# SAGE_PYTHON_INSTALL_DIR.
# The numpy conversions both extensions use, compiled once (hidden visibility, as the modules).
add_library(sage_python_arrays STATIC bindings/observation_arrays.cc bindings/plan_arrays.cc)
target_include_directories(sage_python_arrays PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sage_python_arrays PUBLIC pybind11::headers Python3::NumPy sage_core_api
                      sage_common)
set_target_properties(sage_python_arrays PROPERTIES CXX_VISIBILITY_PRESET hidden)

pybind11_add_module(sage_python_core MODULE NO_EXTRAS
  bindings/module.cc
  bindings/env_bindings.cc
  bindings/episode_arguments.cc
  bindings/execute_plan_bindings.cc
  bindings/python_errors.cc
  bindings/python_planner.cc
  bindings/run_episode_bindings.cc
  bindings/scenario_bindings.cc
  bindings/stepwise_episode.cc
)
target_include_directories(sage_python_core PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sage_python_core PRIVATE sage_python_arrays sage_harness sage_mjcf sage_world
                      sage_common)
set(sage_python_dir ${CMAKE_BINARY_DIR}/python/sage_harness)
set_target_properties(sage_python_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${sage_python_dir})

# The pure-Python modules are copied at build time, so that an edit reaches the build tree's
# package with the next build.
# SAGE (LibTorch) in a module of its own, so that importing sage_harness does not load LibTorch.
pybind11_add_module(sage_python_sage MODULE NO_EXTRAS bindings/sage_bindings.cc)
target_link_libraries(sage_python_sage PRIVATE sage_python_arrays sage_core_planners)
set_target_properties(sage_python_sage PROPERTIES OUTPUT_NAME _sage_core
                      LIBRARY_OUTPUT_DIRECTORY ${sage_python_dir})

file(GLOB sage_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sage_harness/*.py)
set(sage_python_copies)
foreach(source ${sage_python_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${sage_python_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy ${source} ${sage_python_dir}/${name}
                     DEPENDS ${source})
  list(APPEND sage_python_copies ${sage_python_dir}/${name})
endforeach()
add_custom_target(sage_python_package ALL DEPENDS ${sage_python_copies})
add_dependencies(sage_python_core sage_python_package)
add_dependencies(sage_python_sage sage_python_package)

# Under the install prefix where Debian's interpreter looks (/usr/local/lib/python3.X/dist-packages
# by default), not in the distribution's own /usr/lib/python3/dist-packages.
set(SAGE_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE PATH "where cmake --install puts sage_harness (relative: under the install prefix)")
install(TARGETS sage_python_core sage_python_sage LIBRARY DESTINATION ${SAGE_PYTHON_INSTALL_DIR}/sage_harness)
install(FILES ${sage_python_sources} DESTINATION ${SAGE_PYTHON_INSTALL_DIR}/sage_harness)
