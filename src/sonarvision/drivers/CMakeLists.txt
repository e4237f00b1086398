sv_add_library(drivers SOURCES byte_stream.cc arcos.cc PUBLIC_DEPS sonarvision::robot sonarvision::core)
sv_add_test(drivers arcos)
sv_add_test(drivers byte_stream DEPS Threads::Threads)
