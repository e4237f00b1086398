# libFuzzer targets (clang only): cmake -DCMAKE_CXX_COMPILER=clang++ -DSONARVISION_FUZZ=ON
# The targets' own sources get libFuzzer's coverage, as the parsers' modules do.
add_compile_options(-fsanitize=fuzzer-no-link)
add_executable(world_parser_fuzz world_parser_fuzz.cc)
target_link_libraries(world_parser_fuzz PRIVATE sonarvision::sim)
target_link_options(world_parser_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(aria_map_fuzz aria_map_fuzz.cc)
target_link_libraries(aria_map_fuzz PRIVATE sonarvision::sim)
target_link_options(aria_map_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(arcos_fuzz arcos_fuzz.cc)
target_link_libraries(arcos_fuzz PRIVATE sonarvision::drivers)
target_link_options(arcos_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(nxt_fuzz nxt_fuzz.cc)
target_link_libraries(nxt_fuzz PRIVATE sonarvision::drivers)
target_link_options(nxt_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(mjpeg_fuzz mjpeg_fuzz.cc)
target_link_libraries(mjpeg_fuzz PRIVATE sonarvision::drivers)
target_link_options(mjpeg_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(mcap_fuzz mcap_fuzz.cc)
target_link_libraries(mcap_fuzz PRIVATE sonarvision::log)
target_link_options(mcap_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(arff_fuzz arff_fuzz.cc)
target_link_libraries(arff_fuzz PRIVATE sonarvision::eval)
target_link_options(arff_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(profile_fuzz profile_fuzz.cc)
target_link_libraries(profile_fuzz PRIVATE sonarvision::fusion)
target_link_options(profile_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(robot_params_fuzz robot_params_fuzz.cc)
target_link_libraries(robot_params_fuzz PRIVATE sonarvision::robot)
target_link_options(robot_params_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

# The live view's client-message parser alone (its source, not the library: no Beast here).
add_executable(foxglove_fuzz foxglove_fuzz.cc ${PROJECT_SOURCE_DIR}/src/sonarvision/live/foxglove_protocol.cc)
target_link_libraries(foxglove_fuzz PRIVATE sonarvision::log nlohmann_json::nlohmann_json)
target_link_options(foxglove_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
