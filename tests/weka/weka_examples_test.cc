// `mlp cv` against Weka 3.6 on the example data sets of Debian's weka package
// (/usr/share/doc/weka/examples): data/weka/golden_examples.tsv holds Weka's printed -x 10 -s 1
// figures at learning rates 0.3 and 0.9, at 25 and 500 epochs for the small sets and 25 for the
// larger ones (made by Weka itself with
// scripts/make_weka_examples_golden.sh); every figure must agree to the digits Weka prints.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sonarvision/eval/arff.h"
#include "sonarvision/eval/experiment.h"
#include "sonarvision/eval/mlp_cv.h"
#include "weka_golden.h"

namespace sv {
namespace {

namespace fs = std::filesystem;

const fs::path kExamples = "/usr/share/doc/weka/examples";
// The rows of golden_examples.tsv (data sets x learning rates x epoch counts).
constexpr std::size_t kConfigurations = 10 * 4 + 6 * 2;

using weka_test::DataDir;
using weka_test::Golden;
using weka_test::Printed;

std::vector<Golden> ReadGolden() {
  return weka_test::ReadGolden(DataDir() / "golden_examples.tsv");
}

TEST(WekaExamples, EveryExampleDataSetMatchesWekasPrintedDigits) {
  if (!fs::exists(kExamples / "iris.arff"))
    GTEST_SKIP() << "Debian's weka package is not installed";
  const auto golden = ReadGolden();
  ASSERT_EQ(golden.size(), kConfigurations)
      << "data/weka/golden_examples.tsv missing or incomplete";
  // One run per (file, rate) to the longest epoch count; the shorter ones are its snapshots.
  std::map<std::pair<std::string, double>, std::vector<int>> runs;
  for (const auto& g : golden) runs[{g.file, g.lr}].push_back(g.epochs);
  std::map<std::pair<std::string, double>, std::map<int, CvResult>> store;
  for (const auto& [key, epochs] : runs) {
    MlpConfig c;
    c.learning_rate = key.second;
    c.momentum = 0.2;
    c.hidden = "a";
    store[key] = CrossValidateMlp(ReadDataset(kExamples / key.first), c, epochs, 10, 1);
  }
  int matched = 0;
  for (const auto& g : golden) {
    const Evaluation& e = store.at({g.file, g.lr}).at(g.epochs).pooled;
    SCOPED_TRACE(g.file + " L=" + std::to_string(g.lr) + " N=" + std::to_string(g.epochs));
    EXPECT_NEAR(Printed(e.PercentCorrect(), 4), g.pc, 1e-9);
    EXPECT_NEAR(Printed(e.MeanAbsoluteError(), 4), g.mae, 1e-9);
    EXPECT_NEAR(Printed(e.RelativeAbsoluteError(), 4), g.rae, 1e-9);
    EXPECT_NEAR(Printed(e.WeightedFMeasure(), 3), g.wf, 1e-9);
    EXPECT_NEAR(Printed(e.WeightedAreaUnderRoc(), 3), g.wauc, 1e-9);
    matched += Printed(e.PercentCorrect(), 4) == g.pc && Printed(e.MeanAbsoluteError(), 4) == g.mae;
  }
  std::printf("%d of %zu configurations agree with Weka\n", matched, golden.size());
}

// Weka's Experimenter on two example sets (golden_examples_experimenter.tsv: every fold of runs
// 1..10 of 10-fold CV at lr 0.3 and 0.9, 25 epochs) against `experiment` in the Weka-exact mode,
// fold by fold.
TEST(WekaExamples, ExperimenterFoldByFold) {
  if (!fs::exists(kExamples / "iris.arff"))
    GTEST_SKIP() << "Debian's weka package is not installed";
  const char* d = std::getenv("SV_DATA_DIR");
  std::ifstream in(fs::path(d ? d : "data") / "weka" / "golden_examples_experimenter.tsv");
  std::string line;
  std::getline(in, line);  // header
  const char* names[] = {"percent_correct", "mae",       "rae",         "f_first",
                         "f_weighted",      "auc_first", "auc_weighted"};
  std::map<std::tuple<std::string, double, int, int>, std::map<std::string, double>> weka;
  std::set<std::pair<std::string, double>> schemes;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string file;
    double lr, train, test;
    int epochs, run, fold;
    ss >> file >> lr >> epochs >> run >> fold >> train >> test;
    auto& m = weka[{file, lr, run, fold}];
    for (const char* n : names) ss >> m[n];
    schemes.insert({file, lr});
  }
  ASSERT_EQ(weka.size(), 400u);  // 2 data sets x 2 rates x 10 runs x 10 folds
  int compared = 0;
  for (const auto& [file, lr] : schemes) {
    ExperimentConfig c;
    c.datasets = {kExamples / file};
    c.learning_rates = {lr};
    c.epochs = {25};
    c.baseline_lr = lr;
    c.baseline_epochs = 25;
    c.runs = 10;
    c.folds = 10;
    const fs::path out = fs::temp_directory_path() / ("sv_weka_examples_exp_" + file);
    fs::remove_all(out);
    RunExperiment(c, out);
    for (const auto& unit : fs::directory_iterator(out / "cells")) {
      const nlohmann::json u = nlohmann::json::parse(std::ifstream(unit.path()));
      const int run = u.at("run").get<int>();
      const auto& records = u.at("records").at("25");
      ASSERT_EQ(records.size(), 10u);
      for (int k = 0; k < 10; ++k) {
        for (const auto& [metric, value] : weka.at({file, lr, run, k + 1})) {
          EXPECT_NEAR(records[k].at(metric).get<double>(), value,
                      1e-9 * std::max(1.0, std::abs(value)))
              << file << " lr " << lr << " run " << run << " fold " << k + 1 << " " << metric;
          ++compared;
        }
      }
    }
    fs::remove_all(out);
  }
  EXPECT_EQ(compared, 2800);
}

}  // namespace
}  // namespace sv
