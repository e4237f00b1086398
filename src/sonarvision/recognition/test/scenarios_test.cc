#include "sonarvision/recognition/scenarios.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/objdetect.hpp>
#include <string>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/shapes/shape_worlds.h"
#include "sonarvision/sim/nxt_sim.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

// One object straight ahead of the robot in an otherwise empty arena.
World Ahead(const std::string& shape) {
  return ParseWorldYaml(OneObjectArenaYaml(shape, 10), "test.yaml", ".");
}

ScenarioConfig Straight() {
  ScenarioConfig c;
  c.wander_min_s = c.wander_max_s = 100;  // one long first leg: straight at the object
  c.max_time_s = 30;
  return c;
}

TEST(Scenarios, RuStopsAtTwentyCentimetresAndScansTheOutline) {
  for (const char* shape : {"box", "pyramid"}) {
    SCOPED_TRACE(shape);
    NxtSim nxt(Ahead(shape), {0.7, 1.5, 0.0}, NxtSimConfig{}, 3);
    Rng rng(1);
    const Acquisition a = RunScenario(Scenario::kRu, nxt, Straight(), rng);
    ASSERT_TRUE(a.acquired) << a.failure;
    EXPECT_LE(a.stop_reading_cm, 20);
    ASSERT_EQ(a.features.size(), 8u);
    EXPECT_FALSE(a.scan.wide);
    EXPECT_EQ(nxt.collisions(), 0);
    // Stopped in front of it: the sensor 12-26 cm from the object's near face.
    const double gap = 1.5 - 0.08 - nxt.SensorOrigin().x;
    EXPECT_GT(gap, 0.12);
    EXPECT_LT(gap, 0.26);
  }
}

// The shipped detector (data/cascades/shapes.xml).
cv::CascadeClassifier ShippedCascade() {
  const char* data = std::getenv("SV_DATA_DIR");
  cv::CascadeClassifier c;
  if (data != nullptr) c.load(std::string(data) + "/cascades/shapes.xml");
  return c;
}

TEST(Scenarios, RucTracksTheObjectAndTakesItsPicture) {
  cv::CascadeClassifier cascade = ShippedCascade();
  ASSERT_FALSE(cascade.empty());
  for (RucTracker tracker : {RucTracker::kCascade, RucTracker::kBlob}) {
    SCOPED_TRACE(ToString(tracker));
    NxtSim nxt(Ahead("pyramid"), {0.6, 1.3, 0.3}, NxtSimConfig{}, 5);  // off to one side, turned
    Rng rng(2);
    ScenarioConfig c = Straight();
    c.ruc_tracker = tracker;
    const Acquisition a = RunScenario(Scenario::kRuc, nxt, c, rng, &cascade);
    ASSERT_TRUE(a.acquired) << a.failure;
    EXPECT_LE(a.stop_reading_cm, 20);
    ASSERT_EQ(a.features.size(), 13u);
    EXPECT_EQ(a.frame.cols, 320);
    EXPECT_EQ(nxt.collisions(), 0);
    // The tracker turned it toward the object: it ends facing it.
    const Vec2 to = Vec2{1.5, 1.5} - nxt.pose().position();
    EXPECT_LT(std::abs(WrapAngle(std::atan2(to.y, to.x) - nxt.pose().heading_rad)), 0.35);
  }
}

TEST(Scenarios, RcStopsByItsRule) {
  cv::CascadeClassifier cascade = ShippedCascade();
  ASSERT_FALSE(cascade.empty());
  ScenarioConfig c = Straight();
  for (RcStop rule : {RcStop::kFrames, RcStop::kHits}) {
    SCOPED_TRACE(ToString(rule));
    NxtSim nxt(Ahead("box"), {0.3, 1.5, 0.0}, NxtSimConfig{}, 4);
    Rng rng(5);
    c.rc_stop = rule;
    const Acquisition a = RunScenario(Scenario::kRc, nxt, c, rng, &cascade);
    ASSERT_TRUE(a.acquired) << a.failure;
    ASSERT_EQ(a.features.size(), 13u);
    if (rule == RcStop::kFrames) {
      EXPECT_EQ(a.rc_frames, c.rc_min_frames);  // the first frame the run reaches 6
    } else {
      EXPECT_GE(a.rc_detections, c.rc_min_detections);
    }
  }
}

TEST(Scenarios, RuStopsAtAWallWithoutTouchingIt) {
  // The paper's footnote: in Ru the sonar alone cannot always tell an object from the
  // background. A wall met head on stops the robot at 20 cm like an object; its scan loses the
  // echo where the beam turns specular, so it looks like a wide object.
  const World empty = ParseWorldYaml(OneObjectArenaYaml("", 0), "empty.yaml", ".");
  NxtSim nxt(empty, {1.5, 1.5, 0.0}, NxtSimConfig{}, 1);
  Rng rng(3);
  const Acquisition a = RunScenario(Scenario::kRu, nxt, Straight(), rng);
  ASSERT_TRUE(a.acquired);
  EXPECT_LE(a.stop_reading_cm, 20);
  EXPECT_EQ(nxt.collisions(), 0);
  EXPECT_GT(3.0 - nxt.SensorOrigin().x, 0.12);
  // Tall: object cells up to the row below the top, which no object here reaches at 20 cm.
  int ones = 0;
  for (int v : a.scan.binary[1]) ones += v;
  EXPECT_GT(ones, 0);
}

TEST(Scenarios, RcWithoutACascadeIsAClearError) {
  NxtSim nxt(Ahead("box"), {0.7, 1.5, 0.0}, NxtSimConfig{}, 1);
  Rng rng(1);
  EXPECT_THROW_WITH(RunScenario(Scenario::kRc, nxt, ScenarioConfig{}, rng), InputError,
                    "needs a trained cascade (--cascade)");
  EXPECT_THROW_WITH(ParseScenario("rx"), InputError, "--scenario: must be ru, rc or ruc, not 'rx'");
  EXPECT_THROW_WITH(RunScenario(Scenario::kRuc, nxt, ScenarioConfig{}, rng), InputError,
                    "needs a trained cascade (--cascade)");
  EXPECT_EQ(ParseRcStop("hits"), RcStop::kHits);
  EXPECT_EQ(ParseRucTracker("blob"), RucTracker::kBlob);
  EXPECT_THROW_WITH(ParseRcStop("5"), InputError, "--rc-stop: must be frames or hits, not '5'");
  EXPECT_THROW_WITH(ParseRucTracker("kmeans"), InputError,
                    "--ruc-track: must be cascade or blob, not 'kmeans'");
}

}  // namespace
}  // namespace sv
