#include <iostream>
#include <sstream>

#include "commands.h"
#include "sim_session.h"
#include "sonarvision/core/error.h"
#include "sonarvision/eval/experiment.h"
#include "sonarvision/eval/experiment_report.h"
#include "sonarvision/viz/plot.h"

namespace sv::cli {
namespace {

struct ExperimentArgs {
  std::vector<std::string> data;
  std::string lr = "0.3,0.9", epochs = "25,50,100,500,10000,200000", baseline = "0.9,25",
              shard = "0/1";
  int runs = 10, folds = 10, jobs = 1;
  double significance = 0.05;
  std::string test = "corrected";
  std::string mode = "weka";
  double momentum = 0.2;
  std::string hidden = "a", out = "experiment";
};

template <typename T>
std::vector<T> ParseList(const std::string& text, const std::string& flag) {
  std::vector<T> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t pos = 0;
      const double v = std::stod(item, &pos);
      if (pos != item.size()) throw std::invalid_argument(item);
      out.push_back(static_cast<T>(v));
    } catch (const std::exception&) {
      throw InputError(flag + ": expected comma-separated numbers, got '" + text + "'");
    }
  }
  if (out.empty()) throw InputError(flag + ": empty list");
  return out;
}

// --shard I/N into c->shard_index and c->shard_count.
void ParseShard(const std::string& shard, ExperimentConfig* c) {
  const auto slash = shard.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument(shard);
    c->shard_index = std::stoi(shard.substr(0, slash));
    c->shard_count = std::stoi(shard.substr(slash + 1));
  } catch (const std::exception&) {
    throw InputError("--shard: expected I/N, got '" + shard + "'");
  }
}

ExperimentConfig ExperimentConfigOf(const ExperimentArgs& a) {
  if (a.data.empty()) throw InputError("experiment: give at least one data file");
  ExperimentConfig c;
  for (const auto& d : a.data) c.datasets.push_back(d);
  c.learning_rates = ParseList<double>(a.lr, "--lr");
  c.epochs = ParseList<int>(a.epochs, "--epochs");
  c.runs = a.runs;
  c.folds = a.folds;
  c.momentum = a.momentum;
  c.hidden = a.hidden;
  const auto b = ParseList<double>(a.baseline, "--baseline");
  if (b.size() != 2) throw InputError("--baseline: expected LR,EPOCHS");
  c.baseline_lr = b[0];
  c.baseline_epochs = static_cast<int>(b[1]);
  ParseShard(a.shard, &c);
  c.jobs = a.jobs;
  c.significance = a.significance;
  if (a.test != "corrected" && a.test != "standard") {
    throw InputError("--test: expected corrected or standard, got '" + a.test + "'");
  }
  c.corrected_test = a.test == "corrected";
  if (a.mode != "weka" && a.mode != "fast") {
    throw InputError("--mode: expected weka or fast, got '" + a.mode + "'");
  }
  c.fast = a.mode == "fast";
  return c;
}

void AddGridOptions(CLI::App* ex, ExperimentArgs* a) {
  ex->add_option("data", a->data, "ARFF/CSV data files (class = last attribute)");
  ex->add_option("--lr", a->lr, "Learning rates")->capture_default_str();
  ex->add_option("--epochs", a->epochs, "Epoch counts (one long run per fold gives them all)")
      ->capture_default_str();
  ex->add_option("--runs", a->runs, "Repetitions of the cross-validation (seeds 1..R)")
      ->capture_default_str();
  ex->add_option("--folds", a->folds, "Folds")->capture_default_str();
  ex->add_option("--momentum", a->momentum, "Momentum")->capture_default_str();
  ex->add_option("--hidden", a->hidden, "Hidden layers (Weka's -H)")->capture_default_str();
  ex->add_option("--baseline", a->baseline, "Baseline cell for the t-tests: LR,EPOCHS")
      ->capture_default_str();
  ex->add_option("--jobs", a->jobs, "Worker threads")->capture_default_str();
  ex->add_option("--significance", a->significance, "Level of the t-tests")->capture_default_str();
  ex->add_option("--mode", a->mode,
                 "weka (Weka-exact training) or fast (the folds side by side in SIMD lanes, float)")
      ->capture_default_str();
  ex->add_option("--test", a->test, "corrected (Nadeau-Bengio, Weka's default) or standard")
      ->capture_default_str();
  ex->add_option("--shard", a->shard,
                 "Run only shard I of N (I/N; with N > 1, --out records it in partial-I.json)")
      ->capture_default_str();
  ex->add_option("--out", a->out, "Output directory (cells/, tables, ROC pictures)")
      ->capture_default_str();
}

// The tables and ROC pictures of the cells in `dirs`, written into `out`.
void Report(const ExperimentConfig& c, const std::vector<std::filesystem::path>& dirs,
            const std::filesystem::path& out) {
  const ExperimentReport rep = WriteExperimentReport(c, dirs, out, WriteRocPicture);
  std::cout << ExperimentReportNote(rep, out);
}

int RunGrid(const ExperimentArgs& a) {
  const ExperimentConfig c = ExperimentConfigOf(a);
  Progress progress("experiment units", true);
  const int computed = RunExperiment(c, a.out, [&](int d, int t) { progress.Update(d, t); });
  progress.Finish();
  std::cout << "computed " << computed << " units (the rest were already on disk)\n";
  Report(c, {a.out}, a.out);
  return 0;
}

int Merge(const std::vector<std::string>& dirs, const std::string& out) {
  const std::vector<std::filesystem::path> paths(dirs.begin(), dirs.end());
  const ExperimentConfig c = ReadMergedExperimentConfig(paths);
  CheckExperimentMerge(c, paths);
  Report(c, paths, out);
  return 0;
}

}  // namespace

void AddExperimentCommands(CLI::App& app, Action* action) {
  CLI::App* ex = app.add_subcommand(
      "experiment", "The paper's grid: R x k-fold CV over learning rates and epochs");
  ex->require_subcommand(0, 1);
  auto a = std::make_shared<ExperimentArgs>();
  AddGridOptions(ex, a.get());
  ex->callback([=] {
    if (!ex->get_subcommands().empty()) return;
    *action = [=] { return RunGrid(*a); };
  });
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto mout = std::make_shared<std::string>("experiment");
  CLI::App* merge = ex->add_subcommand(
      "merge", "Join the cell directories of every shard into tables (refused if one is missing)");
  merge->add_option("dirs", *dirs, "Experiment output directories")->required();
  merge->add_option("--out", *mout, "Where to write the tables")->capture_default_str();
  merge->callback([=] { *action = [=] { return Merge(*dirs, *mout); }; });
}

}  // namespace sv::cli
