// `sonarvision shapes ...`: the recognition paper's shape pipeline and scenarios. The work is
// in the shapes module (photo_features.h, scenario_set.h, shape_runs.h, paper_tables.h); this
// file parses and prints.

#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "experiment_report.h"
#include "shard_options.h"
#include "sim_session.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/data_dir.h"
#include "sonarvision/core/error.h"
#include "sonarvision/eval/arff.h"
#include "sonarvision/shapes/paper_tables.h"
#include "sonarvision/shapes/photo_features.h"
#include "sonarvision/shapes/scenario_set.h"

namespace sv::cli {
namespace {

struct FeaturesArgs {
  std::vector<std::string> images;
  std::string impl = "fast";
  std::string stages;
  std::string polarity = "auto";
  std::uint64_t kmeans_seed = 0xffffffffULL;
  bool json = false;
};

int RunFeatures(const FeaturesArgs& fa) {
  const std::unique_ptr<ShapePipeline> pipe =
      MakeShapePipeline(fa.impl, fa.polarity, fa.kmeans_seed);
  nlohmann::json all = nlohmann::json::array();
  for (const std::string& path : fa.images) {
    const PhotoFeatures p = PhotoShapeFeatures(*pipe, path, fa.stages);
    all.push_back(ToJson(p, fa.impl));
    if (fa.json) continue;
    const ShapeStages& s = p.stages;
    std::cout << path << ":";
    for (int v : p.features) std::cout << " " << v;
    std::cout << "  (object " << (s.inverted ? "dark" : "bright") << ", centres " << s.centres[0]
              << " / " << s.centres[1] << ", threshold " << s.threshold << ")\n";
  }
  if (fa.json) std::cout << (all.size() == 1 ? all[0] : all).dump(2) << "\n";
  if (!fa.stages.empty() && !fa.json) std::cout << "stages in " << fa.stages << "/\n";
  return 0;
}

void AddFeaturesCommand(CLI::App* sh, Action* action) {
  auto fa = std::make_shared<FeaturesArgs>();
  CLI::App* feat = sh->add_subcommand(
      "features", "The 13 image features of photos: gray, k-means, max-entropy, dilate, 16x12");
  feat->add_option("images", fa->images, "Image files (PNG, JPEG, ...); resized to 320x240")
      ->required();
  feat->add_option("--impl", fa->impl, "fast, or reference (the plain OpenCV composition)")
      ->capture_default_str();
  feat->add_option("--stages", fa->stages,
                   "Directory for each stage as PNG (Fig. 4 a-f: colour, gray, k-means, "
                   "binary, dilated, 16x12)");
  feat->add_option("--polarity", fa->polarity,
                   "Which class is the object: auto (the one covering less of the border), "
                   "dark or bright")
      ->capture_default_str();
  feat->add_option("--kmeans-seed", fa->kmeans_seed,
                   "State of the RNG of k-means's initial centres (cv::RNG; default: a fresh "
                   "thread's theRNG)");
  feat->add_flag("--json", fa->json, "Print JSON (key 'features': the 13 values)");
  feat->callback([=] { *action = [=] { return RunFeatures(*fa); }; });
}

constexpr const char* kCameraHelp = "webcam (docs/camera-model.md) or clean (the plain renderer)";

struct DatasetArgs {
  std::string scenario = "ru", out, camera = "webcam";
  ScenarioDatasetConfig cfg;
  bool unbalanced = false;
  ShardOptions shard;
  nlohmann::json settings;  ///< the flags, for a partial's header
};

int RunDataset(DatasetArgs& da) {
  da.cfg.data.scenario = ParseScenario(da.scenario);
  da.cfg.data.balanced = !da.unbalanced;
  da.cfg.clean_camera = ParseCleanCamera(da.camera);
  Progress progress("shapes dataset " + da.scenario, true);
  if (!da.shard.shard.empty()) {
    if (da.cfg.data.max_runs == 0)
      throw InputError(
          "--shard needs --runs: the arenas the shards share out (an unsharded "
          "run says how many it took)");
    const PartialHeader h = ScenarioDatasetPartialHeader(da.cfg, da.settings, da.shard.Spec());
    const int computed =
        RunScenarioDatasetShard(da.cfg, da.cfg.data.max_runs, h, da.out,
                                [&](int done, int total) { progress.Update(done, total); });
    progress.Finish();
    std::cout << "shard " << h.shard.Text() << ": computed " << computed
              << " runs (the rest were already on disk); partial in " << da.out << "\n";
    return 0;
  }
  int runs = 0;
  const Dataset d =
      da.shard.merge.empty()
          ? CollectScenarioDataset(
                da.cfg, [&](int kept, int) { progress.Update(kept, da.cfg.data.samples); }, &runs)
          : MergeScenarioDatasetShards(da.cfg,
                                       ScenarioDatasetPartialHeader(da.cfg, da.settings, {}),
                                       da.shard.Dirs(), &runs);
  progress.Finish();
  WriteArff(d, da.out);
  std::cout << "wrote " << d.size() << " samples (from the first " << runs << " runs) to " << da.out
            << "\n";
  return 0;
}

void AddDatasetCommand(CLI::App* sh, Action* action) {
  auto da = std::make_shared<DatasetArgs>();
  CLI::App* ds = sh->add_subcommand(
      "dataset", "Collect a dataset by running a scenario in random arenas (ARFF)");
  ds->add_option("--scenario", da->scenario, "ru (8 ultrasonic features), rc or ruc (13 image)")
      ->capture_default_str();
  ds->add_option("--samples", da->cfg.data.samples, "Samples (the paper: 60 ultrasonic, 222 image)")
      ->capture_default_str();
  ds->add_option("--seed", da->cfg.data.seed, "First arena and seed")->capture_default_str();
  ds->add_option("--runs", da->cfg.data.max_runs,
                 "Arenas SEED .. SEED+RUNS-1 at most (default 40 x samples); with --shard, "
                 "required: the runs the shards share out (started again with more, a shard "
                 "keeps its runs)");
  ds->add_option("--out", da->out, "ARFF file to write (with --shard: a directory)")->required();
  ds->add_option("--jobs", da->cfg.jobs, "Runs in parallel")->capture_default_str();
  ds->add_option("--camera", da->camera, kCameraHelp)->capture_default_str();
  ds->add_flag("--unbalanced", da->unbalanced, "Keep every sample (default: half of each class)");
  AddShardOptions(ds, &da->shard);
  ds->callback([=] {
    da->settings = ShardSettings(ds);
    da->settings.erase("--runs");  // the merge takes the runs in order until it has enough
    *action = [=] { return RunDataset(*da); };
  });
}

struct TablesArgs {
  std::string ultrasonic, image, out = "shapes-tables", mode = "fast",
                                 epochs = "25,50,100,500,10000,200000";
  int runs = 10, jobs = 2;
};

std::vector<int> ParseEpochs(const std::string& epochs) {
  std::vector<int> out;
  std::stringstream ss(epochs);
  try {
    for (std::string item; std::getline(ss, item, ',');) out.push_back(std::stoi(item));
  } catch (const std::exception&) {
    throw InputError("--epochs: expected comma-separated whole numbers, got '" + epochs + "'");
  }
  return out;
}

int RunTables(const TablesArgs& ta) {
  if (ta.mode != "fast" && ta.mode != "weka")
    throw InputError("--mode: must be fast or weka, not '" + ta.mode + "'");
  ExperimentConfig c;
  c.datasets = {ta.image, ta.ultrasonic};
  c.epochs = ParseEpochs(ta.epochs);
  c.runs = ta.runs;
  c.jobs = ta.jobs;
  c.fast = ta.mode == "fast";
  for (const auto& p : c.datasets) {
    if (!std::filesystem::exists(p))
      throw InputError(p.string() + ": no such dataset (make it with `shapes dataset`)");
  }
  Progress progress("shapes tables", true);
  RunExperiment(c, ta.out, [&](int d, int t) { progress.Update(d, t); });
  progress.Finish();
  const ExperimentReport rep = WriteExperimentReport(c, {ta.out}, ta.out);
  const std::map<std::string, std::string> dataset_of = {
      {std::filesystem::path(ta.image).stem().string(), "image"},
      {std::filesystem::path(ta.ultrasonic).stem().string(), "ultrasonic"}};
  const std::filesystem::path paper = std::filesystem::path(ta.out) / "paper.md";
  WriteFileAtomic(paper, PaperComparison(c, rep, dataset_of));
  std::cout << "wrote " << paper.string() << " (ours beside the paper's)\n";
  return 0;
}

void AddTablesCommand(CLI::App* sh, Action* action) {
  auto ta = std::make_shared<TablesArgs>();
  CLI::App* tb = sh->add_subcommand(
      "tables", "Tables 1-6 and Fig. 5 (ROC) from the datasets, with the paper's values beside");
  ta->ultrasonic = (DataDir() / "shapes" / "ultrasonic.arff").string();
  ta->image = (DataDir() / "shapes" / "image.arff").string();
  tb->add_option("--ultrasonic", ta->ultrasonic,
                 "Ultrasonic dataset (shapes dataset --scenario ru)")
      ->capture_default_str();
  tb->add_option("--image", ta->image, "Image dataset (shapes dataset --scenario ruc)")
      ->capture_default_str();
  tb->add_option("--out", ta->out, "Output directory (paper.md, tables.md, ROC pictures)")
      ->capture_default_str();
  tb->add_option("--mode", ta->mode, "fast, or weka (Weka-exact training; about twice as long)")
      ->capture_default_str();
  tb->add_option("--epochs", ta->epochs, "Epoch counts")->capture_default_str();
  tb->add_option("--runs", ta->runs, "Repetitions of the 10-fold cross-validation")
      ->capture_default_str();
  tb->add_option("--jobs", ta->jobs, "Worker threads")->capture_default_str();
  tb->callback([=] { *action = [=] { return RunTables(*ta); }; });
}

}  // namespace

void AddShapesScenarioCommand(CLI::App* sh, Action* action);

void AddShapesCommands(CLI::App& app, Action* action) {
  CLI::App* sh = app.add_subcommand(
      "shapes", "Shape recognition (triangular vs rectangular): image pipeline, features");
  sh->require_subcommand(1);
  AddFeaturesCommand(sh, action);
  AddShapesScenarioCommand(sh, action);
  AddDatasetCommand(sh, action);
  AddTablesCommand(sh, action);
}

}  // namespace sv::cli
