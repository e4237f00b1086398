#pragma once
// `--shard I/N` and `--merge DIR...` on the batch commands (core/shard.h): with --shard the
// command runs its share of the units into --out as a partial result (resumed when started
// again); with --merge, given the same flags, it joins the partials into --out, writing what
// the command writes unsharded.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sonarvision/core/shard.h"

namespace sv::cli {

struct ShardOptions {
  std::string shard;               ///< "I/N"; empty: not sharded
  std::vector<std::string> merge;  ///< partial directories; empty: not merging
  ShardSpec Spec() const { return ShardSpec::Parse(shard); }
  std::vector<std::filesystem::path> Dirs() const { return {merge.begin(), merge.end()}; }
};

/// Adds --shard and --merge (mutually exclusive) to `app`.
void AddShardOptions(CLI::App* app, ShardOptions* options);

/// The settings a partial's header records: each option of `app` with its value as given (or
/// its default), but those that do not change the results (--shard, --merge, --out, --jobs,
/// --json, --log, --help).
nlohmann::json ShardSettings(const CLI::App* app);

}  // namespace sv::cli
