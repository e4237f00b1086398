sv_add_library(fusion SOURCES wander.cc PUBLIC_DEPS sonarvision::robot sonarvision::core)
sv_add_test(fusion wander)
