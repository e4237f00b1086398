// sonarvision: one CLI with git-style subcommands. Thin: parse, call the library, print.

#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.h"
#include "sonarvision/core/error.h"
#include "sonarvision/core/version.h"
#include "sonarvision/nav/nav_worlds.h"
#include "sonarvision/shapes/shape_worlds.h"

int main(int argc, char** argv) {
  CLI::App app{"sonarvision: camera + sonar navigation and shape recognition for mobile robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("sonarvision ") + SONARVISION_VERSION);
  sv::cli::Action action;
  sv::RegisterNavWorlds();  // the papers' worlds, wherever a --world is taken
  sv::RegisterShapeWorlds();
  sv::cli::AddSimCommands(app, &action);
  sv::cli::AddLandmarkCommands(app, &action);
  sv::cli::AddMlpCommands(app, &action);
  sv::cli::AddExperimentCommands(app, &action);
  sv::cli::AddNavCommands(app, &action);
  sv::cli::AddShapesCommands(app, &action);
  sv::cli::AddCascadeCommands(app, &action);
  sv::cli::AddRobotCommands(app, &action);
  sv::cli::AddLogCommands(app, &action);
  sv::cli::AddDemoCommand(app, &action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return action ? action() : 0;
  } catch (const sv::InputError& e) {
    std::cerr << "sonarvision: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sonarvision: internal error: " << e.what() << "\n";
    return 3;
  }
}
