# End-to-end tests: run the sonarvision CLI on small built-in worlds.
add_executable(e2e_cli_test cli_test.cc)
target_link_libraries(e2e_cli_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main
                      opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(e2e_cli_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(e2e_cli_test PRIVATE SV_CLI="$<TARGET_FILE:sonarvision>"
                           SV_DATA="${PROJECT_SOURCE_DIR}/data")
sv_target_defaults(e2e_cli_test)
add_dependencies(e2e_cli_test sonarvision)
add_test(NAME e2e_cli_test COMMAND e2e_cli_test)
set_tests_properties(e2e_cli_test PROPERTIES LABELS "e2e" TIMEOUT 600)

# Controller profiles, and the default results kept bit for bit (tests/golden/).
add_executable(e2e_profile_test profile_test.cc)
target_link_libraries(e2e_profile_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(e2e_profile_test PRIVATE SV_CLI="$<TARGET_FILE:sonarvision>"
                           SV_DATA="${PROJECT_SOURCE_DIR}/data"
                           SV_GOLDEN="${PROJECT_SOURCE_DIR}/tests/golden")
sv_target_defaults(e2e_profile_test)
add_dependencies(e2e_profile_test sonarvision)
foreach(case ShowDiffAndTheShippedOnes BadProfilesAndSettingsAreLocatedOneLineErrors
             TheRemovedExperimentsHaveNoOptions DefaultResultsAreTheGoldenOnes)
  add_test(NAME e2e_profile_${case} COMMAND e2e_profile_test --gtest_filter=Profiles.${case})
  set_tests_properties(e2e_profile_${case} PROPERTIES LABELS "e2e" TIMEOUT 300)
endforeach()

# robot run against sim serve: real links, real time (each corridor run takes ~17 s of wall
# time, so the cases are separate ctest entries that run side by side).
add_executable(e2e_robot_test robot_test.cc)
target_link_libraries(e2e_robot_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(e2e_robot_test PRIVATE SV_CLI="$<TARGET_FILE:sonarvision>"
                           SV_MCAP_CHECK="${PROJECT_SOURCE_DIR}/tests/mcap/check_mcap.mjs")
sv_target_defaults(e2e_robot_test)
add_dependencies(e2e_robot_test sonarvision)
foreach(case CorridorThroughTcp CorridorThroughAPseudoTerminal
             TheFusionControllerPassesTheDoorInVirtualTime AServerThatDiesIsAFaultAndTheRunIsKept
             AServerThatStallsIsAFaultWithinTwoSecondsAndTheRunIsKept TwoRobotsOnTwoPorts
             BadLinksAreClearErrors)
  add_test(NAME e2e_robot_${case} COMMAND e2e_robot_test --gtest_filter=RobotRun.${case})
  set_tests_properties(e2e_robot_${case} PROPERTIES LABELS "e2e" TIMEOUT 300)
endforeach()

# MCAP logs, read back by Foxglove's @mcap/core (installed by scripts/test.sh) and by `log`.
add_executable(e2e_log_test log_test.cc)
target_link_libraries(e2e_log_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(e2e_log_test PRIVATE SV_CLI="$<TARGET_FILE:sonarvision>"
                           SV_MCAP_CHECK="${PROJECT_SOURCE_DIR}/tests/mcap/check_mcap.mjs")
sv_target_defaults(e2e_log_test)
add_dependencies(e2e_log_test sonarvision)
add_test(NAME e2e_log_test COMMAND e2e_log_test)
set_tests_properties(e2e_log_test PROPERTIES LABELS "e2e" TIMEOUT 300)

# The ROS 1 node on loopback (SONARVISION_ROS=ON): a master, the node, rostopic and rosbag.
if(SONARVISION_ROS)
  add_executable(e2e_ros_test ros_test.cc)
  target_link_libraries(e2e_ros_test PRIVATE yaml-cpp GTest::gtest_main)
  target_compile_definitions(e2e_ros_test PRIVATE SV_ROS_NODE="$<TARGET_FILE:sonarvision_ros_node>"
                             SV_CLI="$<TARGET_FILE:sonarvision>")
  sv_target_defaults(e2e_ros_test)
  add_dependencies(e2e_ros_test sonarvision_ros_node)
  foreach(case PublishesAtItsRatesATwistMovesItAndTheBagReadsBack
               TheFusionControllerDrivesAndSaysWhatItDecided BadSetupsAreOneLineErrors)
    add_test(NAME e2e_ros_${case} COMMAND e2e_ros_test --gtest_filter=RosNode.${case})
    set_tests_properties(e2e_ros_${case} PROPERTIES LABELS "e2e;ros" TIMEOUT 300)
  endforeach()
endif()

# The golden cases (tests/golden/cases.txt): every output file of small runs of each command
# compared by SHA-256 with what the code gave before (scripts/golden.py).
file(STRINGS ${PROJECT_SOURCE_DIR}/tests/golden/cases.txt golden_lines REGEX "^[a-z]")
foreach(line ${golden_lines})
  string(REGEX REPLACE " *\\|.*" "" case "${line}")
  add_test(NAME golden_${case}
           COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/golden.py $<TARGET_FILE:sonarvision> check ${case})
  set_tests_properties(golden_${case} PROPERTIES LABELS "e2e" TIMEOUT 300)
endforeach()

# The docs check (scripts/check_docs.py): no development-process wording in tracked files, no
# dangling reference to a doc, data file or script in the docs, README and comments.
add_test(NAME docs_check COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_docs.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_check PROPERTIES LABELS "e2e" TIMEOUT 60)

# The code's layout: no function over 80 lines beyond the ones still to split (the number only
# goes down), and no file of the CLI's folder over 250 lines (scripts/function_lengths.py).
add_test(NAME code_layout
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/function_lengths.py --allow 14
                 --max-file-lines apps/sonarvision=250 src apps
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(code_layout PROPERTIES LABELS "e2e" TIMEOUT 60)
