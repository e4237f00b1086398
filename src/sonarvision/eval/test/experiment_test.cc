#include "sonarvision/eval/experiment.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "sonarvision/core/error.h"
#include "sonarvision/core/rng.h"
#include "sonarvision/eval/arff.h"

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
  EXPECT_THROW(RunExperiment(c, s0), InputError);
  fs::remove_all(s0);
}

}  // namespace
}  // namespace sv
