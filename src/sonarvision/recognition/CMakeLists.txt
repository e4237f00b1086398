sv_add_library(recognition SOURCES scenarios.cc
  PUBLIC_DEPS sonarvision::robot sonarvision::sonar sonarvision::vision sonarvision::core opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_objdetect)
sv_add_test(recognition scenarios DEPS sonarvision::shapes opencv_imgproc)
