sv_add_library(nav SOURCES nav_worlds.cc landmark_eval.cc nav_run.cc nav_eval.cc realtime_run.cc sim_robot.cc run_log_world.cc nav_outputs.cc nav_shard.cc
  PUBLIC_DEPS sonarvision::sim sonarvision::fusion sonarvision::nn sonarvision::log sonarvision::viz sonarvision::core
              nlohmann_json::nlohmann_json
  PRIVATE_DEPS opencv_core opencv_imgcodecs Threads::Threads)
sv_add_test(nav nav_worlds)
sv_add_test(nav nav_run COST 36)
sv_add_test(nav realtime_run COST 30)
sv_add_test(nav sim_robot)
sv_add_test(nav run_log_world)
sv_add_test(nav landmark_eval)
