#pragma once
// The parts the nav subcommands' files share.

#include <CLI/CLI.hpp>

#include "commands.h"
#include "sonarvision/nav/nav_run.h"

namespace sv::cli {

/// --edge-echoes on `c`.
void AddEdgeEchoesFlag(CLI::App* c, NavFaults* f);
/// Registers `nav figures` under `nav` (cmd_demo.cc: the demo's figures).
void AddNavFiguresCommand(CLI::App* nav, Action* action);
/// Registers `nav collect` and `nav train` under `nav`.
void AddNavTrainingCommands(CLI::App* nav, Action* action);

}  // namespace sv::cli
