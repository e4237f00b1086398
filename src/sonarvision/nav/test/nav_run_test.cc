#include "sonarvision/nav/nav_run.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/fusion/teacher.h"
#include "sonarvision/nav/nav_eval.h"
#include "sonarvision/nav/nav_worlds.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

TEST(NavRun, TheTeacherPassesTheBuiltinDoorAndSeesTheLandmark3To4mAhead) {
  TeacherPolicy teacher;
  const NavRunOutput out = RunNavigation("builtin:door", teacher, nullptr, NavRunConfig{});
  const NavRunMetrics& m = out.metrics;
  EXPECT_TRUE(m.has_door);
  EXPECT_TRUE(m.door_passed) << m.end;
  EXPECT_EQ(m.end, "door");
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GT(m.first_detection_m, 3.0);
  EXPECT_LT(m.first_detection_m, 4.2);
  EXPECT_GT(m.min_clearance_m, 0.0);
  EXPECT_FALSE(out.trace.robots[0].trace.empty());
}

TEST(NavRun, WithoutTheLandmarkItKeepsToTheCorridorCentre) {
  TeacherPolicy teacher;
  const NavRunOutput out = RunNavigation("builtin:door-plain", teacher, nullptr, NavRunConfig{});
  EXPECT_FALSE(out.metrics.has_door);
  EXPECT_EQ(out.metrics.end, "end");
  EXPECT_GE(out.metrics.centre_offset_mean_m, 0.0);
  EXPECT_LT(out.metrics.centre_offset_mean_m, 0.15);
  EXPECT_EQ(out.metrics.detections, 0);
}

TEST(NavRun, VirtualTimeRunsAreExactlyReproducible) {
  NavRunConfig c;
  c.seed = 42;
  c.record_samples = true;
  TeacherPolicy t1, t2, t3;
  const NavRunOutput a = RunNavigation("nav-obstacle:5", t1, &t1, c);
  const NavRunOutput b = RunNavigation("nav-obstacle:5", t2, &t2, c);
  ASSERT_EQ(a.trace.robots[0].trace.size(), b.trace.robots[0].trace.size());
  for (std::size_t i = 0; i < a.trace.robots[0].trace.size(); ++i) {
    EXPECT_EQ(a.trace.robots[0].trace[i].pose.x_m, b.trace.robots[0].trace[i].pose.x_m);
    EXPECT_EQ(a.trace.robots[0].trace[i].pose.y_m, b.trace.robots[0].trace[i].pose.y_m);
  }
  ASSERT_EQ(a.samples.size(), b.samples.size());
  EXPECT_EQ(a.samples.back().inputs, b.samples.back().inputs);
  c.seed = 43;  // another seed: another run
  const NavRunOutput d = RunNavigation("nav-obstacle:5", t3, nullptr, c);
  EXPECT_NE(a.trace.robots[0].trace.back().pose.x_m, d.trace.robots[0].trace.back().pose.x_m);
}

TEST(NavRun, FaultsAreAppliedAndReported) {
  NavRunConfig c;
  c.faults.hide = "both";
  c.max_time_s = 20;
  TeacherPolicy t;
  NavRunOutput out = RunNavigation("builtin:door", t, nullptr, c);
  EXPECT_EQ(out.metrics.detections, 0);  // nothing to see
  EXPECT_EQ(out.metrics.faults, "hide=both");
  EXPECT_EQ(out.metrics.collisions, 0);
  c.faults = {};
  c.faults.hide = "right";
  out = RunNavigation("builtin:door", t, nullptr, c);
  EXPECT_EQ(out.metrics.detections, 0);  // one circle is not the landmark
  c.faults = {};
  c.faults.frame_loss_prob = 1.0;
  out = RunNavigation("builtin:door", t, nullptr, c);
  EXPECT_EQ(out.metrics.frames, 0);
  c.faults = {};
  c.faults.dead_transducer = 3;
  c.faults.frame_delay_s = 0.3;
  c.max_time_s = 0;
  out = RunNavigation("builtin:door", t, nullptr, c);
  EXPECT_EQ(out.metrics.faults, "dead_transducer=3,frame_delay=0.30s");
  EXPECT_EQ(out.metrics.collisions, 0);
  NavFaults bad;
  bad.dead_transducer = 8;
  EXPECT_THROW_WITH(bad.Validate(), InputError, "--dead-transducer: must be -1 (none) or 0..7");
  bad = {};
  bad.hide = "top";
  try {
    bad.Validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--hide: must be left, right or both");
  }
}

TEST(NavRun, EdgeEchoesReachTheSonarModelAndTheReport) {
  NavRunConfig c;
  EXPECT_FALSE(NavSimConfig(c).sonar.edge_echoes);  // off in the navigation runs
  c.faults.edge_echoes = true;
  EXPECT_TRUE(NavSimConfig(c).sonar.edge_echoes);
  EXPECT_EQ(c.faults.Describe(), "edge_echoes");
}

TEST(NavRun, HideLandmarkLeavesOneCircleAsAPlainDecal) {
  const World w = LoadNavWorld("builtin:door");
  const World left_hidden = HideLandmark(w, "left");
  EXPECT_TRUE(left_hidden.landmarks.empty());
  ASSERT_EQ(left_hidden.decals.size(), w.decals.size() + 1);
  EXPECT_EQ(left_hidden.decals.back().center.x, w.landmarks[0].RightCircle().x);
  EXPECT_EQ(HideLandmark(w, "").landmarks.size(), 1u);
}

TEST(NavEval, SummaryCountsDoorsOnlyWhereTheLandmarkMarksOne) {
  std::vector<NavRunMetrics> runs(3);
  runs[0].has_door = true;
  runs[0].door_passed = true;
  runs[1].has_door = true;
  runs[2].centre_offset_mean_m = 0.1;
  runs[2].collisions = 2;
  const NavSummary s = Summarise("x", runs);
  EXPECT_EQ(s.door_runs, 2);
  EXPECT_DOUBLE_EQ(s.door_pass_rate, 0.5);
  EXPECT_EQ(s.collisions, 2);
  EXPECT_EQ(s.runs_with_collision, 1);
  EXPECT_DOUBLE_EQ(s.centre_offset_mean_m, 0.1);
}

TEST(NavTrain, TheModelIsAPureFunctionOfItsSeeds) {
  NavTrainConfig c;
  c.collect.runs = 1;
  c.collect.scenarios = {NavWorldKind::kDoor};
  c.collect.run.max_time_s = 12;
  c.collect.jobs = 2;
  c.dagger_rounds = 1;
  c.dagger_runs = 1;
  c.mlp.epochs = 2;
  const NavTrainResult a = TrainNavModel(c);
  const NavTrainResult b = TrainNavModel(c);
  ASSERT_EQ(a.rounds.size(), 2u);  // the teacher's data, then one DAgger round
  EXPECT_GT(a.rounds[1].rows, a.rounds[0].rows);
  EXPECT_EQ(a.policy->ToJson(), b.policy->ToJson());
  c.mlp.seed = 2;
  EXPECT_NE(TrainNavModel(c).policy->ToJson(), a.policy->ToJson());
}

}  // namespace
}  // namespace sv
