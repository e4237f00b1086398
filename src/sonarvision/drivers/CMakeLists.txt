sv_add_library(drivers SOURCES byte_stream.cc arcos.cc camera_source.cc event_log.cc pioneer.cc mjpeg.cc nxt_protocol.cc nxt_driver.cc
  PUBLIC_DEPS sonarvision::robot sonarvision::core
  PRIVATE_DEPS sonarvision::sonar Threads::Threads opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
target_include_directories(sonarvision_drivers SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
sv_add_test(drivers arcos)
sv_add_test(drivers byte_stream DEPS Threads::Threads)
sv_add_test(drivers camera_source DEPS opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
sv_add_test(drivers pioneer DEPS Threads::Threads)
sv_add_test(drivers mjpeg DEPS Threads::Threads opencv_core opencv_imgcodecs)
sv_add_test(drivers nxt_protocol)
