sv_add_library(sim
  SOURCES world_io.cc aria_map.cc world_specs.cc builtin_worlds.cc occupancy_grid.cc segment_grid.cc point_grid.cc
          sonar_model.cc kinematics.cc robot_body.cc simulator.cc runner.cc camera.cc webcam.cc nxt_sim.cc
  PUBLIC_DEPS sonarvision::robot sonarvision::sonar sonarvision::core
  PRIVATE_DEPS yaml-cpp opencv_core opencv_imgcodecs)
sv_add_test(sim world_io DEPS opencv_core opencv_imgcodecs)
sv_add_test(sim aria_map)
sv_add_test(sim occupancy_grid)
sv_add_test(sim segment_grid)
sv_add_test(sim point_grid)
sv_add_test(sim kinematics)
sv_add_test(sim sonar_model)
sv_add_test(sim simulator)
sv_add_test(sim robot_body)
sv_add_test(sim runner)
sv_add_test(sim camera)
sv_add_test(sim webcam)
sv_add_test(sim nxt_sim DEPS sonarvision::shapes opencv_core opencv_imgcodecs)
