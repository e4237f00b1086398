#pragma once
#include <string>

namespace sv {
/// YAML text of built-in world `name`, or "" if there is none.
std::string BuiltinWorldYaml(const std::string& name);
}  // namespace sv
