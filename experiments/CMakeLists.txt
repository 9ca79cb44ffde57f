# The paper's experiments: every experiments/<name>_main.cc becomes the program `sage_<name>`
# (the open-loop tables, the embodied suite); their configs are in configs/. Google Benchmark
# programs: experiments/bench/<name>_bench.cc becomes `sage_<name>_bench`.
# Code shared by the programs (table cells and reports, the embodied suite, sharding).
file(GLOB experiments_lib_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cc)
add_library(sage_experiments ${experiments_lib_sources})
target_include_directories(sage_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sage_experiments PUBLIC sage_harness sage_core nlohmann_json::nlohmann_json)
target_precompile_headers(sage_experiments REUSE_FROM sage_torch_pch)

file(GLOB program_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_main.cc)
foreach(source ${program_sources})
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "_main$" "" name ${stem})
  add_executable(sage_${name} ${source})
  target_compile_definitions(sage_${name} PRIVATE SAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(sage_${name} PRIVATE sage_experiments sage_command_line)
  target_precompile_headers(sage_${name} REUSE_FROM sage_torch_pch)
endforeach()

if(SAGE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cc)
  foreach(source ${bench_sources})
    get_filename_component(stem ${source} NAME_WE)
    add_executable(sage_${stem} ${source})
    target_link_libraries(sage_${stem} PRIVATE sage_experiments benchmark::benchmark)
    target_compile_definitions(sage_${stem} PRIVATE SAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_precompile_headers(sage_${stem} REUSE_FROM sage_torch_pch)
  endforeach()
endif()
