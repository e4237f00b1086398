# The live view: a Foxglove WebSocket server (Boost.Beast, in live_server.cc alone) streaming a
# run's channels as the log module defines them. Independent of the simulator.
sv_add_library(live SOURCES foxglove_protocol.cc listen_address.cc live_server.cc
  PUBLIC_DEPS sonarvision::log sonarvision::core
  PRIVATE_DEPS Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
sv_add_test(live foxglove_protocol)
sv_add_test(live live_server DEPS Boost::headers)
# Its classes hold types of its anonymous namespace: compiled alone, not in a unity batch
# (GCC's -Wsubobject-linkage treats a batch's included files as headers).
set_source_files_properties(live_server.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
