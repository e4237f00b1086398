sv_add_library(eval SOURCES arff.cc evaluation.cc cv.cc stats.cc mlp_cv.cc
  PUBLIC_DEPS sonarvision::nn sonarvision::core)
sv_add_test(eval arff)
sv_add_test(eval evaluation)
