#pragma once
// The parts the nav subcommands' files share.

#include <CLI/CLI.hpp>

#include "commands.h"
#include "sonarvision/nav/nav_run.h"

namespace sv::cli {

inline constexpr const char* kControllerHelp = "fusion, sonar-only, vision-only or teacher";
inline constexpr const char* kModelHelp = "Model file (default: data/models/nav-VARIANT.json)";
/// The trajectory pictures `nav eval` draws per scenario.
inline constexpr int kPicturesPerScenario = 3;

/// The sensor fault flags (--sonar-dropout, --hide, ...) on `c`.
void AddFaultOptions(CLI::App* c, NavFaults* f);
/// Registers `nav eval` under `nav` (cmd_nav_eval.cc).
void AddEvalCommand(CLI::App* nav, Action* action);

/// --edge-echoes on `c`.
void AddEdgeEchoesFlag(CLI::App* c, NavFaults* f);
/// Registers `nav figures` under `nav` (cmd_demo.cc: the demo's figures).
void AddNavFiguresCommand(CLI::App* nav, Action* action);
/// Registers `nav collect` and `nav train` under `nav`.
void AddNavTrainingCommands(CLI::App* nav, Action* action);

}  // namespace sv::cli
