# Run logs: the MCAP writer and reader, and the channels and schemas of sonarvision's runs
# (profiles json and ros2). Independent of the simulator: nav converts a World to a RunLogScene.
sv_add_library(log SOURCES mcap_writer.cc mcap_reader.cc run_channels.cc run_json.cc run_json_scene.cc run_ros2.cc
  ros2_msgs.cc run_log.cc run_log_read.cc
  PUBLIC_DEPS sonarvision::fusion sonarvision::sonar sonarvision::robot sonarvision::core
  PRIVATE_DEPS PkgConfig::DEFLATE PkgConfig::ZSTD nlohmann_json::nlohmann_json opencv_core
               opencv_imgcodecs Threads::Threads)
sv_add_test(log mcap)
sv_add_test(log run_log DEPS nlohmann_json::nlohmann_json)
