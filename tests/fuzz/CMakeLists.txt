# libFuzzer targets of every reader of outside input (clang; scripts/fuzz.sh configures a build
# with SAGE_FUZZ=ON, which also compiles everything with AddressSanitizer and UBSan). The seed
# corpora are the shipped files of each kind (scripts/fuzz.sh); findings become regression tests.
function(sage_add_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

sage_add_fuzzer(json_document_fuzz sage_common)
sage_add_fuzzer(scenario_fuzz sage_world sage_mjcf)
sage_add_fuzzer(plan_file_fuzz sage_harness)
sage_add_fuzzer(observation_fuzz sage_core_model)
sage_add_fuzzer(checkpoint_fuzz sage_core_model)
sage_add_fuzzer(train_config_fuzz sage_core_model)
sage_add_fuzzer(suite_config_fuzz sage_experiments)
sage_add_fuzzer(table_spec_fuzz sage_experiments)
