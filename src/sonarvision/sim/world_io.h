#pragma once
// Reading worlds. Every problem is one InputError line: "file:line:column: where: rule".

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "sonarvision/sim/world.h"
#include "sonarvision/sim/world_specs.h"

namespace sv {

/// Loads `spec`: a registered generated world (world_specs.h: "builtin:NAME", "random:SEED",
/// the papers' families), a path to an ARIA/MobileSim map ending in ".map" (aria_map.h) or a
/// path to a YAML world file.
World LoadWorld(const std::string& spec);

/// Parses world YAML. `filename` is used in messages; relative paths (e.g. the map) resolve
/// against `base_dir`.
World ParseWorldYaml(std::string_view yaml, const std::string& filename,
                     const std::filesystem::path& base_dir);

/// The YAML text of a world spec (what LoadWorld parses for it; for a .map, its walls, boxes
/// and robot start, see AriaMapToYaml).
std::string WorldYamlFor(const std::string& spec);

/// YAML of a random corridor world: width, door width and position, landmark presence and
/// obstacles vary with the seed.
std::string RandomWorldYaml(std::uint64_t seed);

}  // namespace sv
