add_executable(sonarvision main.cc cmd_sim.cc cmd_demo.cc cmd_landmark.cc cmd_landmark_floor.cc cmd_landmark_eval.cc cmd_mlp.cc cmd_experiment.cc cmd_nav.cc cmd_nav_eval.cc shard_options.cc cmd_nav_train.cc cmd_shapes.cc cmd_shapes_scenario.cc cmd_cascade.cc sim_session.cc sim_serve.cc cmd_robot.cc cmd_log.cc profile_options.cc)
target_link_libraries(sonarvision PRIVATE sonarvision::sim sonarvision::fusion sonarvision::nav sonarvision::viz sonarvision::vision sonarvision::eval sonarvision::shapes sonarvision::sim_server sonarvision::onboard sonarvision::drivers sonarvision::live opencv_objdetect opencv_imgcodecs opencv_core
                      nlohmann_json::nlohmann_json)
sv_target_defaults(sonarvision)
set_target_properties(sonarvision PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# Every file of the CLI parses CLI11, nlohmann::json and OpenCV's headers; compiled in batches
# (unity build) they are parsed and their templates instantiated once per batch instead of
# once per file (docs/testing.md has what it saves). The files' own helpers are named apart.
set_target_properties(sonarvision PROPERTIES UNITY_BUILD ${SONARVISION_UNITY_BUILD}
                                             UNITY_BUILD_BATCH_SIZE 10)
