# End-to-end tests: run the sonarvision CLI on small built-in worlds. COST (seconds on the 2-core
# machine, docs/testing.md) starts the longest first on a fresh clone, where ctest has no
# timings yet.
add_executable(e2e_cli_test cli_test.cc)
target_link_libraries(e2e_cli_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main
                      opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(e2e_cli_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(e2e_cli_test PRIVATE SV_CLI="$<TARGET_FILE:sonarvision>"
                           SV_DATA="${PROJECT_SOURCE_DIR}/data")
sv_target_defaults(e2e_cli_test)
add_dependencies(e2e_cli_test sonarvision)
sv_add_gtest_cases(e2e_cli_test e2e_cli SOURCE cli_test.cc LABELS e2e TIMEOUT 300)
set_tests_properties(e2e_cli_ShapesScenariosDatasetsAndTables PROPERTIES COST 100)
set_tests_properties(e2e_cli_CascadeSamplesTrainDetectEvalAndRc PROPERTIES COST 24)
set_tests_properties(e2e_cli_HelpEverywhere PROPERTIES COST 14)
set_tests_properties(e2e_cli_NavRunCollectTrainAndUseAModel PROPERTIES COST 7)
set_tests_properties(e2e_cli_LandmarkEvalReportsDetectionDistance
                     e2e_cli_NavEvalReportsTheContractKeys PROPERTIES COST 5)

# Controller profiles, and the default results kept bit for bit (tests/golden/).
add_executable(e2e_profile_test profile_test.cc)
target_link_libraries(e2e_profile_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(e2e_profile_test PRIVATE SV_CLI="$<TARGET_FILE:sonarvision>"
                           SV_DATA="${PROJECT_SOURCE_DIR}/data"
                           SV_GOLDEN="${PROJECT_SOURCE_DIR}/tests/golden")
sv_target_defaults(e2e_profile_test)
add_dependencies(e2e_profile_test sonarvision)
sv_add_gtest_cases(e2e_profile_test e2e_profile SOURCE profile_test.cc LABELS e2e TIMEOUT 300)
set_tests_properties(e2e_profile_DefaultResultsAreTheGoldenOnes PROPERTIES COST 70)

# robot run against sim serve: real links, real time (each corridor run takes ~17 s of wall
# time, so the cases are separate ctest entries that run side by side).
add_executable(e2e_robot_test robot_test.cc)
target_link_libraries(e2e_robot_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(e2e_robot_test PRIVATE SV_CLI="$<TARGET_FILE:sonarvision>"
                           SV_MCAP_CHECK="${PROJECT_SOURCE_DIR}/tests/mcap/check_mcap.mjs")
sv_target_defaults(e2e_robot_test)
add_dependencies(e2e_robot_test sonarvision)
sv_add_gtest_cases(e2e_robot_test e2e_robot SOURCE robot_test.cc LABELS e2e TIMEOUT 300)

# MCAP logs, read back by Foxglove's @mcap/core (installed by scripts/test.sh) and by `log`.
add_executable(e2e_log_test log_test.cc)
target_link_libraries(e2e_log_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(e2e_log_test PRIVATE SV_CLI="$<TARGET_FILE:sonarvision>"
                           SV_MCAP_CHECK="${PROJECT_SOURCE_DIR}/tests/mcap/check_mcap.mjs")
sv_target_defaults(e2e_log_test)
add_dependencies(e2e_log_test sonarvision)
sv_add_gtest_cases(e2e_log_test e2e_log SOURCE log_test.cc LABELS e2e TIMEOUT 300)

# The live view (--foxglove) watched by Foxglove's WebSocket client (tests/foxglove, npm).
add_executable(e2e_live_test live_test.cc)
target_link_libraries(e2e_live_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(e2e_live_test PRIVATE SV_CLI="$<TARGET_FILE:sonarvision>"
                           SV_LIVE_CHECK="${PROJECT_SOURCE_DIR}/tests/foxglove/check_live.mjs"
                           SV_TELEOP_SERVE="${PROJECT_SOURCE_DIR}/tests/foxglove/teleop_serve.mjs")
sv_target_defaults(e2e_live_test)
add_dependencies(e2e_live_test sonarvision)
sv_add_gtest_cases(e2e_live_test e2e_live SOURCE live_test.cc LABELS e2e TIMEOUT 120)

# The ROS 1 node on loopback (SONARVISION_ROS=ON): a master, the node, rostopic and rosbag.
if(SONARVISION_ROS)
  add_executable(e2e_ros_test ros_test.cc)
  target_link_libraries(e2e_ros_test PRIVATE yaml-cpp nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(e2e_ros_test PRIVATE SV_ROS_NODE="$<TARGET_FILE:sonarvision_ros_node>"
                             SV_CLI="$<TARGET_FILE:sonarvision>")
  sv_target_defaults(e2e_ros_test)
  add_dependencies(e2e_ros_test sonarvision_ros_node sonarvision)
  sv_add_gtest_cases(e2e_ros_test e2e_ros SOURCE ros_test.cc LABELS "e2e;ros" TIMEOUT 300)
endif()

# Batch commands split into shards, resumed and merged.
add_executable(e2e_shard_test shard_test.cc)
target_link_libraries(e2e_shard_test PRIVATE GTest::gtest_main)
target_compile_definitions(e2e_shard_test PRIVATE SV_CLI="$<TARGET_FILE:sonarvision>"
                           SV_DATA="${PROJECT_SOURCE_DIR}/data")
sv_target_defaults(e2e_shard_test)
add_dependencies(e2e_shard_test sonarvision)
sv_add_gtest_cases(e2e_shard_test e2e_shard SOURCE shard_test.cc LABELS e2e TIMEOUT 600)

# The Slurm recipes (scripts/slurm/) on a single-node cluster started by the test on localhost.
add_test(NAME slurm_cluster
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/slurm/slurm_test.sh $<TARGET_FILE:sonarvision>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_cluster PROPERTIES LABELS "e2e;slurm" TIMEOUT 900 COST 103)

# The golden cases (tests/golden/cases.txt): every output file of small runs of each command
# compared by SHA-256 with what the code gave before (scripts/golden.py).
file(STRINGS ${PROJECT_SOURCE_DIR}/tests/golden/cases.txt golden_lines REGEX "^[a-z]")
foreach(line ${golden_lines})
  string(REGEX REPLACE " *\\|.*" "" case "${line}")
  add_test(NAME golden_${case}
           COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/golden.py $<TARGET_FILE:sonarvision> check ${case})
  set_tests_properties(golden_${case} PROPERTIES LABELS "e2e" TIMEOUT 300)
endforeach()
set_tests_properties(golden_cascade PROPERTIES COST 44)

# The docs check (scripts/check_docs.py): no development-process wording in tracked files, no
# dangling reference to a doc, data file or script in the docs, README and comments.
add_test(NAME docs_check COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_docs.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_check PROPERTIES LABELS "e2e" TIMEOUT 60)

# The code's layout: no function over 80 lines, and no file of the CLI's folder over 250 lines
# (scripts/function_lengths.py).
add_test(NAME code_layout
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/function_lengths.py
                 --max-file-lines apps/sonarvision=250 src apps
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(code_layout PROPERTIES LABELS "e2e" TIMEOUT 60)

# The module graph, read from CMake (scripts/target_graph.py): the real-robot path and the
# controller link no simulator code, and docs/architecture.svg shows the graph as it is. It
# runs cmake in the build tree, so alone.
set(SV_SIM_FREE sonarvision_fusion:sonarvision_sim sonarvision_drivers:sonarvision_sim
    sonarvision_log:sonarvision_sim sonarvision_recognition:sonarvision_sim
    sonarvision_onboard:sonarvision_sim sonarvision_live:sonarvision_sim)
if(SONARVISION_ROS)
  list(APPEND SV_SIM_FREE sonarvision_ros_node:sonarvision_sim sonarvision_ros:sonarvision_sim)
endif()
add_test(NAME module_graph
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/target_graph.py ${PROJECT_BINARY_DIR}
                 --check-svg docs/architecture.svg --free ${SV_SIM_FREE}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(module_graph PROPERTIES LABELS "e2e" TIMEOUT 120 RUN_SERIAL ON)

# sim serve's simulator commands and several robots, driven by robot run.
add_executable(e2e_sim_serve_test sim_serve_test.cc)
target_link_libraries(e2e_sim_serve_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(e2e_sim_serve_test PRIVATE SV_CLI="$<TARGET_FILE:sonarvision>"
                           SV_DATA="${PROJECT_SOURCE_DIR}/data")
sv_target_defaults(e2e_sim_serve_test)
add_dependencies(e2e_sim_serve_test sonarvision)
sv_add_gtest_cases(e2e_sim_serve_test e2e_sim_serve SOURCE sim_serve_test.cc LABELS e2e TIMEOUT 120)

# Batch commands killed at random moments and resumed end with the uninterrupted run's bytes.
add_executable(e2e_resume_test resume_test.cc)
target_link_libraries(e2e_resume_test PRIVATE GTest::gtest_main)
target_compile_definitions(e2e_resume_test PRIVATE SV_CLI="$<TARGET_FILE:sonarvision>"
                           SV_DATA="${PROJECT_SOURCE_DIR}/data")
sv_target_defaults(e2e_resume_test)
add_dependencies(e2e_resume_test sonarvision)
sv_add_gtest_cases(e2e_resume_test e2e_resume SOURCE resume_test.cc LABELS e2e TIMEOUT 300)
