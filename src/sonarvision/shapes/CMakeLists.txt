sv_add_library(shapes
  SOURCES shape_worlds.cc shape_runs.cc cascade_samples.cc cascade_files.cc cascade_eval.cc photo_features.cc
          scenario_set.cc paper_tables.cc
  PUBLIC_DEPS sonarvision::sim sonarvision::recognition sonarvision::nn sonarvision::eval
              sonarvision::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS sonarvision::viz Threads::Threads opencv_imgproc opencv_imgcodecs opencv_objdetect)
sv_add_test(shapes shape_runs COST 64)
sv_add_test(shapes cascade_eval DEPS opencv_imgproc)
sv_add_test(shapes paper_tables)
sv_add_test(shapes cascade_files DEPS opencv_imgproc opencv_imgcodecs)
sv_add_test(shapes photo_features DEPS opencv_imgproc opencv_imgcodecs)
sv_add_test(shapes scenario_set)
