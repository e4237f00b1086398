sv_add_library(robot SOURCES robot.cc PUBLIC_DEPS sonarvision::core)
sv_add_test(robot robot)
