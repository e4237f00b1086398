// RunLog: what each call writes, read back through the checking MCAP reader.

#include "sonarvision/nav/run_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "sonarvision/log/mcap.h"
#include "sonarvision/nav/nav_worlds.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

namespace fs = std::filesystem;

std::map<std::string, std::vector<nlohmann::json>> ReadAll(const fs::path& p) {
  std::map<std::string, std::vector<nlohmann::json>> out;
  McapReader(p).ForEachMessage([&](const McapMessageView& m) {
    out[m.channel->topic].push_back(nlohmann::json::parse(m.data));
  });
  return out;
}

TEST(RunLog, EveryCallIsAMessageWithItsNumbersToSixDecimals) {
  const fs::path p = fs::temp_directory_path() / "sv_run_log_test.mcap";
  const World w = LoadNavWorld("builtin:door");
  {
    RunLog log(p, w, "", {});
    log.Pose(1.5, {1.25, -0.000004, 3.0});
    OdometryReading o;
    o.pose = {-12.3456789, 0.1, -3.14159265};
    o.forward_mps = std::numeric_limits<double>::quiet_NaN();  // JSON has no NaN: null
    log.Odometry(1.5, o);
    RangeReading r;
    r.transducer = 5;
    r.range_m = 2.0000004;
    log.Range(1.55, r);
    log.Step(1.6, {0.3, -0.25}, {2e13, 0.5, 0.0}, o);  // huge values keep every digit
    RangeFix f;
    f.range_m.fill(5.0);
    f.valid.fill(true);
    log.Filtered(1.65, f);
    LandmarkFix l;
    l.source = LandmarkSource::kDetected;
    l.single_circle = true;
    l.lone_uv = {0.25, -0.1};
    l.lone_depth_m = 2.05;
    log.Landmark(1.66, l);
    log.Event(1.7, "warning", "test", "a \"quoted\" message");
    log.Close();
    EXPECT_THROW(log.Pose(2.0, {}), InternalError);
  }
  auto m = ReadAll(p);
  ASSERT_EQ(m["/robot/pose"].size(), 2u);
  const nlohmann::json& pose = m["/robot/pose"][0];
  EXPECT_EQ(pose["timestamp"]["sec"], 1);
  EXPECT_EQ(pose["timestamp"]["nsec"], 500000000);
  EXPECT_DOUBLE_EQ(pose["pose"]["position"]["x"].get<double>(), 1.25);
  EXPECT_DOUBLE_EQ(pose["pose"]["position"]["y"].get<double>(), -0.000004);
  EXPECT_NEAR(pose["pose"]["orientation"]["z"].get<double>(), std::sin(1.5), 1e-6);
  EXPECT_DOUBLE_EQ(m["/robot/pose"][1]["pose"]["position"]["x"].get<double>(), 2e13);
  ASSERT_EQ(m["/robot/odometry"].size(), 2u);
  const nlohmann::json& odo = m["/robot/odometry"][0];
  EXPECT_DOUBLE_EQ(odo["x_m"].get<double>(), -12.345679);  // rounded to the micrometre
  EXPECT_DOUBLE_EQ(odo["heading_rad"].get<double>(), -3.141593);
  EXPECT_TRUE(odo["forward_mps"].is_null());
  ASSERT_EQ(m["/sonar/raw"].size(), 1u);
  EXPECT_EQ(m["/sonar/raw"][0]["transducer"], 5);
  EXPECT_DOUBLE_EQ(m["/sonar/raw"][0]["range_m"].get<double>(), 2.0);
  ASSERT_EQ(m["/cmd_vel"].size(), 1u);
  EXPECT_DOUBLE_EQ(m["/cmd_vel"][0]["turn_radps"].get<double>(), -0.25);
  ASSERT_EQ(m["/sonar/filtered"].size(), 1u);
  EXPECT_EQ(m["/sonar/filtered"][0]["range_m"].size(), 8u);
  ASSERT_EQ(m["/landmark"].size(), 1u);
  EXPECT_EQ(m["/landmark"][0]["single_circle"], true);
  EXPECT_DOUBLE_EQ(m["/landmark"][0]["lone_uv"][0].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(m["/landmark"][0]["lone_depth_m"].get<double>(), 2.05);
  ASSERT_EQ(m["/events"].size(), 1u);
  EXPECT_EQ(m["/events"][0]["message"], "a \"quoted\" message");
  EXPECT_EQ(m["/events"][0]["level"], 3);
  EXPECT_EQ(m["/world"].size(), 1u);
  // log replay's reader sees the poses and the ranges.
  const RunLogReplay replay = ReadRunLog(p);
  ASSERT_EQ(replay.poses.size(), 2u);
  EXPECT_NEAR(replay.poses[0].pose.heading_rad, 3.0, 1e-5);
  ASSERT_EQ(replay.ranges.size(), 1u);
  EXPECT_EQ(replay.ranges[0].second.transducer, 5);
  fs::remove(p);
}

TEST(RunLog, ALogNeverClosedLeavesNoFile) {
  const fs::path p = fs::temp_directory_path() / "sv_run_log_unclosed.mcap";
  fs::remove(p);
  {
    RunLog log(p, World{}, "", {});
    for (int i = 0; i < 2000; ++i) log.Range(i * 0.04, RangeReading{});
  }
  EXPECT_FALSE(fs::exists(p));
}

}  // namespace
}  // namespace sv
