# Utilities every layer uses: atomic files, strict JSON, the one bad-input error, SplitMix64,
# SHA-256, duration text, the git revision and the code version. The C++ standard library, nlohmann-json and OpenSSL.
add_library(sage_common
  atomic_file.cc
  code_version.cc
  duration_text.cc
  git_revision.cc
  input_file.cc
  hash.cc
  json_document.cc
  json_reader.cc
  number_format.cc
  output_folder.cc
  proportion_interval.cc
)
target_include_directories(sage_common PUBLIC ${PROJECT_SOURCE_DIR}
                           PRIVATE ${SAGE_BUILD_INFO_DIR})
target_link_libraries(sage_common PUBLIC nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto)
add_dependencies(sage_common sage_build_info_header)

# The command-line contract of the programs (tools/, experiments/): CLI11, kept out of the layers.
add_library(sage_command_line command_line.cc)
target_include_directories(sage_command_line PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sage_command_line PUBLIC CLI11::CLI11)
