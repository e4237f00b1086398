#pragma once
// Batch work split over machines. A batch command's work is a numbered list of units (runs,
// cross-validation runs, scenarios); `--shard I/N` runs the units k with k mod N == I. A shard
// writes a partial result: a directory with partial.json (what it covers: command, profile,
// seed, shard, the code's version and the rest of the settings) and units/NNNNNNNN.json, one
// file per finished unit, each written atomically. A shard started again on its directory does
// only the units it lacks (resume). Merging checks that the partials belong together (same
// header but the shard, every shard once, every unit present) and hands back the units in
// order, from which the command writes exactly what the unsharded run writes.
//
// @code
//   PartialHeader h{"nav eval", profile_hash, seed, settings_json, ShardSpec::Parse("1/4")};
//   PartialStore store("part-1", h, unit_count);
//   for (std::size_t k : store.Pending()) store.Write(k, RunUnit(k));
//   // later, on one machine:
//   std::vector<nlohmann::json> units = MergePartials({"part-0", ..., "part-3"}, h, unit_count);
// @endcode

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sv {

/// Shard `index` of `count`: the units k with k mod count == index.
struct ShardSpec {
  int index = 0, count = 1;
  /// "I/N" with 0 <= I < N <= 100000; an InputError naming `flag` otherwise.
  static ShardSpec Parse(const std::string& text, const std::string& flag = "--shard");
  bool Owns(std::size_t unit) const {
    return static_cast<int>(unit % static_cast<std::size_t>(count)) == index;
  }
  std::string Text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

/// What a partial result covers. Two partials belong together when every field but
/// `shard.index` is equal.
struct PartialHeader {
  std::string command;     ///< e.g. "nav eval"
  std::string profile;     ///< the profile's identity (a hash of its JSON), "" if none
  std::uint64_t seed = 0;  ///< the run's first seed
  nlohmann::json settings = nlohmann::json::object();  ///< every other setting that changes results
  ShardSpec shard;
  std::string version;  ///< the code's version (sonarvision/core/version.h); set by the store
};

/// partial.json's text for `header` with `units` units in all.
std::string PartialHeaderJson(const PartialHeader& header, std::size_t units);

/// A shard's partial result on disk. The constructor creates `dir` (and partial.json) or, when
/// it holds a partial already, checks that it is one of the same header and unit count: an
/// InputError naming the directory and the differing field otherwise.
class PartialStore {
 public:
  PartialStore(std::filesystem::path dir, PartialHeader header, std::size_t units);
  /// The shard's units whose file is missing or unreadable, in order.
  std::vector<std::size_t> Pending() const;
  /// The number of the shard's units in all.
  std::size_t OwnedCount() const;
  /// Writes unit `unit`'s result atomically (safe from several threads).
  void Write(std::size_t unit, const nlohmann::json& result) const;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  PartialHeader header_;
  std::size_t units_;
};

/// The file of unit `unit` in a partial directory.
std::filesystem::path PartialUnitPath(const std::filesystem::path& dir, std::size_t unit);

/// Reads the partials in `dirs`, checks that each belongs to `expected` (all fields but the
/// shard), that their shards are 0..N-1 of one N, each once, and that each holds all its
/// units; returns the `units` results in unit order. Any failure: an InputError of one line
/// naming the directory (or directories) and the reason.
std::vector<nlohmann::json> MergePartials(const std::vector<std::filesystem::path>& dirs,
                                          const PartialHeader& expected, std::size_t units);

/// MergePartials for work that ends when its results are enough (a collection that stops once
/// it holds its samples): checks the partials as MergePartials does, with `units` the most the
/// work may take, then hands `take` units 0, 1, ... in order while it returns true. Returns the
/// number of units taken. A unit missing before `take` had enough: an InputError naming its
/// directory, shard and number, followed by `missing_hint(unit)`.
std::size_t MergePartialsWhile(const std::vector<std::filesystem::path>& dirs,
                               const PartialHeader& expected, std::size_t units,
                               const std::function<bool(std::size_t, const nlohmann::json&)>& take,
                               const std::function<std::string(std::size_t)>& missing_hint);

/// The shards found for one merge, by index: each of one count, each once, and at the end all
/// of 0..N-1. Errors are InputErrors of one line naming the directories.
class ShardSet {
 public:
  /// Records that `dir` holds shard `s`: an error if its count differs from the first's or
  /// another directory holds the same shard.
  void Add(const ShardSpec& s, const std::filesystem::path& dir);
  /// The directories by shard index; "`what`: shard(s) ... missing" if any index is absent.
  const std::map<int, std::filesystem::path>& Complete(const std::string& what) const;

 private:
  std::map<int, std::filesystem::path> by_index_;
  int count_ = 0;
  std::filesystem::path first_;
};

/// A short stable identity of a JSON value (FNV-1a of its dump, 16 hex digits).
std::string JsonDigest(const nlohmann::json& value);

}  // namespace sv
