sv_add_library(eval SOURCES arff.cc evaluation.cc cv.cc stats.cc mlp_cv.cc experiment.cc
  experiment_report.cc weka_report.cc predictions.cc
  PUBLIC_DEPS sonarvision::nn sonarvision::core PRIVATE_DEPS nlohmann_json::nlohmann_json Threads::Threads)
sv_add_test(eval arff)
sv_add_test(eval evaluation)
sv_add_test(eval experiment DEPS Threads::Threads)
sv_add_test(eval weka_report DEPS nlohmann_json::nlohmann_json)
sv_add_test(eval predictions DEPS nlohmann_json::nlohmann_json)
