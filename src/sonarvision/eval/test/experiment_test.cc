#include "sonarvision/eval/experiment.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sonarvision/core/error.h"
#include "sonarvision/core/rng.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/eval/arff.h"
#include "sonarvision/eval/experiment_report.h"

namespace sv {
namespace {

namespace fs = std::filesystem;

fs::path MakeData() {
  Dataset d;
  d.relation = "toy";
  d.attributes = {{"x", false, {}}, {"y", false, {}}, {"c", true, {"p", "q"}}};
  d.class_index = 2;
  Rng r(2);
  for (int i = 0; i < 40; ++i) {
    const int c = i % 2;
    d.Add({r.Normal(c, 0.8), r.Normal(-c, 0.8), double(c)});
  }
  const fs::path p = fs::temp_directory_path() / "sv_experiment_toy.arff";
  WriteArff(d, p);
  return p;
}

ExperimentConfig Grid(const fs::path& data, int jobs) {
  ExperimentConfig c;
  c.datasets = {data};
  c.learning_rates = {0.3, 0.9};
  c.epochs = {5, 20};
  c.runs = 3;
  c.folds = 4;
  c.baseline_epochs = 5;
  c.jobs = jobs;
  return c;
}

TEST(Experiment, ThreadsDoNotChangeTheResults) {
  const fs::path data = MakeData();
  const fs::path a = fs::temp_directory_path() / "sv_exp_j1",
                 b = fs::temp_directory_path() / "sv_exp_j2";
  fs::remove_all(a);
  fs::remove_all(b);
  EXPECT_EQ(RunExperiment(Grid(data, 1), a), 6);
  EXPECT_EQ(RunExperiment(Grid(data, 2), b), 6);
  const auto ra = SummariseExperiment(Grid(data, 1), {a});
  const auto rb = SummariseExperiment(Grid(data, 2), {b});
  ASSERT_EQ(ra.cells.size(), 4u);
  for (std::size_t i = 0; i < ra.cells.size(); ++i) {
    EXPECT_EQ(ra.cells[i].percent_correct, rb.cells[i].percent_correct);
    EXPECT_EQ(ra.cells[i].percent_correct.size(), 12u);  // 3 runs x 4 folds
  }
  EXPECT_TRUE(ra.missing_units.empty());
  // Resuming finds everything done.
  EXPECT_EQ(RunExperiment(Grid(data, 2), b), 0);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Experiment, ShardsSplitTheUnits) {
  const fs::path data = MakeData();
  const fs::path s0 = fs::temp_directory_path() / "sv_exp_s0";
  fs::remove_all(s0);
  ExperimentConfig c = Grid(data, 1);
  c.shard_count = 2;
  EXPECT_EQ(RunExperiment(c, s0), 3);
  EXPECT_EQ(SummariseExperiment(c, {s0}).missing_units.size(), 3u);
  c.shard_index = 2;
  EXPECT_THROW_WITH(RunExperiment(c, s0), InputError, "--shard: expected I/N");
  fs::remove_all(s0);
}

TEST(Experiment, FastModeResultsDoNotDependOnHowRunsAreBatched) {
  // The fast mode trains the folds of several runs 16 at a time. Whole, in two shards (other
  // batches), resumed after losing a run, and with two threads: the same figures, fold by fold.
  const fs::path data = MakeData();
  ExperimentConfig c = Grid(data, 1);
  c.fast = true;
  c.runs = 6;  // 24 folds of one rate: a batch of 16 and one of 8
  const fs::path whole = fs::temp_directory_path() / "sv_exp_fast_whole",
                 split = fs::temp_directory_path() / "sv_exp_fast_split";
  fs::remove_all(whole);
  fs::remove_all(split);
  EXPECT_EQ(RunExperiment(c, whole), 12);
  ExperimentConfig s = c;
  s.shard_count = 2;
  s.jobs = 2;
  for (int i = 0; i < 2; ++i) {
    s.shard_index = i;
    EXPECT_EQ(RunExperiment(s, split), 6);
  }
  // Lose one run and resume: it is recomputed alone.
  fs::path lost;
  for (const auto& e : fs::directory_iterator(split / "cells"))
    if (e.path().filename().string().find("__lr0.9__run4.json") != std::string::npos)
      lost = e.path();
  ASSERT_FALSE(lost.empty());
  fs::remove(lost);
  EXPECT_EQ(RunExperiment(c, split), 1);
  const auto a = SummariseExperiment(c, {whole});
  const auto b = SummariseExperiment(c, {split});
  ASSERT_EQ(a.cells.size(), 4u);
  for (std::size_t i = 0; i < a.cells.size(); ++i) {
    EXPECT_EQ(a.cells[i].percent_correct.size(), 24u);  // 6 runs x 4 folds
    EXPECT_EQ(a.cells[i].percent_correct, b.cells[i].percent_correct) << i;
    EXPECT_EQ(a.cells[i].mean, b.cells[i].mean) << i;
  }
  EXPECT_EQ(a.roc, b.roc);
  fs::remove_all(whole);
  fs::remove_all(split);
}

TEST(Experiment, AShardWithoutUnitsReportsEveryCellMissing) {
  const fs::path data = MakeData();
  const fs::path out = fs::temp_directory_path() / "sv_exp_empty_shard";
  fs::remove_all(out);
  ExperimentConfig c = Grid(data, 1);
  c.learning_rates = {0.3};
  c.runs = 2;
  c.shard_index = 3;
  c.shard_count = 4;  // units 0 and 1 go to shards 0 and 1
  EXPECT_EQ(RunExperiment(c, out), 0);
  const ExperimentReport rep = WriteExperimentReport(
      c, {out}, out, [](const std::string&, const RocCurves&, const fs::path&, const fs::path&) {});
  EXPECT_EQ(rep.missing_units.size(), 2u);
  std::ifstream md(out / "tables.md");
  std::stringstream ss;
  ss << md.rdbuf();
  EXPECT_NE(ss.str().find("| Success rate (%) [LR = 0.3] | - | - |"), std::string::npos)
      << ss.str();
}

TEST(Experiment, ReportWritesTablesAndAPicturePerDataSet) {
  const fs::path data = MakeData();
  const fs::path out = fs::temp_directory_path() / "sv_exp_report";
  fs::remove_all(out);
  ExperimentConfig c = Grid(data, 2);
  c.baseline_lr = 0.3;
  RunExperiment(c, out);
  std::vector<std::string> titles;
  std::vector<fs::path> pictures;
  const ExperimentReport rep =
      WriteExperimentReport(c, {out}, out,
                            [&](const std::string& title, const RocCurves& curves,
                                const fs::path& png, const fs::path& svg) {
                              titles.push_back(title);
                              pictures.insert(pictures.end(), {png, svg});
                              EXPECT_EQ(curves.size(), 2u);  // one per class
                            });
  EXPECT_EQ(rep.cells.size(), 4u);
  EXPECT_EQ(titles, std::vector<std::string>{"ROC, sv_experiment_toy (run 1, lr 0.30, 5 epochs)"});
  EXPECT_EQ(pictures, (std::vector<fs::path>{out / "roc_sv_experiment_toy.png",
                                             out / "roc_sv_experiment_toy.svg"}));
  for (const char* f : {"tables.md", "cells.csv", "results.json"}) EXPECT_TRUE(fs::exists(out / f));
  std::ifstream md(out / "tables.md");
  std::stringstream ss;
  ss << md.rdbuf();
  EXPECT_NE(ss.str().find("| Success rate (%) [LR = 0.9] |"), std::string::npos);
  EXPECT_NE(ss.str().find("## sv_experiment_toy, learning rate 0.3: statistics"),
            std::string::npos);
  EXPECT_EQ(ExperimentReportNote(rep, out), "wrote " + (out / "tables.md").string() +
                                                ", cells.csv, results.json and ROC pictures\n");
  ExperimentReport partial = rep;
  partial.missing_units = {"a", "b"};
  EXPECT_EQ(ExperimentReportNote(partial, out),
            "2 units still missing (other shards?); partial tables in " +
                (out / "tables.md").string() + "\n");
  // The directory knows its grid.
  const ExperimentConfig back = ReadExperimentConfig(out);
  EXPECT_EQ(back.learning_rates, c.learning_rates);
  EXPECT_EQ(back.epochs, c.epochs);
  EXPECT_EQ(back.baseline_lr, 0.3);
  EXPECT_THROW_WITH(ReadExperimentConfig(out / "cells"), InputError,
                    "cells/experiment.json: cannot open");
  fs::remove_all(out);
}

}  // namespace
}  // namespace sv
