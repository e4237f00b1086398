sv_add_library(shapes SOURCES shape_runs.cc cascade_samples.cc
  PUBLIC_DEPS sonarvision::sim sonarvision::recognition sonarvision::nn sonarvision::core
              nlohmann_json::nlohmann_json
  PRIVATE_DEPS Threads::Threads opencv_imgproc)
sv_add_test(shapes shape_runs)
