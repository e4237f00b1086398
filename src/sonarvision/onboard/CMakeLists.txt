# What runs on board a real robot: `robot run`'s loop over a Pioneer link, with its log and
# metrics. No simulator code (the suite's module_graph test checks it).
sv_add_library(onboard SOURCES robot_run.cc
  PUBLIC_DEPS sonarvision::fusion sonarvision::log sonarvision::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS sonarvision::drivers Threads::Threads)
