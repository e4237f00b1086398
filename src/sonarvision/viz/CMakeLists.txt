sv_add_library(viz SOURCES trajectory.cc image_png.cc plot.cc cairo_io.cc PUBLIC_DEPS sonarvision::sim PRIVATE_DEPS PkgConfig::CAIRO)
sv_add_test(viz trajectory DEPS opencv_core opencv_imgcodecs sonarvision::sim)
