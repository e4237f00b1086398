#include "sonarvision/shapes/shape_runs.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

// The shipped detector, which Ruc tracks with.
std::string ShippedCascadePath() {
  const char* data = std::getenv("SV_DATA_DIR");
  return data == nullptr ? std::string() : std::string(data) + "/cascades/shapes.xml";
}

TEST(ShapeRuns, RunsAreReproducibleAndCarryTheirTruth) {
  ShapeRunConfig c;
  c.scenario = Scenario::kRuc;
  c.cascade = ShippedCascadePath();
  c.seed = 3;
  const ShapeRunResult a = RunShapeScenario(c), b = RunShapeScenario(c);
  EXPECT_EQ(a.acquisition.features, b.acquisition.features);
  EXPECT_EQ(a.trajectory.size(), b.trajectory.size());
  EXPECT_EQ(ToJson(a).dump(), ToJson(b).dump());
}

// The next two run with the clean camera (NxtSimConfig{}), to keep them short; the first run
// above has the default webcam.
TEST(ShapeRuns, DatasetsAreBalancedAndIndependentOfJobs) {
  ShapeRunConfig c;
  c.sim = NxtSimConfig{};
  c.cascade = ShippedCascadePath();
  ShapeDatasetConfig dc;
  dc.scenario = Scenario::kRuc;
  dc.samples = 6;
  dc.seed = 100;
  const Dataset one = CollectShapeDataset(dc, c, 1, nullptr);
  const Dataset two = CollectShapeDataset(dc, c, 2, nullptr);
  ASSERT_EQ(one.size(), 6u);
  EXPECT_EQ(one.rows, two.rows);
  int tri = 0;
  for (std::size_t i = 0; i < one.size(); ++i) tri += one.ClassValue(i) == 0;
  EXPECT_EQ(tri, 3);
  EXPECT_EQ(one.attributes.size(), 14u);
  EXPECT_EQ(ShapeDatasetHeader(Scenario::kRu).attributes.size(), 9u);
}

TEST(ShapeRuns, TheBuilderKeepsHalfOfEachClassAndStopsWhenFull) {
  ShapeDatasetConfig dc;
  dc.samples = 4;
  ShapeDatasetBuilder b(dc);
  const std::vector<int> f = {1, 2, 3, 4, 5, 6, 7, 8};
  EXPECT_TRUE(b.Take(true, ShapeClass::kTriangle, f));
  EXPECT_TRUE(b.Take(false, ShapeClass::kRectangle, f));  // no sample: counted, not kept
  EXPECT_TRUE(b.Take(true, ShapeClass::kTriangle, f));
  EXPECT_TRUE(b.Take(true, ShapeClass::kTriangle, f));  // its class is full
  EXPECT_TRUE(b.Take(true, ShapeClass::kRectangle, f));
  EXPECT_FALSE(b.Take(true, ShapeClass::kRectangle, f));
  EXPECT_FALSE(b.Take(true, ShapeClass::kRectangle, f));  // full: not taken
  EXPECT_EQ(b.runs(), 6);
  ASSERT_EQ(b.dataset().size(), 4u);
  EXPECT_EQ(b.dataset().rows[0], (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 0}));
  EXPECT_EQ(b.dataset().rows[3].back(), 1.0);
  dc.samples = 3;
  EXPECT_THROW_WITH(ShapeDatasetBuilder{dc}, InputError, "--samples: must be even when balanced");
}

// Rc on two threads: each run has a classifier of its own (detectMultiScale keeps per-call
// state in the classifier, so one cannot be shared), so the runs equal the one-thread runs.
TEST(ShapeRuns, RcRunsOnThreadsEqualTheRunsOnOne) {
  const char* data = std::getenv("SV_DATA_DIR");
  ASSERT_NE(data, nullptr);
  ShapeRunConfig c;
  c.scenario = Scenario::kRc;
  c.sim = NxtSimConfig{};
  c.cascade = std::string(data) + "/cascades/shapes.xml";
  const auto one = RunShapeScenarios(c, 6, 1, 1, nullptr);
  const auto two = RunShapeScenarios(c, 6, 1, 2, nullptr);
  ASSERT_EQ(one.size(), two.size());
  int frames = 0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(ToJson(one[i]).dump(), ToJson(two[i]).dump()) << "run " << i;
    frames += one[i].acquisition.frames;
  }
  EXPECT_GT(frames, 6);  // the detector really ran
  c.cascade = std::string(data) + "/no-such-cascade.xml";
  try {
    RunShapeScenarios(c, 2, 1, 2, nullptr);
    ADD_FAILURE() << "a missing cascade must be an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-cascade.xml: not a loadable cascade"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sv
