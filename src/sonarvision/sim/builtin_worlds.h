#pragma once
// The built-in worlds behind `--world builtin:NAME`, as world-file YAML text
// (docs/world-format.md): the corridor, with and without its landmark, and the office floor.
// The door worlds come from nav_worlds.h; WorldYamlFor() (world_io.h) picks between them.
#include <string>

namespace sv {
/// YAML text of built-in world `name`, or "" if there is none.
std::string BuiltinWorldYaml(const std::string& name);
}  // namespace sv
