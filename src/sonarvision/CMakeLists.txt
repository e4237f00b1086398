# Modules, in dependency order: core <- {robot, sonar, vision, nn, eval} <- {sim, fusion} <- nav
# (where the simulator meets the fusion controller) <- viz <- apps.
add_subdirectory(core)
add_subdirectory(robot)
add_subdirectory(sonar)
add_subdirectory(vision)
add_subdirectory(nn)
add_subdirectory(eval)
add_subdirectory(sim)
add_subdirectory(fusion)
add_subdirectory(nav)
add_subdirectory(viz)
