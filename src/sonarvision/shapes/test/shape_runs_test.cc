#include "sonarvision/shapes/shape_runs.h"

#include <gtest/gtest.h>

namespace sv {
namespace {

TEST(ShapeRuns, RunsAreReproducibleAndCarryTheirTruth) {
  ShapeRunConfig c;
  c.scenario = Scenario::kRuc;
  c.seed = 3;
  const ShapeRunResult a = RunShapeScenario(c), b = RunShapeScenario(c);
  EXPECT_EQ(a.acquisition.features, b.acquisition.features);
  EXPECT_EQ(a.trajectory.size(), b.trajectory.size());
  EXPECT_EQ(ToJson(a).dump(), ToJson(b).dump());
}

TEST(ShapeRuns, DatasetsAreBalancedAndIndependentOfJobs) {
  ShapeRunConfig c;
  const Dataset one = CollectShapeDataset(Scenario::kRuc, 6, 100, true, c, 1, nullptr);
  const Dataset two = CollectShapeDataset(Scenario::kRuc, 6, 100, true, c, 2, nullptr);
  ASSERT_EQ(one.size(), 6u);
  EXPECT_EQ(one.rows, two.rows);
  int tri = 0;
  for (std::size_t i = 0; i < one.size(); ++i) tri += one.ClassValue(i) == 0;
  EXPECT_EQ(tri, 3);
  EXPECT_EQ(one.attributes.size(), 14u);
  EXPECT_EQ(ShapeDatasetHeader(Scenario::kRu).attributes.size(), 9u);
}

}  // namespace
}  // namespace sv
