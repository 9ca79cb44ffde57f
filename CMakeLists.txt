cmake_minimum_required(VERSION 3.22)
project(sage_harness VERSION 0.1.0 LANGUAGES C CXX)

# SAGE reference implementation and its MuJoCo harness. Each folder is a layer and may include
# only the layers below it (scripts/check_layers.sh, run by ctest, fails otherwise):
#   common/       sage_common       atomic files, strict JSON, InputError, SplitMix64, SHA-256
#   world/        sage_world        roles, profiles, layouts, scenarios, robot model   (Eigen)
#   controllers/  sage_controllers  tracking control of differential-drive robots      (world)
#   mjcf/         sage_mjcf         the MJCF scene builder                             (world, tinyxml2)
#   sage_core/    sage_core_api, _data, _sim: Torch-free (world, common); _runtime, _guidance,
#                 _metrics, _model, _planners: LibTorch. Never MuJoCo.
#   harness/      sage_harness      the MuJoCo closed loop, logs, recording (controllers, mjcf and
#                                   the Torch-free sage_core only: no Torch)
#   tools/        general programs (sage_run, sage_plan, sage_train, ...)         (everything)
#   experiments/  the paper's tables and the embodied suite, configs, benchmarks  (everything)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)
# Every translation unit, executables included, is compiled -fPIC (not -fPIE) so that one Torch
# precompiled header serves the libraries, the programs and the tests: GCC rejects a header
# precompiled with other PIC/PIE settings and silently recompiles <torch/torch.h> instead.
add_compile_options(-fPIC)

option(SAGE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SAGE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# Release checks, not CI (time): scripts/sanitize.sh builds the suite with SAGE_SANITIZE,
# scripts/fuzz.sh the libFuzzer targets of tests/fuzz/ with SAGE_FUZZ (clang).
option(SAGE_SANITIZE "Compile everything with AddressSanitizer and UBSan" OFF)
option(SAGE_FUZZ "Build the libFuzzer targets (clang), everything with ASan and UBSan" OFF)
option(SAGE_BUILD_PYTHON "Build the Python package sage_harness (pybind11)" ON)
if(SAGE_SANITIZE OR SAGE_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SAGE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SAGE_FUZZ needs clang (CXX=clang++): libFuzzer is part of it")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Torch REQUIRED)
# oneDNN, which LibTorch itself loads: its GEMM serves the denoiser's linear layers and batched
# attention products on the CPU (sage_core/model/sgemm.h).
# Debian's dnnl-config.cmake insists on OpenCL (its GPU runtime), hence the plain lookup.
find_path(DNNL_INCLUDE_DIR oneapi/dnnl/dnnl.h REQUIRED)
find_library(DNNL_LIBRARY NAMES dnnl REQUIRED)
add_library(DNNL::dnnl UNKNOWN IMPORTED)
set_target_properties(DNNL::dnnl PROPERTIES IMPORTED_LOCATION ${DNNL_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${DNNL_INCLUDE_DIR})
find_package(mujoco 2.2 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
find_package(PNG REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)
# LibTorch's CPU build runs on GNU OpenMP; ATen's inline at::parallel_for only forks in
# translation units compiled with it.
find_package(OpenMP REQUIRED COMPONENTS CXX)

include(cmake/BuildInfo.cmake)

add_subdirectory(common)
add_subdirectory(world)
add_subdirectory(controllers)
add_subdirectory(mjcf)
add_subdirectory(sage_core)
add_subdirectory(harness)
add_subdirectory(tools)
add_subdirectory(experiments)

# Not under the sanitizers: an instrumented extension needs the runtime preloaded into Python.
if(SAGE_BUILD_PYTHON AND NOT SAGE_SANITIZE AND NOT SAGE_FUZZ)
  # Debian's interpreter, where python3-numpy and python3-pytest are, rather than a pyenv or
  # virtual environment that happens to come first on PATH.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 REQUIRED CONFIG)
  set(SAGE_PYTHON ON)
  add_subdirectory(python)
endif()

if(SAGE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(SAGE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
