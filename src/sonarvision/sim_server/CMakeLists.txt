# The simulator as an ARCOS server: the one target where drivers meets sim.
sv_add_library(sim_server SOURCES arcos_server.cc nxt_brick.cc
  PUBLIC_DEPS sonarvision::drivers sonarvision::sim sonarvision::core)
sv_add_test(sim_server arcos_server DEPS sonarvision::nav Threads::Threads COST 16)
sv_add_test(sim_server nxt_brick DEPS sonarvision::shapes Threads::Threads)
sv_add_test(sim_server arcos_sim_commands DEPS sonarvision::nav Threads::Threads)
sv_add_test(sim_server arcos_robots DEPS sonarvision::nav Threads::Threads)
sv_add_test(sim_server nxt_link DEPS sonarvision::shapes Threads::Threads)
