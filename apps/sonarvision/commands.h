#pragma once
// Subcommand registration: each file adds its subcommands to the app and returns the action to
// run once parsing succeeded.

#include <CLI/CLI.hpp>
#include <functional>

namespace sv::cli {

using Action = std::function<int()>;

/// Registers `sim run` and `sim world`; sets *action when one of them is chosen.
void AddSimCommands(CLI::App& app, Action* action);
/// Registers `landmark detect` and `landmark eval`.
void AddLandmarkCommands(CLI::App& app, Action* action);
/// Registers `mlp cv`, `mlp train` and `mlp predict`.
void AddMlpCommands(CLI::App& app, Action* action);
/// Registers `experiment` and `experiment merge`.
void AddExperimentCommands(CLI::App& app, Action* action);
/// Registers `nav run|collect|train|eval`.
void AddNavCommands(CLI::App& app, Action* action);
/// Registers `shapes features` (and the recognition scenarios).
void AddShapesCommands(CLI::App& app, Action* action);
/// Registers `cascade samples|train|detect|eval`.
void AddCascadeCommands(CLI::App& app, Action* action);
/// Registers `robot run`.
void AddRobotCommands(CLI::App& app, Action* action);
/// Registers `log info` and `log replay`.
void AddLogCommands(CLI::App& app, Action* action);
/// Registers `demo`.
void AddDemoCommand(CLI::App& app, Action* action);

}  // namespace sv::cli
