#include "sonarvision/eval/experiment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <sstream>
#include <tuple>

#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/core/parallel.h"
#include "sonarvision/core/shard.h"
#include "sonarvision/core/version.h"
#include "sonarvision/eval/arff.h"
#include "sonarvision/eval/cv.h"
#include "sonarvision/eval/evaluation.h"
#include "sonarvision/eval/stats.h"
#include "sonarvision/nn/fast_mlp.h"
#include "sonarvision/nn/mlp_lanes.h"

namespace sv {

void ExperimentConfig::Validate() const {
  if (datasets.empty()) throw InputError("experiment: no data file");
  if (learning_rates.empty()) throw InputError("--lr: give at least one learning rate");
  if (epochs.empty()) throw InputError("--epochs: give at least one epoch count");
  for (double lr : learning_rates) {
    if (!(lr > 0 && lr <= 1)) throw InputError("--lr: learning rates must be in (0, 1]");
  }
  for (int e : epochs) {
    if (e < 0 || e > 100000000) throw InputError("--epochs: epoch counts must be in [0, 1e8]");
  }
  if (runs < 1 || runs > 1000) throw InputError("--runs: must be in [1, 1000]");
  if (folds < 2) throw InputError("--folds: need at least 2");
  if (jobs < 1 || jobs > 256) throw InputError("--jobs: must be in [1, 256]");
  if (!(significance > 0 && significance < 1))
    throw InputError("--significance: must be in (0, 1)");
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count) {
    throw InputError("--shard: expected I/N with 0 <= I < N");
  }
}

namespace {

struct Unit {
  std::size_t dataset;
  double lr;
  int run;
};

std::vector<Unit> Units(const ExperimentConfig& c) {
  std::vector<Unit> u;
  for (std::size_t d = 0; d < c.datasets.size(); ++d) {
    for (double lr : c.learning_rates) {
      for (int r = 1; r <= c.runs; ++r) u.push_back({d, lr, r});
    }
  }
  return u;
}

std::string LrText(double lr) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", lr);
  return buf;
}

std::string DatasetName(const ExperimentConfig& c, std::size_t d) {
  return c.datasets[d].stem().string();
}

std::string UnitFile(const ExperimentConfig& c, const Unit& u) {
  return "d" + std::to_string(u.dataset) + "_" + DatasetName(c, u.dataset) + "__lr" + LrText(u.lr) +
         "__run" + std::to_string(u.run) + ".json";
}

nlohmann::json Fingerprint(const ExperimentConfig& c, const Unit& u, std::size_t n) {
  return {{"dataset", DatasetName(c, u.dataset)},
          {"instances", n},
          {"lr", u.lr},
          {"run", u.run},
          {"folds", c.folds},
          {"epochs", c.epochs},
          {"momentum", c.momentum},
          {"hidden", c.hidden}};
}

nlohmann::json FoldRecord(const Evaluation& e, std::size_t train_size, std::size_t test_size) {
  const double auc0 = e.AreaUnderRoc(0);
  return {{"percent_correct", e.PercentCorrect()},
          {"mae", e.MeanAbsoluteError()},
          {"rae", e.RelativeAbsoluteError()},
          {"f_first", e.FMeasure(0)},
          {"f_weighted", e.WeightedFMeasure()},
          {"auc_first", std::isnan(auc0) ? nlohmann::json(nullptr) : nlohmann::json(auc0)},
          {"auc_weighted", e.WeightedAreaUnderRoc()},
          {"train_size", train_size},
          {"test_size", test_size}};
}

nlohmann::json UnitJson(const ExperimentConfig& c, const Unit& u, const Dataset& data,
                        const nlohmann::json& records, const std::map<int, Evaluation>& pooled) {
  nlohmann::json j = Fingerprint(c, u, data.size());
  j["format"] = "sonarvision-experiment-unit";
  j["records"] = records;
  if (u.run == 1) {
    nlohmann::json roc = nlohmann::json::object();
    for (const auto& [epochs, e] : pooled) {
      nlohmann::json per_class = nlohmann::json::object();
      for (int k = 0; k < data.NumClasses(); ++k) {
        per_class[data.class_attribute().values[static_cast<std::size_t>(k)]] = e.RocCurve(k);
      }
      roc[std::to_string(epochs)] = per_class;
    }
    j["roc"] = roc;
  }
  return j;
}

// The network of a unit at learning rate lr, trained to the grid's longest epoch count (the
// shorter ones are snapshots).
MlpConfig UnitMlpConfig(const ExperimentConfig& c, double lr) {
  MlpConfig mc;
  mc.learning_rate = lr;
  mc.momentum = c.momentum;
  mc.hidden = c.hidden;
  mc.epochs = *std::max_element(c.epochs.begin(), c.epochs.end());
  return mc;
}

// An empty pooled evaluation per epoch count of the grid.
std::map<int, Evaluation> EmptyPools(const ExperimentConfig& c, int classes) {
  std::map<int, Evaluation> pooled;
  for (int e : c.epochs) pooled.emplace(e, Evaluation(classes));
  return pooled;
}

// A fold's test predictions, scored against its training priors.
Evaluation ScoreFold(const Mlp& net, const Dataset& train, const Dataset& test, int classes) {
  Evaluation e(classes);
  e.SetPriors(train);
  for (std::size_t i = 0; i < test.size(); ++i) {
    if (!Dataset::IsMissing(test.ClassValue(i))) {
      e.Add(net.Distribution(test.rows[i]), static_cast<int>(test.ClassValue(i)), test.weights[i]);
    }
  }
  return e;
}

// A fold's network of a unit: its data, and its snapshots' evaluations in the order Mlp::Train
// reached them.
struct ExactNet {
  std::size_t unit;  // index into the job's units
  Dataset train, test;
  std::vector<std::pair<int, Evaluation>> scores;
};

// The Weka-exact mode: the folds of the units (runs of one data set), each trained exactly as
// Mlp::Train trains it, side by side in MlpLaneTrainer's lanes. Each fold's figures are recorded
// afterwards in fold order, as one run after another records them.
std::vector<nlohmann::json> ComputeExactUnits(const ExperimentConfig& c,
                                              const std::vector<Unit>& units, const Dataset& data) {
  const int K = data.NumClasses();
  std::vector<ExactNet> nets;
  std::vector<const Dataset*> sets;
  std::vector<MlpConfig> configs;
  for (std::size_t k = 0; k < units.size(); ++k) {
    for (const CvFold& fold : WekaCvFolds(data, c.folds, units[k].run)) {
      nets.push_back({k, Subset(data, fold.train), Subset(data, fold.test), {}});
      configs.push_back(UnitMlpConfig(c, units[k].lr));
    }
  }
  for (const ExactNet& n : nets) sets.push_back(&n.train);
  const std::set<int> snaps(c.epochs.begin(), c.epochs.end());
  const std::vector<Mlp> trained =
      MlpLaneTrainer::Train(sets, configs, snaps, [&](std::size_t i, int epochs, const Mlp& m) {
        nets[i].scores.emplace_back(epochs, ScoreFold(m, nets[i].train, nets[i].test, K));
      });
  std::vector<nlohmann::json> records(units.size(), nlohmann::json::object());
  std::vector<std::map<int, Evaluation>> pooled(units.size());
  for (auto& p : pooled) p = EmptyPools(c, K);
  for (std::size_t i = 0; i < nets.size(); ++i) {
    ExactNet& n = nets[i];
    if (pooled[n.unit].count(0))
      n.scores.emplace_back(0, ScoreFold(trained[i], n.train, n.test, K));
    for (const auto& [epochs, e] : n.scores) {
      records[n.unit][std::to_string(epochs)].push_back(
          FoldRecord(e, n.train.size(), n.test.size()));
      pooled[n.unit].at(epochs).Merge(e);
    }
  }
  std::vector<nlohmann::json> out;
  for (std::size_t k = 0; k < units.size(); ++k)
    out.push_back(UnitJson(c, units[k], data, records[k], pooled[k]));
  return out;
}

// One network of the fast mode: a fold of one unit's run.
struct FastNet {
  std::size_t unit;  // index into the job's units
  Dataset train, test;
  std::uint64_t seed;
  double lr;
};

// Every fold of the units, in unit order; each network is seeded by its fold's index, as when
// a run trained alone.
std::vector<FastNet> FastNets(const ExperimentConfig& c, const std::vector<Unit>& units,
                              const Dataset& data, std::int64_t seed) {
  std::vector<FastNet> all;
  for (std::size_t k = 0; k < units.size(); ++k) {
    const std::vector<CvFold> folds = WekaCvFolds(data, c.folds, units[k].run);
    for (std::size_t f = 0; f < folds.size(); ++f)
      all.push_back({k, Subset(data, folds[f].train), Subset(data, folds[f].test),
                     static_cast<std::uint64_t>(seed) + f, units[k].lr});
  }
  return all;
}

// The fast mode's per-unit results, filled batch by batch.
struct FastScores {
  std::vector<nlohmann::json> records;
  std::vector<std::map<int, Evaluation>> pooled;
};

// Trains nets[b, b + n) side by side, one per lane, and scores every snapshot.
void TrainFastBatch(const std::vector<FastNet>& all, std::size_t b, std::size_t n,
                    const MlpConfig& mc, const std::set<int>& snaps, int classes, FastScores* out) {
  std::vector<const Dataset*> ptrs;
  std::vector<std::uint64_t> seeds;
  std::vector<double> rates;
  for (std::size_t i = b; i < b + n; ++i) {
    ptrs.push_back(&all[i].train);
    seeds.push_back(all[i].seed);
    rates.push_back(all[i].lr);
  }
  auto score = [&](int epochs, const std::vector<Mlp>& nets) {
    for (std::size_t k = 0; k < nets.size(); ++k) {
      const FastNet& net = all[b + k];
      const Evaluation e = ScoreFold(nets[k], net.train, net.test, classes);
      out->records[net.unit][std::to_string(epochs)].push_back(
          FoldRecord(e, net.train.size(), net.test.size()));
      out->pooled[net.unit].at(epochs).Merge(e);
    }
  };
  const auto nets = MlpBatchTrainer::Train(ptrs, mc, snaps, score, FastMlpIsa::kBest, seeds, rates);
  if (snaps.count(0)) score(0, nets);
}

// The fast mode: the folds of several runs of one data set (at any of the grid's learning
// rates, a rate per lane) trained 16 at a time, one per lane, so that the lanes are full (a
// run's 10 folds alone fill 10 of 16). Lanes never interact: the figures do not depend on how
// the runs are grouped (resume, shards, --jobs).
std::vector<nlohmann::json> ComputeFastUnits(const ExperimentConfig& c,
                                             const std::vector<Unit>& units, const Dataset& data) {
  const MlpConfig mc = UnitMlpConfig(c, units.front().lr);
  const int K = data.NumClasses();
  const std::vector<FastNet> all = FastNets(c, units, data, mc.seed);
  FastScores scores{std::vector<nlohmann::json>(units.size(), nlohmann::json::object()),
                    std::vector<std::map<int, Evaluation>>(units.size())};
  for (auto& p : scores.pooled) p = EmptyPools(c, K);
  const std::set<int> snaps(c.epochs.begin(), c.epochs.end());
  constexpr std::size_t kBatch = 16;  // MlpBatchTrainer's lanes
  for (std::size_t b = 0; b < all.size(); b += kBatch) {
    TrainFastBatch(all, b, std::min(kBatch, all.size() - b), mc, snaps, K, &scores);
  }
  std::vector<nlohmann::json> out;
  for (std::size_t k = 0; k < units.size(); ++k)
    out.push_back(UnitJson(c, units[k], data, scores.records[k], scores.pooled[k]));
  return out;
}

// One job's unit files: a group of runs of one data set.
std::vector<nlohmann::json> ComputeJob(const ExperimentConfig& c, const std::vector<Unit>& job,
                                       const Dataset& data) {
  if (c.fast) return ComputeFastUnits(c, job, data);
  return ComputeExactUnits(c, job, data);
}

bool ReadJson(const std::filesystem::path& p, nlohmann::json* j) {
  std::ifstream in(p);
  if (!in) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    *j = nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::exception&) {
    return false;  // a torn or foreign file: recompute it
  }
  return true;
}

// Every data file of the grid; the class (last attribute) must be nominal.
std::vector<Dataset> ReadGridData(const ExperimentConfig& c) {
  std::vector<Dataset> data;
  for (const auto& p : c.datasets) {
    data.push_back(ReadDataset(p));
    if (!data.back().class_attribute().nominal) {
      throw InputError(p.string() + ": the class (last attribute) must be nominal");
    }
  }
  return data;
}

// Whether cells holds the unit's file, computed with the same parameters.
bool UnitOnDisk(const ExperimentConfig& c, const Unit& u, std::size_t instances,
                const std::filesystem::path& cells) {
  nlohmann::json j;
  if (!ReadJson(cells / UnitFile(c, u), &j)) return false;
  const nlohmann::json fp = Fingerprint(c, u, instances);
  bool same = true;
  for (auto it = fp.begin(); it != fp.end(); ++it)
    same = same && j.contains(it.key()) && j[it.key()] == *it;
  return same;
}

// This shard's units not yet on disk; *already counts the shard's others.
std::vector<Unit> PendingUnits(const ExperimentConfig& c, const std::vector<Dataset>& data,
                               const std::filesystem::path& cells, int* already) {
  std::vector<Unit> todo;
  const auto units = Units(c);
  for (std::size_t i = 0; i < units.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(c.shard_count)) != c.shard_index) continue;
    const Unit& u = units[i];
    if (UnitOnDisk(c, u, data[u.dataset].size(), cells)) {
      ++*already;
    } else {
      todo.push_back(u);
    }
  }
  return todo;
}

// Jobs: runs of one data set (any rate) grouped so that their folds fill whole registers of
// lanes — in the fast mode 16 lanes (8 runs of 10 folds = 5 batches), in the Weka-exact mode
// MlpLaneTrainer's width (AVX2: 2 runs of 10 folds = 5 groups of 4; one run each without it) —
// the biggest jobs first.
std::vector<std::vector<Unit>> GroupJobs(const ExperimentConfig& c, const std::vector<Unit>& todo,
                                         const std::vector<Dataset>& data) {
  std::vector<std::vector<Unit>> jobs;
  const std::size_t lanes = c.fast ? 16 : MlpLaneWidth(MlpLaneIsa::kBest);
  const std::size_t per_job =
      lanes / std::gcd<std::size_t>(static_cast<std::size_t>(c.folds), lanes);
  std::map<std::size_t, std::vector<Unit>> groups;
  for (const Unit& u : todo) groups[u.dataset].push_back(u);
  for (auto& [key, g] : groups)
    for (std::size_t i = 0; i < g.size(); i += per_job)
      jobs.emplace_back(g.begin() + static_cast<std::ptrdiff_t>(i),
                        g.begin() + static_cast<std::ptrdiff_t>(std::min(g.size(), i + per_job)));
  std::stable_sort(jobs.begin(), jobs.end(), [&](const auto& a, const auto& b) {
    return a.size() * data[a.front().dataset].size() > b.size() * data[b.front().dataset].size();
  });
  return jobs;
}

// A partial.json field as an error message shows it.
std::string Shown(const nlohmann::json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// The shards' partial-I.json files in `dir`, in name order.
std::vector<std::filesystem::path> ShardFiles(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("partial-", 0) == 0 && e.path().extension() == ".json") files.push_back(e);
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The first of `fields` where partial `found` differs from `want`, as "FIELD is X, not Y".
std::string Difference(const nlohmann::json& found, const nlohmann::json& want,
                       std::initializer_list<const char*> fields) {
  for (const char* f : fields) {
    if (found.value(f, nlohmann::json()) != want[f])
      return std::string(f) + " is " + Shown(found.value(f, nlohmann::json())) + ", not " +
             Shown(want[f]);
  }
  return "";
}

// Shards may share a directory, but only shards of the same grid, N and code's version (the
// unsharded grid may finish what shards began).
void CheckShardDirectory(const ExperimentConfig& c, const std::filesystem::path& out) {
  if (c.shard_count == 1) return;
  const nlohmann::json want = nlohmann::json::parse(ExperimentPartialJson(c));
  for (const auto& f : ShardFiles(out)) {
    nlohmann::json found;
    if (!ReadJson(f, &found)) continue;  // a torn file: rewritten below if it is this shard's
    const std::string why =
        Difference(found, want, {"command", "version", "settings", "units", "shard_count"});
    if (!why.empty())
      throw InputError(out.string() + ": holds a partial of other work (" + why + ")");
  }
}

}  // namespace

std::string ExperimentPartialJson(const ExperimentConfig& c) {
  PartialHeader h;
  h.command = "experiment";
  h.seed = 1;  // run r uses Random(r), r = 1..R
  h.settings = {{"grid", JsonDigest(nlohmann::json::parse(ExperimentConfigJson(c)))}};
  h.shard = {c.shard_index, c.shard_count};
  h.version = kVersion;
  return PartialHeaderJson(h, Units(c).size());
}

int RunExperiment(const ExperimentConfig& c, const std::filesystem::path& out,
                  const std::function<void(int, int)>& progress) {
  c.Validate();
  const std::vector<Dataset> data = ReadGridData(c);
  const std::filesystem::path cells = out / "cells";
  std::error_code ec;
  std::filesystem::create_directories(cells, ec);
  if (ec) throw InputError(cells.string() + ": cannot create directory: " + ec.message());
  RemoveAbandonedTemps(out);  // what a killed run left
  RemoveAbandonedTemps(cells);
  CheckShardDirectory(c, out);
  WriteFileAtomic(out / "experiment.json", ExperimentConfigJson(c));
  if (c.shard_count > 1)
    WriteFileAtomic(out / ("partial-" + std::to_string(c.shard_index) + ".json"),
                    ExperimentPartialJson(c));
  int done = 0;
  const std::vector<Unit> todo = PendingUnits(c, data, cells, &done);
  const int total = done + static_cast<int>(todo.size());
  const std::vector<std::vector<Unit>> jobs = GroupJobs(c, todo, data);
  std::mutex mu;
  ParallelFor(static_cast<int>(jobs.size()), c.jobs, [&](int i) {
    const std::vector<Unit>& job = jobs[static_cast<std::size_t>(i)];
    const std::vector<nlohmann::json> js = ComputeJob(c, job, data[job.front().dataset]);
    for (std::size_t k = 0; k < job.size(); ++k) {
      WriteFileAtomic(cells / UnitFile(c, job[k]), js[k].dump() + "\n");
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (progress) progress(done, total);
    }
  });
  return static_cast<int>(todo.size());
}

namespace {

const char* kMetrics[] = {"percent_correct", "mae",       "rae",         "f_first",
                          "f_weighted",      "auc_first", "auc_weighted"};

// (data set, lr, epochs): a cell of the grid.
using CellKey = std::tuple<std::size_t, double, int>;

// The figures read from the units: per cell, each metric's values over (run, fold) in run
// order, and the summed (test, training) sizes.
struct GridValues {
  std::map<CellKey, std::map<std::string, std::vector<double>>> values;
  std::map<CellKey, std::pair<double, double>> sizes;
};

// The unit's file from the first of dirs that has it.
bool FindUnit(const ExperimentConfig& c, const Unit& u,
              const std::vector<std::filesystem::path>& dirs, nlohmann::json* j) {
  for (const auto& d : dirs) {
    if (ReadJson(d / "cells" / UnitFile(c, u), j) &&
        j->value("format", "") == "sonarvision-experiment-unit") {
      return true;
    }
  }
  return false;
}

void AddUnitValues(const ExperimentConfig& c, const Unit& u, const nlohmann::json& j,
                   GridValues* g) {
  for (int e : c.epochs) {
    const auto key = std::make_tuple(u.dataset, u.lr, e);
    for (const auto& r : j.at("records").at(std::to_string(e))) {
      for (const char* m : kMetrics) {
        if (!r.at(m).is_null()) g->values[key][m].push_back(r.at(m).get<double>());
      }
      g->sizes[key].first += r.at("test_size").get<double>();
      g->sizes[key].second += r.at("train_size").get<double>();
    }
  }
}

// Run 1's pooled ROC points at the baseline cell, per class.
void AddUnitRoc(const ExperimentConfig& c, const Unit& u, nlohmann::json& j,
                ExperimentReport* rep) {
  if (u.run != 1 || !j.contains("roc") || u.lr != c.baseline_lr) return;
  const auto& roc = j["roc"];
  if (!roc.contains(std::to_string(c.baseline_epochs))) return;
  for (auto it = roc[std::to_string(c.baseline_epochs)].begin();
       it != roc[std::to_string(c.baseline_epochs)].end(); ++it) {
    rep->roc[DatasetName(c, u.dataset)][it.key()] =
        it->get<std::vector<std::pair<double, double>>>();
  }
}

// Means and sample SDs of a cell, and its t-test of percent correct against the baseline.
// Cells are looked up with operator[], which inserts a missing one empty.
CellSummary SummariseCell(const ExperimentConfig& c, GridValues& g, const CellKey& key) {
  const auto base_key = std::make_tuple(std::get<0>(key), c.baseline_lr, c.baseline_epochs);
  auto& values = g.values;
  CellSummary s;
  s.dataset = DatasetName(c, std::get<0>(key));
  s.lr = std::get<1>(key);
  s.epochs = std::get<2>(key);
  for (const auto& [m, v] : values[key]) {
    double sum = 0;
    for (double x : v) sum += x;
    const double mean = v.empty() ? 0 : sum / v.size();
    double ss = 0;
    for (double x : v) ss += (x - mean) * (x - mean);
    s.mean[m] = mean;
    s.sd[m] = v.size() > 1 ? std::sqrt(ss / (v.size() - 1)) : 0.0;
  }
  s.percent_correct = values[key]["percent_correct"];
  const auto& base = values[base_key]["percent_correct"];
  s.test_train_ratio = g.sizes[key].second > 0 ? g.sizes[key].first / g.sizes[key].second : 0;
  if (values.count(base_key) && base.size() == s.percent_correct.size() && base.size() > 1 &&
      key != base_key) {
    const TTestResult t = c.corrected_test
                              ? CorrectedPairedTTest(s.percent_correct, base, s.test_train_ratio)
                              : PairedTTest(s.percent_correct, base);
    s.p_value = t.p_value;
    if (t.p_value <= c.significance) s.mark = t.mean_difference > 0 ? 'v' : '*';
  }
  return s;
}

}  // namespace

ExperimentReport SummariseExperiment(const ExperimentConfig& c,
                                     const std::vector<std::filesystem::path>& dirs) {
  ExperimentReport rep;
  GridValues g;
  for (const Unit& u : Units(c)) {
    nlohmann::json j;
    if (!FindUnit(c, u, dirs, &j)) {
      rep.missing_units.push_back(UnitFile(c, u));
      continue;
    }
    AddUnitValues(c, u, j, &g);
    AddUnitRoc(c, u, j, &rep);
  }
  for (std::size_t d = 0; d < c.datasets.size(); ++d) {
    for (double lr : c.learning_rates) {
      for (int e : c.epochs) rep.cells.push_back(SummariseCell(c, g, std::make_tuple(d, lr, e)));
    }
  }
  return rep;
}

std::string ExperimentConfigJson(const ExperimentConfig& c) {
  nlohmann::json j;
  j["format"] = "sonarvision-experiment";
  j["version"] = 1;
  std::vector<std::string> files;
  for (const auto& p : c.datasets) files.push_back(p.string());
  j["datasets"] = files;
  j["learning_rates"] = c.learning_rates;
  j["epochs"] = c.epochs;
  j["runs"] = c.runs;
  j["folds"] = c.folds;
  j["momentum"] = c.momentum;
  j["hidden"] = c.hidden;
  j["baseline"] = {c.baseline_lr, c.baseline_epochs};
  j["significance"] = c.significance;
  j["test"] = c.corrected_test ? "corrected" : "standard";
  j["mode"] = c.fast ? "fast" : "weka";
  return j.dump(2) + "\n";
}

ExperimentConfig ExperimentConfigFromJson(const std::string& text, const std::string& source) {
  try {
    const auto j = nlohmann::json::parse(text);
    if (j.value("format", "") != "sonarvision-experiment") {
      throw InputError(source + ": not a sonarvision experiment description (field 'format')");
    }
    ExperimentConfig c;
    c.datasets.clear();
    for (const auto& f : j.at("datasets")) c.datasets.push_back(f.get<std::string>());
    c.learning_rates = j.at("learning_rates").get<std::vector<double>>();
    c.epochs = j.at("epochs").get<std::vector<int>>();
    c.runs = j.at("runs").get<int>();
    c.folds = j.at("folds").get<int>();
    c.momentum = j.at("momentum").get<double>();
    c.hidden = j.at("hidden").get<std::string>();
    c.baseline_lr = j.at("baseline").at(0).get<double>();
    c.baseline_epochs = j.at("baseline").at(1).get<int>();
    c.significance = j.at("significance").get<double>();
    c.corrected_test = j.value("test", "corrected") != "standard";
    c.fast = j.value("mode", "weka") == "fast";
    c.Validate();
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": malformed experiment description (" + e.what() + ")");
  }
}

ExperimentConfig ReadExperimentConfig(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "experiment.json";
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open (not an experiment directory?)");
  std::stringstream ss;
  ss << in.rdbuf();
  return ExperimentConfigFromJson(ss.str(), file.string());
}

ExperimentConfig ReadMergedExperimentConfig(const std::vector<std::filesystem::path>& dirs) {
  if (dirs.empty()) throw InputError("experiment merge: give at least one experiment directory");
  const ExperimentConfig first = ReadExperimentConfig(dirs.front());
  const std::string want = ExperimentConfigJson(first);
  for (std::size_t i = 1; i < dirs.size(); ++i) {
    if (ExperimentConfigJson(ReadExperimentConfig(dirs[i])) != want) {
      throw InputError(dirs[i].string() + ": the grid of its experiment.json is not the one of " +
                       dirs.front().string() + " (they do not belong to one merge)");
    }
  }
  return first;
}

namespace {

// The partial-I.json files of `dirs` (each has at least one), checked against the grid `c`'s;
// the directories by shard index, every index of one count once.
std::map<int, std::filesystem::path> CheckShardHeaders(
    const ExperimentConfig& c, const std::vector<std::filesystem::path>& dirs) {
  const nlohmann::json want = nlohmann::json::parse(ExperimentPartialJson(c));
  ShardSet shards;
  for (const auto& d : dirs) {
    const std::vector<std::filesystem::path> files = ShardFiles(d);
    if (files.empty())
      throw InputError(d.string() + ": not a shard of `experiment --shard` (no partial-I.json), " +
                       "so it does not belong to this merge");
    for (const auto& f : files) {
      nlohmann::json h;
      if (!ReadJson(f, &h)) throw InputError(f.string() + ": unreadable partial description");
      const std::string why =
          Difference(h, want, {"format", "command", "version", "settings", "units"});
      if (!why.empty())
        throw InputError(d.string() + ": does not belong to this merge (" + why + ")");
      shards.Add(ShardSpec::Parse(h.value("shard", ""), f.string()), d);
    }
  }
  return shards.Complete("experiment merge");
}

}  // namespace

void CheckExperimentMerge(const ExperimentConfig& c,
                          const std::vector<std::filesystem::path>& dirs) {
  std::size_t sharded = 0;
  for (const auto& d : dirs) sharded += ShardFiles(d).size();
  std::map<int, std::filesystem::path> by_index;
  if (sharded > 0) by_index = CheckShardHeaders(c, dirs);
  const std::vector<Unit> units = Units(c);
  std::size_t missing = 0, first = 0;
  for (std::size_t i = 0; i < units.size(); ++i) {
    nlohmann::json j;
    if (FindUnit(c, units[i], dirs, &j)) continue;
    if (missing++ == 0) first = i;
  }
  if (missing == 0) return;
  std::string where = "in none of the directories";
  if (!by_index.empty()) {
    const int n = static_cast<int>(by_index.size());
    where = "missing from " + by_index.at(static_cast<int>(first % n)).string() + " (shard " +
            ShardSpec{static_cast<int>(first % n), n}.Text() + "; run it again to finish it)";
  }
  throw InputError("experiment merge: unit " + UnitFile(c, units[first]) + " is " + where +
                   (missing > 1 ? " (and " + std::to_string(missing - 1) + " more)" : ""));
}

}  // namespace sv
