sv_add_library(fusion
  SOURCES wander.cc observation.cc processors.cc fusion_processor.cc teacher.cc mlp_policy.cc
          realtime.cc profile.cc safety_layer.cc controller.cc
  PUBLIC_DEPS sonarvision::robot sonarvision::sonar sonarvision::vision sonarvision::nn
              sonarvision::core Threads::Threads
  PRIVATE_DEPS nlohmann_json::nlohmann_json yaml-cpp)
sv_add_test(fusion wander)
sv_add_test(fusion mailbox DEPS Threads::Threads)
sv_add_test(fusion observation)
sv_add_test(fusion processors DEPS sonarvision::nav opencv_imgproc)
sv_add_test(fusion fusion_processor)
sv_add_test(fusion safety_layer)
sv_add_test(fusion teacher)
sv_add_test(fusion mlp_policy)
sv_add_test(fusion realtime DEPS Threads::Threads)
sv_add_test(fusion profile)
