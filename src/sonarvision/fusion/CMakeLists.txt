sv_add_library(fusion SOURCES wander.cc PUBLIC_DEPS sonarvision::robot sonarvision::core)
sv_add_test(fusion wander)
sv_add_test(fusion mailbox DEPS Threads::Threads)
