#include "sonarvision/eval/experiment.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <thread>

#include <set>
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/eval/arff.h"
#include "sonarvision/eval/cv.h"
#include "sonarvision/eval/evaluation.h"
#include "sonarvision/eval/stats.h"
#include "sonarvision/nn/fast_mlp.h"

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

// The Weka-exact mode: one run's folds, one after another.
nlohmann::json ComputeUnit(const ExperimentConfig& c, const Unit& u, const Dataset& data) {
  MlpConfig mc;
  mc.learning_rate = u.lr;
  mc.momentum = c.momentum;
  mc.hidden = c.hidden;
  mc.epochs = *std::max_element(c.epochs.begin(), c.epochs.end());
  const int K = data.NumClasses();
  nlohmann::json records = nlohmann::json::object();
  std::map<int, Evaluation> pooled;
  for (int e : c.epochs) pooled.emplace(e, Evaluation(K));
  const std::vector<CvFold> folds = WekaCvFolds(data, c.folds, u.run);
  for (const CvFold& fold : folds) {
    const Dataset train = Subset(data, fold.train), test = Subset(data, fold.test);
    auto score = [&](int epochs, const Mlp& net) {
      if (!pooled.count(epochs)) return;
      Evaluation e(K);
      e.SetPriors(train);
      for (std::size_t i = 0; i < test.size(); ++i) {
        if (!Dataset::IsMissing(test.ClassValue(i))) {
          e.Add(net.Distribution(test.rows[i]), static_cast<int>(test.ClassValue(i)),
                test.weights[i]);
        }
      }
      records[std::to_string(epochs)].push_back(
          {{"percent_correct", e.PercentCorrect()},
           {"mae", e.MeanAbsoluteError()},
           {"rae", e.RelativeAbsoluteError()},
           {"f_first", e.FMeasure(0)},
           {"f_weighted", e.WeightedFMeasure()},
           {"auc_first", std::isnan(e.AreaUnderRoc(0)) ? nlohmann::json(nullptr)
                                                       : nlohmann::json(e.AreaUnderRoc(0))},
           {"auc_weighted", e.WeightedAreaUnderRoc()},
           {"train_size", train.size()},
           {"test_size", test.size()}});
      pooled.at(epochs).Merge(e);
    };
    const Mlp net = Mlp::Train(train, mc, score);
    if (pooled.count(0)) score(0, net);
  }
  return UnitJson(c, u, data, records, pooled);
}

// The fast mode: the folds of several runs of one data set (at any of the grid's learning
// rates, a rate per lane) trained 16 at a time, one per lane, so that the lanes are full (a
// run's 10 folds alone fill 10 of 16).
// Each network is seeded by its fold's index, as when a run trained alone, and lanes never
// interact: the figures do not depend on how the runs are grouped (resume, shards, --jobs).
std::vector<nlohmann::json> ComputeFastUnits(const ExperimentConfig& c,
                                             const std::vector<Unit>& units, const Dataset& data) {
  MlpConfig mc;
  mc.learning_rate = units.front().lr;
  mc.momentum = c.momentum;
  mc.hidden = c.hidden;
  mc.epochs = *std::max_element(c.epochs.begin(), c.epochs.end());
  const int K = data.NumClasses();
  struct Net {
    std::size_t unit;
    Dataset train, test;
    std::uint64_t seed;
    double lr;
  };
  std::vector<Net> all;
  for (std::size_t k = 0; k < units.size(); ++k) {
    const std::vector<CvFold> folds = WekaCvFolds(data, c.folds, units[k].run);
    for (std::size_t f = 0; f < folds.size(); ++f)
      all.push_back({k, Subset(data, folds[f].train), Subset(data, folds[f].test),
                     static_cast<std::uint64_t>(mc.seed) + f, units[k].lr});
  }
  std::vector<nlohmann::json> records(units.size(), nlohmann::json::object());
  std::vector<std::map<int, Evaluation>> pooled(units.size());
  for (auto& p : pooled)
    for (int e : c.epochs) p.emplace(e, Evaluation(K));
  const std::set<int> snaps(c.epochs.begin(), c.epochs.end());
  constexpr std::size_t kBatch = 16;  // MlpBatchTrainer's lanes
  for (std::size_t b = 0; b < all.size(); b += kBatch) {
    const std::size_t n = std::min(kBatch, all.size() - b);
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
        const Net& net = all[b + k];
        Evaluation e(K);
        e.SetPriors(net.train);
        for (std::size_t i = 0; i < net.test.size(); ++i) {
          if (!Dataset::IsMissing(net.test.ClassValue(i))) {
            e.Add(nets[k].Distribution(net.test.rows[i]), static_cast<int>(net.test.ClassValue(i)),
                  net.test.weights[i]);
          }
        }
        records[net.unit][std::to_string(epochs)].push_back(
            FoldRecord(e, net.train.size(), net.test.size()));
        pooled[net.unit].at(epochs).Merge(e);
      }
    };
    const auto nets =
        MlpBatchTrainer::Train(ptrs, mc, snaps, score, FastMlpIsa::kBest, seeds, rates);
    if (snaps.count(0)) score(0, nets);
  }
  std::vector<nlohmann::json> out;
  for (std::size_t k = 0; k < units.size(); ++k)
    out.push_back(UnitJson(c, units[k], data, records[k], pooled[k]));
  return out;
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

}  // namespace

int RunExperiment(const ExperimentConfig& c, const std::filesystem::path& out,
                  const std::function<void(int, int)>& progress) {
  c.Validate();
  std::vector<Dataset> data;
  for (const auto& p : c.datasets) {
    data.push_back(ReadDataset(p));
    if (!data.back().class_attribute().nominal) {
      throw InputError(p.string() + ": the class (last attribute) must be nominal");
    }
  }
  const std::filesystem::path cells = out / "cells";
  std::error_code ec;
  std::filesystem::create_directories(cells, ec);
  if (ec) throw InputError(cells.string() + ": cannot create directory: " + ec.message());
  WriteFileAtomic(out / "experiment.json", ExperimentConfigJson(c));
  std::vector<Unit> todo;
  const auto units = Units(c);
  int already = 0;
  for (std::size_t i = 0; i < units.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(c.shard_count)) != c.shard_index) continue;
    nlohmann::json j;
    const Unit& u = units[i];
    if (ReadJson(cells / UnitFile(c, u), &j)) {
      nlohmann::json fp = Fingerprint(c, u, data[u.dataset].size());
      bool same = true;
      for (auto it = fp.begin(); it != fp.end(); ++it)
        same = same && j.contains(it.key()) && j[it.key()] == *it;
      if (same) {
        ++already;
        continue;
      }
    }
    todo.push_back(u);
  }
  const int total = already + static_cast<int>(todo.size());
  // Jobs: one unit each (Weka-exact); in the fast mode, runs of one data set (any rate) grouped
  // so that their folds fill whole batches of 16 lanes (8 runs of 10 folds = 5 batches), the
  // biggest jobs first.
  std::vector<std::vector<Unit>> jobs;
  if (c.fast) {
    const std::size_t per_job = 16 / std::gcd<std::size_t>(static_cast<std::size_t>(c.folds), 16);
    std::map<std::size_t, std::vector<Unit>> groups;
    for (const Unit& u : todo) groups[u.dataset].push_back(u);
    for (auto& [key, g] : groups)
      for (std::size_t i = 0; i < g.size(); i += per_job)
        jobs.emplace_back(g.begin() + static_cast<std::ptrdiff_t>(i),
                          g.begin() + static_cast<std::ptrdiff_t>(std::min(g.size(), i + per_job)));
    std::stable_sort(jobs.begin(), jobs.end(), [&](const auto& a, const auto& b) {
      return a.size() * data[a.front().dataset].size() > b.size() * data[b.front().dataset].size();
    });
  } else {
    for (const Unit& u : todo) jobs.push_back({u});
  }
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{already};
  std::mutex mu;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= jobs.size()) return;
      try {
        const std::vector<Unit>& job = jobs[i];
        const Dataset& d = data[job.front().dataset];
        const std::vector<nlohmann::json> js =
            c.fast ? ComputeFastUnits(c, job, d)
                   : std::vector<nlohmann::json>{ComputeUnit(c, job.front(), d)};
        for (std::size_t k = 0; k < job.size(); ++k) {
          WriteFileAtomic(cells / UnitFile(c, job[k]), js[k].dump() + "\n");
          const int n = ++done;
          std::lock_guard<std::mutex> lock(mu);
          if (progress) progress(n, total);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
        next = jobs.size();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < c.jobs; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return static_cast<int>(todo.size());
}

namespace {
const char* kMetrics[] = {"percent_correct", "mae",       "rae",         "f_first",
                          "f_weighted",      "auc_first", "auc_weighted"};
}

ExperimentReport SummariseExperiment(const ExperimentConfig& c,
                                     const std::vector<std::filesystem::path>& dirs) {
  ExperimentReport rep;
  // (dataset, lr, epochs) -> metric -> values over (run, fold), in run order.
  std::map<std::tuple<std::size_t, double, int>, std::map<std::string, std::vector<double>>> values;
  std::map<std::tuple<std::size_t, double, int>, std::pair<double, double>> sizes;
  for (const Unit& u : Units(c)) {
    nlohmann::json j;
    bool found = false;
    for (const auto& d : dirs) {
      if (ReadJson(d / "cells" / UnitFile(c, u), &j) &&
          j.value("format", "") == "sonarvision-experiment-unit") {
        found = true;
        break;
      }
    }
    if (!found) {
      rep.missing_units.push_back(UnitFile(c, u));
      continue;
    }
    for (int e : c.epochs) {
      const auto key = std::make_tuple(u.dataset, u.lr, e);
      for (const auto& r : j.at("records").at(std::to_string(e))) {
        for (const char* m : kMetrics) {
          if (!r.at(m).is_null()) values[key][m].push_back(r.at(m).get<double>());
        }
        sizes[key].first += r.at("test_size").get<double>();
        sizes[key].second += r.at("train_size").get<double>();
      }
    }
    if (u.run == 1 && j.contains("roc") && u.lr == c.baseline_lr) {
      const auto& roc = j["roc"];
      if (roc.contains(std::to_string(c.baseline_epochs))) {
        for (auto it = roc[std::to_string(c.baseline_epochs)].begin();
             it != roc[std::to_string(c.baseline_epochs)].end(); ++it) {
          rep.roc[DatasetName(c, u.dataset)][it.key()] =
              it->get<std::vector<std::pair<double, double>>>();
        }
      }
    }
  }
  for (std::size_t d = 0; d < c.datasets.size(); ++d) {
    const auto base_key = std::make_tuple(d, c.baseline_lr, c.baseline_epochs);
    for (double lr : c.learning_rates) {
      for (int e : c.epochs) {
        const auto key = std::make_tuple(d, lr, e);
        CellSummary s;
        s.dataset = DatasetName(c, d);
        s.lr = lr;
        s.epochs = e;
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
        s.test_train_ratio = sizes[key].second > 0 ? sizes[key].first / sizes[key].second : 0;
        if (values.count(base_key) && base.size() == s.percent_correct.size() && base.size() > 1 &&
            key != base_key) {
          const TTestResult t =
              c.corrected_test ? CorrectedPairedTTest(s.percent_correct, base, s.test_train_ratio)
                               : PairedTTest(s.percent_correct, base);
          s.p_value = t.p_value;
          if (t.p_value <= c.significance) s.mark = t.mean_difference > 0 ? 'v' : '*';
        }
        rep.cells.push_back(std::move(s));
      }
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

void WriteExperimentTables(const ExperimentConfig& c, const ExperimentReport& rep,
                           const std::filesystem::path& out) {
  auto cell = [&](const std::string& d, double lr, int e) -> const CellSummary* {
    for (const auto& s : rep.cells) {
      if (s.dataset == d && s.lr == lr && s.epochs == e) return &s;
    }
    return nullptr;
  };
  auto fmt = [](double v, int dec) {
    char b[32];
    std::snprintf(b, sizeof b, "%.*f", dec, v);
    return std::string(b);
  };
  std::ostringstream md;
  md << "# Experiment\n\n"
     << c.runs << " x " << c.folds << "-fold cross-validation (Weka's "
     << "Experimenter: run r uses Random(r)); momentum " << c.momentum << ", hidden '" << c.hidden
     << "'. Marks: corrected resampled t-test of percent correct against lr " << c.baseline_lr
     << " / " << c.baseline_epochs << " epochs at " << c.significance
     << " (v: significantly higher, *: lower).\n\n";
  if (!rep.missing_units.empty()) {
    md << "**Incomplete:** " << rep.missing_units.size() << " units missing.\n\n";
  }
  for (std::size_t d = 0; d < c.datasets.size(); ++d) {
    const std::string name = c.datasets[d].stem().string();
    md << "## " << name << ": success rate (%)\n\n| Maximum number of iterations |";
    for (int e : c.epochs) md << " " << e << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < c.epochs.size(); ++i) md << "---|";
    md << "\n";
    for (double lr : c.learning_rates) {
      md << "| Success rate (%) [LR = " << lr << "] |";
      for (int e : c.epochs) {
        const auto* s = cell(name, lr, e);
        md << " "
           << (s ? fmt(s->mean.at("percent_correct"), 2) +
                       (s->mark != ' ' ? std::string(" ") + s->mark : "")
                 : "-")
           << " |";
      }
      md << "\n| Standard deviation (%) [LR = " << lr << "] |";
      for (int e : c.epochs) {
        const auto* s = cell(name, lr, e);
        md << " " << (s ? fmt(s->sd.at("percent_correct"), 2) : "-") << " |";
      }
      md << "\n";
    }
    md << "\n";
    for (double lr : c.learning_rates) {
      md << "## " << name << ", learning rate " << lr
         << ": statistics\n\n| Maximum number of iterations |";
      for (int e : c.epochs) md << " " << e << " |";
      md << "\n|---|";
      for (std::size_t i = 0; i < c.epochs.size(); ++i) md << "---|";
      md << "\n";
      const std::pair<const char*, const char*> rows[] = {
          {"f_weighted", "F-Measure (weighted)"},
          {"f_first", "F-Measure (first class)"},
          {"auc_weighted", "Area under ROC curve (weighted)"},
          {"mae", "Mean Absolute Error"},
          {"rae", "Relative Absolute Error (%)"}};
      for (const auto& [key, label] : rows) {
        md << "| " << label << " |";
        for (int e : c.epochs) {
          const auto* s = cell(name, lr, e);
          const int dec = std::string(key) == "rae" ? 1 : 3;
          md << " " << (s && s->mean.count(key) ? fmt(s->mean.at(key), dec) : "-") << " |";
        }
        md << "\n";
      }
      md << "\n";
    }
  }
  std::ostringstream csv;
  csv << "dataset,lr,epochs,metric,mean,sd,p_value_vs_baseline,mark\n";
  nlohmann::json js = nlohmann::json::array();
  for (const auto& s : rep.cells) {
    nlohmann::json cj = {{"dataset", s.dataset},
                         {"lr", s.lr},
                         {"epochs", s.epochs},
                         {"p_value", s.p_value},
                         {"mark", std::string(1, s.mark)}};
    for (const auto& [m, v] : s.mean) {
      csv << s.dataset << "," << s.lr << "," << s.epochs << "," << m << "," << v << ","
          << s.sd.at(m) << "," << s.p_value << "," << (s.mark == ' ' ? "" : std::string(1, s.mark))
          << "\n";
      cj["mean"][m] = v;
      cj["sd"][m] = s.sd.at(m);
    }
    js.push_back(cj);
  }
  WriteFileAtomic(out / "tables.md", md.str());
  WriteFileAtomic(out / "cells.csv", csv.str());
  WriteFileAtomic(
      out / "results.json",
      nlohmann::json{{"cells", js}, {"missing_units", rep.missing_units}}.dump(2) + "\n");
}

}  // namespace sv
