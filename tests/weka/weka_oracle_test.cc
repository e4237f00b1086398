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

#include "sonarvision/eval/arff.h"
#include "sonarvision/eval/experiment.h"
#include "sonarvision/eval/mlp_cv.h"
#include "sonarvision/eval/stats.h"

namespace sv {
namespace {

namespace fs = std::filesystem;

fs::path DataDir() {
  const char* d = std::getenv("SV_DATA_DIR");
  return fs::path(d ? d : "data") / "weka";
}

struct Golden {
  std::string file;
  double lr;
  int epochs;
  double pc, mae, rae, wf, wauc;
};

std::vector<Golden> ReadGolden() {
  std::ifstream in(DataDir() / "golden.tsv");
  std::string line;
  std::getline(in, line);  // header
  std::vector<Golden> g;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    Golden r;
    ss >> r.file >> r.lr >> r.epochs >> r.pc >> r.mae >> r.rae >> r.wf >> r.wauc;
    g.push_back(r);
  }
  return g;
}

// Weka prints with Utils.doubleToString(x, 4) (or 3 decimals in the per-class table).
double Printed(double v, int decimals) {
  const double s = std::pow(10.0, decimals);
  return std::round(v * s) / s;
}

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
