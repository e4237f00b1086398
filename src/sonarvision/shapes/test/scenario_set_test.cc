#include "sonarvision/shapes/scenario_set.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sonarvision/core/data_dir.h"
#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

namespace fs = std::filesystem;

TEST(ScenarioSet, DefaultsComeFromTheDataFolder) {
  EXPECT_EQ(DefaultShapeModel(Scenario::kRu), DataDir() / "models" / "shapes-ultrasonic.json");
  EXPECT_EQ(DefaultShapeModel(Scenario::kRuc), DataDir() / "models" / "shapes-image.json");
  EXPECT_EQ(DefaultShapeCascade(), DataDir() / "cascades" / "shapes.xml");
}

TEST(ScenarioSet, RunsWriteTheirPicturesAndSummary) {
  ScenarioSetConfig c;
  c.scenario = Scenario::kRu;
  c.runs = 2;
  c.seed = 1;
  c.pictures = 1;
  c.out = fs::temp_directory_path() / "sv_scenario_set";
  fs::remove_all(c.out);
  int last = 0;
  const ScenarioSetReport r = RunScenarioSet(c, [&](int done) { last = done; });
  EXPECT_EQ(last, 2);
  EXPECT_EQ(r.summary.runs, 2);
  EXPECT_EQ(r.classified, fs::exists(DefaultShapeModel(Scenario::kRu)));
  EXPECT_EQ(r.json["per_run"].size(), 2u);
  EXPECT_TRUE(fs::exists(c.out / "run-1.png"));
  EXPECT_FALSE(fs::exists(c.out / "run-2.png"));
  std::ifstream in(c.out / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(in), r.json);
}

TEST(ScenarioSet, AModelOrCascadeThatDoesNotLoadStopsBeforeAnyRun) {
  ScenarioSetConfig c;
  c.model = (fs::temp_directory_path() / "sv_no_model.json").string();
  c.out = fs::temp_directory_path() / "sv_scenario_set_bad";
  fs::remove_all(c.out);
  EXPECT_THROW_WITH(RunScenarioSet(c, {}), InputError, "sv_no_model.json");
  c.model.clear();
  c.scenario = Scenario::kRc;
  c.cascade = (fs::temp_directory_path() / "sv_no_cascade.xml").string();
  EXPECT_THROW_WITH(RunScenarioSet(c, {}), InputError, "sv_no_cascade.xml");
  EXPECT_FALSE(fs::exists(c.out));
  ScenarioDatasetConfig dc;
  dc.data.samples = 1;
  EXPECT_THROW_WITH(CollectScenarioDataset(dc, {}), InputError, "--samples: must be >= 2");
}

}  // namespace
}  // namespace sv
