#include "sonarvision/core/shard.h"

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/core/version.h"

namespace sv {

ShardSpec ShardSpec::Parse(const std::string& text, const std::string& flag) {
  const auto slash = text.find('/');
  ShardSpec s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument(text);
    std::size_t p1 = 0, p2 = 0;
    s.index = std::stoi(text.substr(0, slash), &p1);
    s.count = std::stoi(text.substr(slash + 1), &p2);
    if (p1 != slash || p2 != text.size() - slash - 1) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    throw InputError(flag + ": expected I/N, got '" + text + "'");
  }
  if (s.count < 1 || s.count > 100000 || s.index < 0 || s.index >= s.count) {
    throw InputError(flag + ": expected I/N with 0 <= I < N <= 100000, got '" + text + "'");
  }
  return s;
}

namespace {

constexpr const char* kFormat = "sonarvision-partial";

nlohmann::json HeaderJson(const PartialHeader& h, std::size_t units) {
  return {{"format", kFormat},       {"command", h.command},
          {"version", h.version},    {"profile", h.profile},
          {"seed", h.seed},          {"units", units},
          {"shard", h.shard.Text()}, {"shard_count", h.shard.count},
          {"settings", h.settings}};
}

bool ReadJsonFile(const std::filesystem::path& p, nlohmann::json* j) {
  std::ifstream in(p);
  if (!in) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    *j = nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::exception&) {
    return false;
  }
  return true;
}

std::string Shown(const nlohmann::json& v) {
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

// The first field (in a fixed order, then the settings' keys) where `found` differs from
// `want`, as "FIELD is X, not Y"; "" when they belong together. The shard's index is ignored;
// its count is compared unless `ignore_count`.
std::string Difference(const nlohmann::json& found, const nlohmann::json& want, bool ignore_count) {
  for (const char* f :
       {"format", "command", "version", "profile", "seed", "units", "shard_count"}) {
    if (ignore_count && std::string(f) == "shard_count") continue;
    if (!found.contains(f)) return std::string("field '") + f + "' is missing";
    if (found[f] != want[f])
      return std::string(f) + " is " + Shown(found[f]) + ", not " + Shown(want[f]);
  }
  const nlohmann::json& fs = found.contains("settings") ? found["settings"] : nlohmann::json();
  const nlohmann::json& ws = want["settings"];
  for (auto it = ws.begin(); it != ws.end(); ++it) {
    if (!fs.is_object() || !fs.contains(it.key())) return "setting '" + it.key() + "' is missing";
    if (fs[it.key()] != *it)
      return "setting '" + it.key() + "' is " + Shown(fs[it.key()]) + ", not " + Shown(*it);
  }
  if (fs.is_object()) {
    for (auto it = fs.begin(); it != fs.end(); ++it)
      if (!ws.contains(it.key())) return "setting '" + it.key() + "' is unexpected";
  }
  return "";
}

PartialHeader Stamped(PartialHeader h) {
  h.version = kVersion;
  return h;
}

}  // namespace

std::string PartialHeaderJson(const PartialHeader& header, std::size_t units) {
  return HeaderJson(header, units).dump(2) + "\n";
}

std::filesystem::path PartialUnitPath(const std::filesystem::path& dir, std::size_t unit) {
  char name[32];
  std::snprintf(name, sizeof name, "%08zu.json", unit);
  return dir / "units" / name;
}

PartialStore::PartialStore(std::filesystem::path dir, PartialHeader header, std::size_t units)
    : dir_(std::move(dir)), header_(Stamped(std::move(header))), units_(units) {
  const nlohmann::json want = HeaderJson(header_, units_);
  const std::filesystem::path file = dir_ / "partial.json";
  nlohmann::json found;
  if (std::filesystem::exists(file)) {
    if (!ReadJsonFile(file, &found))
      throw InputError(file.string() + ": unreadable partial description");
    std::string why = Difference(found, want, false);
    if (why.empty() && found.value("shard", "") != want["shard"])
      why = "shard is " + Shown(found["shard"]) + ", not " + Shown(want["shard"]);
    if (!why.empty())
      throw InputError(dir_.string() + ": holds a partial of other work (" + why + ")");
  }
  std::error_code ec;
  std::filesystem::create_directories(dir_ / "units", ec);
  if (ec) throw InputError(dir_.string() + ": cannot create directory: " + ec.message());
  if (found.is_null()) WriteFileAtomic(file, want.dump(2) + "\n");
}

std::vector<std::size_t> PartialStore::Pending() const {
  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < units_; ++k) {
    nlohmann::json j;
    if (header_.shard.Owns(k) && !ReadJsonFile(PartialUnitPath(dir_, k), &j)) todo.push_back(k);
  }
  return todo;
}

std::size_t PartialStore::OwnedCount() const {
  std::size_t n = 0;
  for (std::size_t k = 0; k < units_; ++k) n += header_.shard.Owns(k) ? 1 : 0;
  return n;
}

void PartialStore::Write(std::size_t unit, const nlohmann::json& result) const {
  WriteFileAtomic(PartialUnitPath(dir_, unit), result.dump() + "\n");
}

void ShardSet::Add(const ShardSpec& s, const std::filesystem::path& dir) {
  if (count_ == 0) {
    count_ = s.count;
    first_ = dir;
  } else if (s.count != count_) {
    throw InputError(dir.string() + " and " + first_.string() + ": shards of " +
                     std::to_string(s.count) + " and of " + std::to_string(count_));
  }
  const auto [at, added] = by_index_.emplace(s.index, dir);
  if (!added) {
    throw InputError(at->second.string() + " and " + dir.string() + ": both are shard " + s.Text());
  }
}

const std::map<int, std::filesystem::path>& ShardSet::Complete(const std::string& what) const {
  std::string missing;
  for (int i = 0; i < count_; ++i) {
    if (!by_index_.count(i)) missing += (missing.empty() ? "" : ", ") + ShardSpec{i, count_}.Text();
  }
  if (!missing.empty()) throw InputError(what + ": shard(s) " + missing + " missing");
  return by_index_;
}

namespace {

// partial.json of each directory, checked against `want` (but the shard); the shards by index.
std::map<int, std::filesystem::path> CheckHeaders(const std::vector<std::filesystem::path>& dirs,
                                                  const nlohmann::json& want) {
  ShardSet shards;
  for (const auto& d : dirs) {
    nlohmann::json h;
    if (!ReadJsonFile(d / "partial.json", &h))
      throw InputError(d.string() + ": not a partial result (no readable partial.json)");
    const std::string why = Difference(h, want, true);
    if (!why.empty())
      throw InputError(d.string() + ": does not belong to this merge (" + why + ")");
    shards.Add(ShardSpec::Parse(h.value("shard", ""), (d / "partial.json").string()), d);
  }
  return shards.Complete("merge");
}

}  // namespace

std::vector<nlohmann::json> MergePartials(const std::vector<std::filesystem::path>& dirs,
                                          const PartialHeader& expected, std::size_t units) {
  if (dirs.empty()) throw InputError("merge: give at least one partial directory");
  const auto by_index = CheckHeaders(dirs, HeaderJson(Stamped(expected), units));
  const int count = static_cast<int>(by_index.size());
  std::vector<nlohmann::json> out(units);
  for (std::size_t k = 0; k < units; ++k) {
    const std::filesystem::path& d =
        by_index.at(static_cast<int>(k % static_cast<std::size_t>(count)));
    if (!ReadJsonFile(PartialUnitPath(d, k), &out[k]))
      throw InputError(d.string() + ": unit " + std::to_string(k) +
                       " is missing (run its shard again to finish it)");
  }
  return out;
}

std::size_t MergePartialsWhile(const std::vector<std::filesystem::path>& dirs,
                               const PartialHeader& expected, std::size_t units,
                               const std::function<bool(std::size_t, const nlohmann::json&)>& take,
                               const std::function<std::string(std::size_t)>& missing_hint) {
  if (dirs.empty()) throw InputError("merge: give at least one partial directory");
  const auto by_index = CheckHeaders(dirs, HeaderJson(Stamped(expected), units));
  const std::size_t count = by_index.size();
  for (std::size_t k = 0; k < units; ++k) {
    const ShardSpec shard{static_cast<int>(k % count), static_cast<int>(count)};
    const std::filesystem::path& d = by_index.at(shard.index);
    nlohmann::json unit;
    if (!ReadJsonFile(PartialUnitPath(d, k), &unit))
      throw InputError(d.string() + ": unit " + std::to_string(k) + " is missing (shard " +
                       shard.Text() + ")" + (missing_hint ? missing_hint(k) : ""));
    if (!take(k, unit)) return k + 1;
  }
  return units;
}

std::string JsonDigest(const nlohmann::json& value) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : value.dump()) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace sv
