// `sonarvision nav collect` and `nav train`: the teacher's imitation data and the 37-15-1
// network fitted to it (with DAgger rounds).

#include <iostream>
#include <memory>
#include <optional>

#include "commands.h"
#include "nav_commands.h"
#include "profile_options.h"
#include "shard_options.h"
#include "sim_session.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/eval/arff.h"
#include "sonarvision/nav/nav_eval.h"
#include "sonarvision/nav/nav_outputs.h"
#include "sonarvision/nav/nav_shard.h"

namespace sv::cli {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// ---- nav collect ----

struct NavCollectRequest {
  NavCollectConfig config;
  std::string out = "nav-data.arff";
  std::string scenarios = "all";
  std::string driver;  ///< a model that drives (DAgger), the teacher labelling; empty: the teacher
  ProfileOptions profile;
  ShardOptions shard;
  nlohmann::json settings;  ///< the flags, for a partial's header
};

// The driver of a collection: the model at `path` under its own variant, or none (the teacher).
std::optional<NavController> Driver(const std::string& path, const ControllerProfile& profile) {
  if (path.empty()) return std::nullopt;
  return MakeNavController(MlpPolicy::Load(path).variant(), path, profile);
}

int CollectNavCommand(const NavCollectRequest& req) {
  NavCollectConfig c = req.config;
  c.scenarios = ParseScenarios(req.scenarios);
  c.profile = req.profile.Resolve();
  const std::optional<NavController> driver = Driver(req.driver, c.profile);
  const NavController* d_ptr = driver ? &*driver : nullptr;
  nlohmann::json settings = req.settings;
  if (driver) settings["driver_model"] = JsonDigest(MlpPolicy::Load(req.driver).ToJson());
  Progress progress("nav collect", true);
  auto update = [&](int done, int total) { progress.Update(done, total); };
  if (!req.shard.shard.empty()) {
    const PartialHeader h = NavCollectPartialHeader(c, settings, req.shard.Spec());
    const int computed = RunNavCollectShard(c, d_ptr, h, req.out, update);
    progress.Finish();
    std::cout << "shard " << h.shard.Text() << ": computed " << computed
              << " runs (the rest were already on disk); partial in " << req.out << "\n";
    return 0;
  }
  const Dataset d =
      req.shard.merge.empty()
          ? CollectNavData(c, d_ptr, update)
          : MergeNavCollectShards(c, NavCollectPartialHeader(c, settings, {}), req.shard.Dirs());
  progress.Finish();
  if (EndsWith(req.out, ".csv")) {
    WriteFileAtomic(req.out, NavDatasetCsv(d));
  } else {
    WriteArff(d, req.out);
  }
  std::cout << "wrote " << req.out << ": " << d.rows.size() << " rows of "
            << d.attributes.size() - 1 << " inputs and the teacher's turn\n";
  return 0;
}

void AddCollectCommand(CLI::App* nav, Action* action) {
  auto req = std::make_shared<NavCollectRequest>();
  NavCollectConfig* co = &req->config;
  CLI::App* collect = nav->add_subcommand(
      "collect", "Drive the teacher in random worlds and record (36 inputs, teacher turn)");
  collect->add_option("--runs", co->runs, "Runs per scenario")->capture_default_str();
  collect->add_option("--seed", co->seed, "First world seed")->capture_default_str();
  collect
      ->add_option("--scenario", req->scenarios,
                   "door, plain, obstacle, trap (comma list) or all (the first three)")
      ->capture_default_str();
  collect
      ->add_option("--perturb", co->perturb_sigma_radps,
                   "Exploration noise on the executed turn (rad/s; labels stay clean)")
      ->capture_default_str();
  collect->add_option("--jobs", co->jobs, "Worker threads")->capture_default_str();
  AddProfileOptions(collect, &req->profile);
  AddEdgeEchoesFlag(collect, &co->run.faults);
  collect->add_option("--driver", req->driver,
                      "Model that drives (DAgger; the teacher labels what it meets)");
  collect->add_option("--out", req->out, "Output file: .arff or .csv (with --shard: a directory)")
      ->capture_default_str();
  AddShardOptions(collect, &req->shard);
  collect->callback([=] {
    req->settings = ShardSettings(collect);
    *action = [=] { return CollectNavCommand(*req); };
  });
}

// ---- nav train ----

struct NavTrainRequest {
  NavTrainConfig config;
  std::string out = "nav-model.json";
  std::string data;
  std::string save_data;
  std::vector<std::string> round_data;
  ProfileOptions profile;
};

int TrainNavCommand(const NavTrainRequest& req) {
  NavTrainConfig c = req.config;
  c.collect.profile = req.profile.Resolve();
  for (const auto& f : req.round_data) c.round_data.push_back(ReadDataset(f));
  NavTrainResult r;
  if (!req.data.empty()) {
    const Dataset train_set = SelectVariant(ReadDataset(req.data), c.variant);
    r.policy = std::make_unique<MlpPolicy>(Mlp::Train(train_set, c.mlp), c.variant);
    r.rounds.push_back({0, train_set.rows.size(), 0.0});
  } else {
    r = TrainNavModel(c, [](const std::string& line) { std::cerr << line << "\n"; });
    if (!req.save_data.empty()) WriteArff(r.data, req.save_data);
  }
  r.policy->Save(req.out, NavTrainProvenance(c, req.data, r.rounds).dump());
  std::cout << "wrote " << req.out << " (" << c.variant << ", " << r.policy->net().layers().front()
            << "-" << c.mlp.hidden << "-1, " << r.rounds.back().rows << " rows)\n";
  return 0;
}

void AddTrainCommand(CLI::App* nav, Action* action) {
  auto req = std::make_shared<NavTrainRequest>();
  NavTrainConfig* tr = &req->config;
  CLI::App* train = nav->add_subcommand(
      "train", "Fit the 37-15-1 network (backpropagation with momentum) to the teacher");
  train->add_option("--variant", tr->variant, "fusion, sonar-only or vision-only")
      ->capture_default_str();
  train->add_option("--data", req->data,
                    "Train on this dataset (from nav collect) instead of collecting one");
  train->add_option("--runs", tr->collect.runs, "Teacher runs per scenario to collect")
      ->capture_default_str();
  train->add_option("--seed", tr->collect.seed, "First world seed of the collection")
      ->capture_default_str();
  train
      ->add_option("--perturb", tr->collect.perturb_sigma_radps,
                   "Exploration noise while collecting (rad/s)")
      ->capture_default_str();
  train
      ->add_option("--dagger", tr->dagger_rounds,
                   "DAgger rounds (the learner drives, the teacher labels, the data grows)")
      ->capture_default_str();
  train->add_option("--dagger-runs", tr->dagger_runs, "Runs per scenario and DAgger round")
      ->capture_default_str();
  train->add_option("--hidden", tr->mlp.hidden, "Hidden layer sizes (Weka's -H)")
      ->capture_default_str();
  train->add_option("--lr", tr->mlp.learning_rate, "Learning rate")->capture_default_str();
  train->add_option("--momentum", tr->mlp.momentum, "Momentum")->capture_default_str();
  train->add_option("--epochs", tr->mlp.epochs, "Epochs")->capture_default_str();
  train->add_flag("--decay,!--no-decay", tr->mlp.decay,
                  "Learning rate divided by the epoch number (Weka's -D)");
  train->add_option("--mlp-seed", tr->mlp.seed, "Seed of the network's initial weights")
      ->capture_default_str();
  train->add_option("--jobs", tr->collect.jobs, "Worker threads")->capture_default_str();
  train->add_option("--save-data", req->save_data, "Also write the training data (ARFF)");
  train
      ->add_option("--round-data", req->round_data,
                   "The rounds' data instead of collecting it (from `nav collect`, e.g. merged "
                   "shards): the teacher's, then one per DAgger round")
      ->excludes("--data");
  AddProfileOptions(train, &req->profile);
  AddEdgeEchoesFlag(train, &tr->collect.run.faults);
  train->add_option("--out", req->out, "Model file to write")->capture_default_str();
  train->callback([=] { *action = [=] { return TrainNavCommand(*req); }; });
}

}  // namespace

void AddNavTrainingCommands(CLI::App* nav, Action* action) {
  AddCollectCommand(nav, action);
  AddTrainCommand(nav, action);
}

}  // namespace sv::cli
