# Modules, in dependency order: core <- {robot, sonar} <- {sim, fusion} <- viz <- apps.
add_subdirectory(core)
add_subdirectory(robot)
add_subdirectory(sonar)
add_subdirectory(vision)
add_subdirectory(sim)
add_subdirectory(fusion)
add_subdirectory(viz)
