#include "sonarvision/sim/world_specs.h"

#include <map>
#include <mutex>
#include <stdexcept>

#include "sonarvision/core/error.h"
#include "sonarvision/sim/builtin_worlds.h"

namespace sv {
namespace {

struct Registry {
  std::mutex mu;
  std::map<std::string, NamedWorld> named;
  std::map<std::string, WorldFamily> families;
};

Registry& TheRegistry() {
  static Registry r;
  return r;
}

// The simulator's own worlds, registered before the first lookup (a reference that also
// links them into every program that loads worlds).
void EnsureSimulatorWorlds() {
  [[maybe_unused]] static const bool once = (RegisterSimulatorWorlds(), true);
}

template <class Map>
std::vector<std::string> Keys(Map& m) {
  EnsureSimulatorWorlds();
  std::lock_guard<std::mutex> lock(TheRegistry().mu);
  std::vector<std::string> out;
  for (const auto& [k, v] : m) out.push_back(k);
  return out;
}

std::string Joined(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

}  // namespace

bool RegisterBuiltinWorld(NamedWorld world) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mu);
  const std::string name = world.name;
  if (!r.named.emplace(name, std::move(world)).second)
    throw std::logic_error("built-in world '" + name + "' registered twice");
  return true;
}

bool RegisterWorldFamily(WorldFamily family) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mu);
  const std::string prefix = family.prefix;
  if (prefix.empty() || prefix.back() != ':' || prefix == "builtin:")
    throw std::logic_error("world family prefix '" + prefix + "' must end with ':'");
  if (!r.families.emplace(prefix, std::move(family)).second)
    throw std::logic_error("world family '" + prefix + "' registered twice");
  return true;
}

std::vector<std::string> BuiltinWorldNames() { return Keys(TheRegistry().named); }
std::vector<std::string> WorldFamilyPrefixes() { return Keys(TheRegistry().families); }

std::optional<std::string> GeneratedWorldYaml(const std::string& spec) {
  EnsureSimulatorWorlds();
  Registry& r = TheRegistry();
  const std::size_t colon = spec.find(':');
  if (colon == std::string::npos) return std::nullopt;
  const std::string prefix = spec.substr(0, colon + 1);
  std::function<std::string()> make;
  {
    std::lock_guard<std::mutex> lock(r.mu);
    if (prefix == "builtin:") {
      const auto it = r.named.find(spec.substr(colon + 1));
      if (it != r.named.end()) make = it->second.yaml;
    } else if (const auto it = r.families.find(prefix); it != r.families.end()) {
      const std::uint64_t seed = WorldSpecSeed(spec, prefix);
      make = [f = it->second.yaml, seed] { return f(seed); };
    } else {
      return std::nullopt;
    }
  }
  if (!make)
    throw InputError("--world: unknown built-in world '" + spec.substr(colon + 1) +
                     "' (known: " + Joined(BuiltinWorldNames()) + ")");
  return make();
}

std::uint64_t WorldSpecSeed(const std::string& spec, const std::string& prefix) {
  const std::string s = spec.substr(prefix.size());
  std::size_t pos = 0;
  std::uint64_t seed = 0;
  try {
    seed = std::stoull(s, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (s.empty() || pos != s.size() || s[0] == '-')
    throw InputError("--world: '" + spec + "' needs a whole-number seed, e.g. " + prefix + "7");
  return seed;
}

}  // namespace sv
