sv_add_library(sonar SOURCES ring.cc filter.cc outline_scan.cc PUBLIC_DEPS sonarvision::robot sonarvision::core)
sv_add_test(sonar ring)
sv_add_test(sonar filter)
sv_add_test(sonar outline_scan)
