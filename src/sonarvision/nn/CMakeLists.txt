sv_add_library(nn SOURCES mlp.cc fast_mlp.cc PUBLIC_DEPS sonarvision::core PRIVATE_DEPS nlohmann_json::nlohmann_json)
sv_add_test(nn mlp)
sv_add_test(nn fast_mlp)
