// Our MLP cross-validation against Weka 3.6's own printed figures.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>
#include "sonarvision/eval/arff.h"
#include "sonarvision/eval/experiment.h"
#include "sonarvision/eval/mlp_cv.h"
#include "sonarvision/eval/stats.h"
#include "weka_golden.h"

namespace sv {
namespace {

namespace fs = std::filesystem;

using weka_test::DataDir;
using weka_test::Golden;
using weka_test::Printed;

std::vector<Golden> ReadGolden() { return weka_test::ReadGolden(DataDir() / "golden.tsv"); }

TEST(WekaOracle, CrossValidationMatchesWekasPrintedDigits) {
  const auto golden = ReadGolden();
  ASSERT_EQ(golden.size(), 12u) << "data/weka/golden.tsv missing or incomplete";
  // One long run per (file, learning rate): every epoch count is a snapshot of it.
  std::map<std::pair<std::string, double>, std::vector<int>> runs;
  for (const auto& g : golden) runs[{g.file, g.lr}].push_back(g.epochs);
  std::map<std::tuple<std::string, double, int>, const Evaluation*> results;
  std::map<std::pair<std::string, double>, std::map<int, CvResult>> store;
  for (const auto& [key, epochs] : runs) {
    const Dataset d = ReadDataset(DataDir() / key.first);
    MlpConfig c;
    c.learning_rate = key.second;
    c.momentum = 0.2;
    c.hidden = "a";
    store[key] = CrossValidateMlp(d, c, epochs, 10, 1);
  }
  for (const auto& g : golden) {
    const Evaluation& e = store.at({g.file, g.lr}).at(g.epochs).pooled;
    SCOPED_TRACE(g.file + " L=" + std::to_string(g.lr) + " N=" + std::to_string(g.epochs));
    EXPECT_NEAR(Printed(e.PercentCorrect(), 4), g.pc, 1e-9);
    EXPECT_NEAR(Printed(e.MeanAbsoluteError(), 4), g.mae, 1e-9);
    EXPECT_NEAR(Printed(e.RelativeAbsoluteError(), 4), g.rae, 1e-9);
    EXPECT_NEAR(Printed(e.WeightedFMeasure(), 3), g.wf, 1e-9);
    EXPECT_NEAR(Printed(e.WeightedAreaUnderRoc(), 3), g.wauc, 1e-9);
  }
}

TEST(WekaOracle, ExperimenterRunsUseSeedsOneToR) {
  std::ifstream in(DataDir() / "golden_runs.tsv");
  std::string line;
  std::getline(in, line);
  int rows = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string file;
    double lr, mean;
    int epochs;
    ss >> file >> lr >> epochs >> mean;
    ExperimentConfig c;
    c.datasets = {DataDir() / file};
    c.learning_rates = {lr};
    c.epochs = {epochs};
    c.baseline_lr = lr;
    c.baseline_epochs = epochs;
    c.runs = 10;
    const fs::path out = fs::temp_directory_path() / ("sv_weka_runs_" + std::to_string(rows));
    fs::remove_all(out);
    RunExperiment(c, out);
    const ExperimentReport rep = SummariseExperiment(c, {out});
    ASSERT_EQ(rep.cells.size(), 1u);
    EXPECT_NEAR(Printed(rep.cells[0].mean.at("percent_correct"), 4), mean, 1e-9) << line;
    EXPECT_EQ(rep.cells[0].percent_correct.size(), 100u);
    fs::remove_all(out);
    ++rows;
  }
  EXPECT_EQ(rows, 2);
}

// Weka's Experimenter itself (golden_experimenter.tsv: every fold of runs 1..10 of 10-fold CV,
// as its CSVResultListener wrote them; golden_ttests.tsv: its PairedCorrectedTTester and
// PairedTTester on Percent_correct, made by scripts/make_weka_golden.sh) against `experiment`
// in the Weka-exact mode: fold by fold, the cells' means and SDs, and the t-test marks.
struct ExperimenterFold {
  int run = 0, fold = 0, train = 0, test = 0;
  std::map<std::string, double> metric;
};

std::map<std::string, std::vector<ExperimenterFold>> ReadExperimenterGolden() {
  std::ifstream in(DataDir() / "golden_experimenter.tsv");
  std::string line;
  std::getline(in, line);
  const char* names[] = {"percent_correct", "mae",       "rae",         "f_first",
                         "f_weighted",      "auc_first", "auc_weighted"};
  std::map<std::string, std::vector<ExperimenterFold>> out;  // "file lr epochs"
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string file, lr, epochs;
    double train, test;
    ExperimenterFold f;
    ss >> file >> lr >> epochs >> f.run >> f.fold >> train >> test;
    f.train = static_cast<int>(train);
    f.test = static_cast<int>(test);
    for (const char* n : names) ss >> f.metric[n];
    out[file + " " + std::to_string(std::stod(lr)) + " " + epochs].push_back(f);
  }
  return out;
}

std::string Key(const CellSummary& c) {
  return c.dataset + ".arff " + std::to_string(c.lr) + " " +  // the cell names its data set by stem
         std::to_string(c.epochs);
}

TEST(WekaOracle, ExperimenterFoldByFoldMeansSdsAndTTestMarks) {
  const auto golden = ReadExperimenterGolden();
  ASSERT_EQ(golden.size(), 12u);  // 3 data sets x 4 schemes
  std::ifstream tin(DataDir() / "golden_ttests.tsv");
  std::string line;
  std::getline(tin, line);
  struct TTest {
    std::string file, test;
    double lr, base_lr, base_mean, mean;
    int epochs, base_epochs;
    char mark;
  };
  std::vector<TTest> ttests;
  while (std::getline(tin, line)) {
    std::stringstream ss(line);
    TTest t;
    std::string mark;
    ss >> t.file >> t.lr >> t.epochs >> t.base_lr >> t.base_epochs >> t.test >> t.base_mean >>
        t.mean >> mark;
    t.mark = mark == "-" ? ' ' : mark[0];
    ttests.push_back(t);
  }
  ASSERT_EQ(ttests.size(), 24u);
  int compared_units = 0, compared_values = 0, drifted = 0, compared_marks = 0, nonblank_marks = 0;
  for (const char* file : {"us60.arff", "img100.arff", "mixed90.arff"}) {
    ExperimentConfig c;
    c.datasets = {DataDir() / file};
    c.learning_rates = {0.3, 0.9};
    c.epochs = {25, 100, 200};
    c.runs = 10;
    c.folds = 10;
    const fs::path out = fs::temp_directory_path() / (std::string("sv_weka_exp_") + file);
    fs::remove_all(out);
    RunExperiment(c, out);
    // Fold by fold (the unit files hold every fold's figures), then the cells' means and
    // sample SDs over the 100 folds.
    for (const auto& unit : fs::directory_iterator(out / "cells")) {
      const nlohmann::json u = nlohmann::json::parse(std::ifstream(unit.path()));
      const std::string name = unit.path().stem().string();
      const int run = std::stoi(name.substr(name.rfind("run") + 3));
      for (const auto& [epochs, records] : u.at("records").items()) {
        const auto g = golden.find(std::string(file) + " " +
                                   std::to_string(u.at("lr").get<double>()) + " " + epochs);
        if (g == golden.end()) continue;  // (0.3, 200) and (0.9, 100): not run in Weka
        ASSERT_EQ(records.size(), 10u);
        for (int k = 0; k < 10; ++k) {
          const ExperimenterFold& f = g->second.at(static_cast<std::size_t>((run - 1) * 10 + k));
          ASSERT_EQ(f.run, run);
          ASSERT_EQ(f.fold, k + 1);
          EXPECT_EQ(records[k].at("train_size").get<int>(), f.train);
          EXPECT_EQ(records[k].at("test_size").get<int>(), f.test);
          for (const auto& [metric, weka] : f.metric) {
            const double ours = records[k].at(metric).get<double>();
            const double d = std::abs(ours - weka);
            const std::string where = g->first + " run " + std::to_string(run) + " fold " +
                                      std::to_string(k + 1) + " " + metric;
            // Java's exp and Weka's order of operations: every figure as Weka wrote it.
            EXPECT_LE(d, 1e-9 * std::max(1.0, std::abs(weka))) << where;
            drifted += d > 1e-9 * std::max(1.0, std::abs(weka));
            ++compared_values;
          }
        }
        ++compared_units;
      }
    }
    const ExperimentReport rep = SummariseExperiment(c, {out});
    for (const CellSummary& cell : rep.cells) {
      const auto g = golden.find(Key(cell));
      if (g == golden.end()) continue;
      const std::vector<ExperimenterFold>& folds = g->second;
      for (const auto& [name, ignored] : folds[0].metric) {
        double sum = 0, sq = 0;
        for (const ExperimenterFold& f : folds) sum += f.metric.at(name);
        const double mean = sum / static_cast<double>(folds.size());
        for (const ExperimenterFold& f : folds)
          sq += (f.metric.at(name) - mean) * (f.metric.at(name) - mean);
        const double sd = std::sqrt(sq / static_cast<double>(folds.size() - 1));
        EXPECT_NEAR(cell.mean.at(name), mean, 1e-9 * std::max(1.0, std::abs(mean)))
            << Key(cell) << " " << name;
        EXPECT_NEAR(cell.sd.at(name), sd, 1e-9 * std::max(1.0, sd)) << Key(cell) << " " << name;
      }
    }
    // The testers' marks (and the means as Weka prints them, two decimals).
    for (const TTest& t : ttests) {
      if (t.file != file) continue;
      ExperimentConfig s = c;
      s.baseline_lr = t.base_lr;
      s.baseline_epochs = t.base_epochs;
      s.corrected_test = t.test == "PairedCorrectedTTester";
      const ExperimentReport r = SummariseExperiment(s, {out});
      const CellSummary* base = nullptr;
      const CellSummary* other = nullptr;
      for (const CellSummary& cell : r.cells) {
        if (cell.lr == t.base_lr && cell.epochs == t.base_epochs) base = &cell;
        if (cell.lr == t.lr && cell.epochs == t.epochs) other = &cell;
      }
      ASSERT_TRUE(base && other) << file;
      const std::string what = std::string(file) + " L " + std::to_string(t.lr) + " N " +
                               std::to_string(t.epochs) + " vs L " + std::to_string(t.base_lr) +
                               " N " + std::to_string(t.base_epochs) + " " + t.test;
      EXPECT_NEAR(Printed(base->mean.at("percent_correct"), 2), t.base_mean, 1e-9) << what;
      EXPECT_NEAR(Printed(other->mean.at("percent_correct"), 2), t.mean, 1e-9) << what;
      EXPECT_EQ(other->mark, t.mark) << what << " p = " << other->p_value;
      ++compared_marks;
      nonblank_marks += t.mark != ' ';
    }
    fs::remove_all(out);
  }
  EXPECT_EQ(compared_units, 120);    // 3 data sets x 4 schemes x 10 runs
  EXPECT_EQ(compared_values, 8400);  // x 10 folds x 7 metrics
  EXPECT_EQ(drifted, 0) << drifted << " values differ beyond 1e-9";
  std::printf("%d of %d per-fold values differ from Weka's beyond 1e-9\n", drifted,
              compared_values);
  EXPECT_EQ(compared_marks, 24);
  EXPECT_EQ(nonblank_marks, 4);  // both directions are exercised: two '*' and two 'v'
}

TEST(WekaOracle, LiveExperimenterAgreesWithTheGoldenFile) {
  const fs::path jar = "/usr/share/java/weka.jar";
  if (!fs::exists(jar) || std::system("java -version >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "Java or Debian's weka package is not installed: golden figures only";
  }
  const fs::path csv = fs::temp_directory_path() / "sv_weka_live_experimenter.csv";
  fs::remove(csv);
  const std::string cmd = "java -cp " + jar.string() +
                          " weka.experiment.Experiment -r -L 1 -U 10 -T " +
                          (DataDir() / "us60.arff").string() +
                          " -D \"weka.experiment.CSVResultListener -O " + csv.string() +
                          "\" -P weka.experiment.CrossValidationResultProducer -- -X 10 -W "
                          "weka.experiment.ClassifierSplitEvaluator -- -W "
                          "weka.classifiers.functions.MultilayerPerceptron -- -L 0.3 -M 0.2 -N 25 "
                          "-H a >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  std::map<std::string, int> col;
  {
    std::stringstream hs(header);
    std::string name;
    for (int i = 0; std::getline(hs, name, ','); ++i) col[name] = i;
  }
  const auto golden = ReadExperimenterGolden().at("us60.arff " + std::to_string(0.3) + " 25");
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    const int run = std::stoi(f.at(col.at("Key_Run"))), fold = std::stoi(f.at(col.at("Key_Fold")));
    const ExperimenterFold& g = golden.at(static_cast<std::size_t>((run - 1) * 10 + fold - 1));
    EXPECT_EQ(std::stod(f.at(col.at("Percent_correct"))), g.metric.at("percent_correct"));
    EXPECT_EQ(std::stod(f.at(col.at("Mean_absolute_error"))), g.metric.at("mae"));
    EXPECT_EQ(std::stod(f.at(col.at("Weighted_avg_area_under_ROC"))), g.metric.at("auc_weighted"));
    ++rows;
  }
  EXPECT_EQ(rows, 100);
  fs::remove(csv);
}

TEST(WekaOracle, LiveWekaAgreesWithTheGoldenFile) {
  const fs::path jar = "/usr/share/java/weka.jar";
  if (!fs::exists(jar) || std::system("java -version >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "Java or Debian's weka package is not installed: golden figures only";
  }
  const auto golden = ReadGolden();
  ASSERT_FALSE(golden.empty());
  for (const Golden& g : {golden[0], golden[6], golden[11]}) {
    const std::string cmd =
        "java -cp " + jar.string() + " weka.classifiers.functions.MultilayerPerceptron -t " +
        (DataDir() / g.file).string() + " -x 10 -s 1 -L " + std::to_string(g.lr) + " -M 0.2 -N " +
        std::to_string(g.epochs) + " -H a 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string out;
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
    ::pclose(p);
    const auto cv = out.find("Stratified cross-validation");
    ASSERT_NE(cv, std::string::npos) << out;
    std::stringstream ss(out.substr(cv));
    std::string line;
    double pc = -1, mae = -1, rae = -1;
    while (std::getline(ss, line)) {
      std::stringstream ls(line);
      std::string a, b, c, d;
      ls >> a >> b >> c;
      if (a == "Correctly") {
        ls >> d >> d;
        pc = std::stod(d);
      } else if (a == "Mean" && b == "absolute") {
        ls >> d;
        mae = std::stod(d);
      } else if (a == "Relative" && b == "absolute") {
        ls >> d;
        rae = std::stod(d);
      }
    }
    EXPECT_NEAR(pc, g.pc, 1e-9) << g.file;
    EXPECT_NEAR(mae, g.mae, 1e-9) << g.file;
    EXPECT_NEAR(rae, g.rae, 1e-9) << g.file;
  }
}

}  // namespace
}  // namespace sv

namespace sv {
namespace {

// The fast mode is not bit-exact; its accuracy must be statistically the same as Weka's.
TEST(FastMode, AccuracyIsStatisticallyIndistinguishableFromWekaExact) {
  for (const char* file : {"img100.arff", "us60.arff"}) {
    ExperimentConfig c;
    c.datasets = {DataDir() / file};
    c.learning_rates = {0.3};
    c.epochs = {100};
    c.baseline_lr = 0.3;
    c.baseline_epochs = 100;
    c.runs = 10;
    std::vector<double> exact, fast;
    for (bool f : {false, true}) {
      c.fast = f;
      const fs::path out =
          fs::temp_directory_path() / (std::string("sv_fastmode_") + (f ? "f" : "w"));
      fs::remove_all(out);
      RunExperiment(c, out);
      const auto rep = SummariseExperiment(c, {out});
      (f ? fast : exact) = rep.cells.at(0).percent_correct;
      fs::remove_all(out);
    }
    ASSERT_EQ(exact.size(), 100u);
    const TTestResult t = CorrectedPairedTTest(fast, exact, 1.0 / 9);
    EXPECT_GT(t.p_value, 0.05) << file << ": mean difference " << t.mean_difference;
    EXPECT_LT(std::abs(t.mean_difference), 3.0) << file;
  }
}

}  // namespace
}  // namespace sv
