#pragma once
// `--profile NAME|FILE` and `--set KEY=VALUE` on every command that builds a controller, and
// the `nav profile show|diff` commands (fusion/profile.h holds the schema).

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "sonarvision/fusion/profile.h"
#include "sonarvision/nav/nav_eval.h"

namespace sv::cli {

struct ProfileOptions {
  std::string profile;            ///< empty: the default profile
  std::vector<std::string> sets;  ///< KEY=VALUE, in order
  /// The effective profile. @throws InputError naming the file/line or the --set text.
  ControllerProfile Resolve() const { return ResolveProfile(profile, sets); }
};

/// Adds --profile and --set to `app`, filling `options`.
void AddProfileOptions(CLI::App* app, ProfileOptions* options);
/// Prints a note on stderr for each field that changes the network's inputs where `profile`
/// differs from the one `controller`'s model was trained with.
void NoteInputMismatches(const NavController& controller, const ControllerProfile& profile);
/// Registers `nav profile show` and `nav profile diff` under `nav`.
void AddProfileCommands(CLI::App* nav, Action* action);

}  // namespace sv::cli
