#include "shard_options.h"

#include <set>

namespace sv::cli {

void AddShardOptions(CLI::App* app, ShardOptions* o) {
  CLI::Option* shard = app->add_option(
      "--shard", o->shard,
      "Run only shard I of N (the units k with k mod N = I) into --out as a partial result; "
      "started again, it does only the units it lacks");
  CLI::Option* merge = app->add_option(
      "--merge", o->merge,
      "Join these partial directories (from --shard, with the same flags) into --out");
  shard->excludes(merge);
}

nlohmann::json ShardSettings(const CLI::App* app) {
  static const std::set<std::string> kIgnored = {"--shard", "--merge", "--out", "--jobs",
                                                 "--json",  "--log",   "--help"};
  nlohmann::json j = nlohmann::json::object();
  for (const CLI::Option* opt : app->get_options()) {
    const std::string name = opt->get_name();
    if (name.empty() || kIgnored.count(name)) continue;
    if (opt->count() > 0) {
      j[name] = opt->results();
    } else {
      j[name] = std::vector<std::string>{opt->get_default_str()};
    }
  }
  return j;
}

}  // namespace sv::cli
