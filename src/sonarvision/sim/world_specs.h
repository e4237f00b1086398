#pragma once
// The registry of generated worlds behind `--world`: named built-in worlds ("builtin:NAME")
// and seeded families ("PREFIX:SEED"), each giving world-file YAML (docs/world-format.md).
// The simulator registers its own (the corridor, the office, "random:SEED"); each paper's
// harness registers the worlds of its experiments (the fusion paper's door corridors in
// nav/nav_worlds.cc, the recognition paper's arenas in shapes/shape_worlds.cc), so the loader
// knows no spec by name.
//
// The simulator's own are registered before the first lookup; a harness registers its worlds
// from one function (RegisterNavWorlds(), RegisterShapeWorlds()) that its own loaders call and
// that a program loading them by spec calls first (the CLI does at start).
//
// @code
//   RegisterWorldFamily(
//       {"maze:", "a seeded maze", [](std::uint64_t seed) { return MazeYaml(seed); }});
//   std::optional<std::string> yaml = GeneratedWorldYaml("maze:7");  // nullopt for a file path
// @endcode

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace sv {

/// A built-in world, spec "builtin:NAME".
struct NamedWorld {
  std::string name;
  std::string doc;  ///< one line for listings
  std::function<std::string()> yaml;
};

/// A family of generated worlds, spec "PREFIX:SEED" (the prefix ends with ':').
struct WorldFamily {
  std::string prefix;
  std::string doc;  ///< one line for listings
  std::function<std::string(std::uint64_t seed)> yaml;
};

/// Registers a world; returns true (for use in a namespace-scope initializer).
/// @throws std::logic_error if the name or prefix is taken.
bool RegisterBuiltinWorld(NamedWorld world);
bool RegisterWorldFamily(WorldFamily family);

/// The registered built-in world names and family prefixes, sorted.
std::vector<std::string> BuiltinWorldNames();
std::vector<std::string> WorldFamilyPrefixes();

/// The YAML of a registered spec; nullopt when `spec` names none of them (a file path).
/// @throws InputError for "builtin:" with an unknown name, or a family spec whose seed is not
/// a whole number.
std::optional<std::string> GeneratedWorldYaml(const std::string& spec);

/// The seed of a "PREFIX:SEED" world spec (`prefix` includes the colon); InputError naming
/// the spec unless SEED is a whole number.
std::uint64_t WorldSpecSeed(const std::string& spec, const std::string& prefix);

}  // namespace sv
