#include "sonarvision/shapes/scenario_set.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sonarvision/core/data_dir.h"
#include "sonarvision/core/error.h"
#include "sonarvision/core/shard.h"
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

// A dataset's partial whose unit files were changed by hand: one line naming the unit.
TEST(ScenarioSet, DatasetMergeRefusesMalformedUnits) {
  ScenarioDatasetConfig c;
  c.data.samples = 2;
  c.jobs = 1;
  const fs::path dir = fs::temp_directory_path() / "sv_scenario_dataset_units";
  fs::remove_all(dir);
  const PartialHeader h = ScenarioDatasetPartialHeader(c, {}, ShardSpec{});
  ASSERT_EQ(RunScenarioDatasetShard(c, 12, h, dir), 12);
  int runs = 0;
  const Dataset whole = MergeScenarioDatasetShards(c, h, {dir}, &runs);
  EXPECT_EQ(whole.size(), 2u);
  EXPECT_EQ(whole.rows, CollectScenarioDataset(c, {}).rows);
  auto merge_with = [&](std::size_t k, const std::string& text) {
    const fs::path f = PartialUnitPath(dir, k);
    std::string before;
    {
      std::ifstream in(f);
      std::getline(in, before);
    }
    std::ofstream(f) << text;
    std::string error;
    try {
      MergeScenarioDatasetShards(c, h, {dir});
    } catch (const InputError& e) {
      error = e.what();
    }
    std::ofstream(f) << before << "\n";
    return error;
  };
  EXPECT_EQ(merge_with(0, R"({"seed":7,"sample":true,"class":"triangle","features":[]})"),
            "unit 0 of the partials: seed 7, not 1000");
  EXPECT_EQ(merge_with(1, R"({"seed":1001,"sample":true,"class":"circle","features":[1]})"),
            "unit 1 of the partials: a sample of class 'circle' with 1 features, not 8");
  EXPECT_NE(merge_with(0, R"({"seed":1000,"class":"triangle"})")
                .find("unit 0 of the partials: malformed dataset run"),
            std::string::npos);
  EXPECT_EQ(MergeScenarioDatasetShards(c, h, {dir}).rows, whole.rows);
}

}  // namespace
}  // namespace sv
