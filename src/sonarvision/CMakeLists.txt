# Modules, in dependency order: core <- {robot, sonar, vision, nn, eval} <- {sim, fusion,
# recognition} <- log (run logs, after fusion) <- {nav (where the simulator meets the fusion controller), shapes (where it
# meets the recognition scenarios)} <- viz <- apps.
add_subdirectory(core)
add_subdirectory(robot)
add_subdirectory(sonar)
add_subdirectory(vision)
add_subdirectory(nn)
add_subdirectory(eval)
add_subdirectory(sim)
add_subdirectory(fusion)
add_subdirectory(log)
add_subdirectory(recognition)
add_subdirectory(drivers)
add_subdirectory(nav)
add_subdirectory(shapes)
add_subdirectory(sim_server)
add_subdirectory(viz)
