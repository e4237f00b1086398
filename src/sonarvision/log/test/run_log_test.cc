// RunLog: what each call writes, read back through the checking MCAP reader.

#include "sonarvision/log/run_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/log/cdr.h"
#include "sonarvision/log/mcap.h"
#include "sonarvision/log/ros2_msgs.h"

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
  RunLogScene w;
  w.name = "two walls";
  w.walls.push_back({{0, 0}, {4, 0}, 2.0, {}});
  w.walls.push_back({{4, 0}, {4, 3}, 2.0, {}});
  w.discs.push_back({{2, 0.01}, {0, 1}, 1.0, 0.1, {0, 0, 255}});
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

TEST(RunLog, ALogNeverClosedKeepsItsCompletedChunksAndRecovers) {
  const fs::path p = fs::temp_directory_path() / "sv_run_log_unclosed.mcap";
  const fs::path whole = fs::temp_directory_path() / "sv_run_log_recovered.mcap";
  fs::remove(p);
  {
    RunLogOptions o;
    o.chunk_bytes = 4096;
    RunLog log(p, RunLogScene{}, "walls: []\n", o);
    for (int i = 0; i < 2000; ++i) log.Range(i * 0.04, RangeReading{});
    // Destroyed without Close(), as a crash would leave it.
  }
  ASSERT_TRUE(fs::exists(p));
  EXPECT_THROW_WITH(McapReader{p}, McapError,  // no summary, no footer
                    p.string() + ": truncated (no trailing magic: the writer did not finish)");
  const McapReader torn(p, McapReadMode::kPrefix);
  EXPECT_FALSE(torn.info().complete);
  EXPECT_NE(torn.info().problem.find("offset"), std::string::npos) << torn.info().problem;
  EXPECT_GT(torn.info().messages, 1000u);
  EXPECT_EQ(torn.info().readable_bytes, torn.info().file_bytes);  // every chunk was flushed
  const McapRecovery rec = RecoverMcap(p, whole);
  EXPECT_EQ(rec.messages, torn.info().messages);
  const McapReader r(whole);  // whole and indexed
  EXPECT_TRUE(r.info().summary);
  EXPECT_EQ(r.info().messages, torn.info().messages);
  EXPECT_EQ(r.Attachment("world.yaml").value_or(""), "walls: []\n");
  fs::remove(p);
  fs::remove(whole);
}

// The ros2 profile: every message decodes as its standard type.
TEST(RunLog, Ros2ProfileWritesStandardTypesInCdr) {
  const fs::path p = fs::temp_directory_path() / "sv_run_log_ros2.mcap";
  {
    RunLogOptions o;
    o.profile = LogProfile::kRos2;
    RunLog log(p, RunLogScene{}, "", o);
    RangeReading r;
    r.transducer = 3;
    r.range_m = 1.25;
    log.Range(0.5, r);
    r.echo = false;
    log.Range(0.6, r);
    OdometryReading odo;
    odo.pose = {1.0, 2.0, 0.5};
    log.Step(0.7, {0.3, -0.1}, {1.5, 2.5, 0.25}, odo);
    log.Event(0.8, "warning", "driver", "stall");
    log.Close();
  }
  const McapReader reader(p);
  EXPECT_EQ(reader.info().profile, "ros2");
  std::map<std::string, McapChannelInfo> ch;
  for (const McapChannelInfo& c : reader.info().channels) ch[c.topic] = c;
  EXPECT_EQ(ch["/sonar/range_3"].schema_name, "sensor_msgs/msg/Range");
  EXPECT_EQ(ch["/sonar/range_3"].schema_encoding, "ros2msg");
  EXPECT_EQ(ch["/sonar/range_3"].message_encoding, "cdr");
  EXPECT_NE(
      ch["/sonar/range_3"].schema_data.find(std::string(80, '=') + "\nMSG: std_msgs/Header\n"),
      std::string::npos);
  EXPECT_NE(ch["/tf_static"].metadata["offered_qos_profiles"].find("durability: 1"),
            std::string::npos);
  EXPECT_NE(ch["/tf"].metadata["offered_qos_profiles"].find("durability: 2"), std::string::npos);
  std::vector<float> ranges;
  int tf_static = 0, rosout = 0;
  reader.ForEachMessage([&](const McapMessageView& m) {
    CdrReader c(m.data, m.channel->topic);
    if (m.channel->topic == "/sonar/range_3") {
      c.Time("stamp");
      EXPECT_EQ(c.Str("frame"), "sonar_3");
      EXPECT_EQ(c.U8("radiation_type"), 0);  // ULTRASOUND
      EXPECT_NEAR(c.F32("fov"), 30 * M_PI / 180, 1e-6);
      c.F32("min");
      c.F32("max");
      ranges.push_back(c.F32("range"));
    } else if (m.channel->topic == "/tf_static") {
      ++tf_static;
      EXPECT_EQ(c.U32("transforms"), 9u);  // the camera and 8 transducers
    } else if (m.channel->topic == "/rosout") {
      ++rosout;
      c.Time("stamp");
      EXPECT_EQ(c.U8("level"), 30);  // WARN
      EXPECT_EQ(c.Str("name"), "driver");
      EXPECT_EQ(c.Str("msg"), "stall");
    }
  });
  ASSERT_EQ(ranges.size(), 2u);
  EXPECT_FLOAT_EQ(ranges[0], 1.25f);
  EXPECT_TRUE(std::isinf(ranges[1]));  // no echo: +inf (REP 117)
  EXPECT_EQ(tf_static, 1);
  EXPECT_EQ(rosout, 1);
  const RunLogReplay replay = ReadRunLog(p);
  EXPECT_EQ(replay.profile, "ros2");
  ASSERT_EQ(replay.poses.size(), 1u);
  EXPECT_NEAR(replay.poses[0].pose.heading_rad, 0.25, 1e-9);
  ASSERT_EQ(replay.ranges.size(), 2u);
  EXPECT_FALSE(replay.ranges[1].second.echo);
  fs::remove(p);
}

// The ring's cones and echo points follow the poses once a simulated second, the frame tree
// with every pose.
TEST(RunLog, JsonProfileWritesTheConesOnceASecond) {
  const fs::path p = fs::temp_directory_path() / "sv_run_log_cones.mcap";
  {
    RunLog log(p, RunLogScene{}, "", {});
    RangeReading r;
    r.transducer = 0;
    r.range_m = 2.0;
    log.Range(0.05, r);
    for (int k = 1; k <= 30; ++k) log.Pose(0.1 * k, {0.0, 0.0, 0.0});
    log.Close();
  }
  auto m = ReadAll(p);
  EXPECT_EQ(m["/tf"].size(), 30u);
  ASSERT_EQ(m["/sonar/cones"].size(), 3u);  // at 0.1, 1.1 and 2.1 s
  EXPECT_EQ(m["/sonar/cones"][1]["entities"][0]["timestamp"]["sec"], 1);
  EXPECT_EQ(m["/sonar/points"].size(), 3u);
  fs::remove(p);
}

// The JSON profile's 3-D scene: the frame tree, the sonar cones and echo points in base_link,
// the camera's calibration.
TEST(RunLog, JsonProfileHasTheFrameTreeConesPointsAndCalibration) {
  const fs::path p = fs::temp_directory_path() / "sv_run_log_scene.mcap";
  {
    RunLog log(p, RunLogScene{}, "", {});
    RangeReading r;
    r.transducer = 3;
    r.range_m = 1.0;
    log.Range(0.1, r);
    log.Pose(0.2, {1.0, 2.0, 0.5});
    ImageBgr img;
    img.width = 8;
    img.height = 8;
    img.data.assign(8 * 8 * 3, 100);
    log.Image(0.3, img);
    log.Close();
  }
  auto m = ReadAll(p);
  ASSERT_EQ(m["/tf_static"].size(), 1u);
  EXPECT_EQ(m["/tf_static"][0]["transforms"].size(), 9u);
  EXPECT_EQ(m["/tf_static"][0]["transforms"][4]["child_frame_id"], "sonar_3");
  ASSERT_EQ(m["/tf"].size(), 1u);
  EXPECT_EQ(m["/tf"][0]["transforms"][0]["parent_frame_id"], "world");
  EXPECT_DOUBLE_EQ(m["/tf"][0]["transforms"][0]["translation"]["y"].get<double>(), 2.0);
  ASSERT_EQ(m["/sonar/cones"].size(), 1u);
  const auto& cones = m["/sonar/cones"][0]["entities"];
  ASSERT_EQ(cones.size(), 8u);
  EXPECT_EQ(cones[3]["frame_id"], "base_link");
  const auto& cone = cones[3]["cylinders"][0];
  EXPECT_DOUBLE_EQ(cone["size"]["z"].get<double>(), 1.0);  // as long as the range read
  EXPECT_EQ(cone["bottom_scale"], 0.0);                    // the apex at the transducer
  // 1 m of 5: mostly red; the others have no echo yet (grey, faint).
  EXPECT_NEAR(cone["color"]["r"].get<double>(), 0.8, 1e-9);
  EXPECT_LT(cones[0]["cylinders"][0]["color"]["a"].get<double>(), 0.2);
  ASSERT_EQ(m["/sonar/points"].size(), 1u);
  EXPECT_EQ(m["/sonar/points"][0]["data"].get<std::string>().size(), 16u);  // 12 bytes, base64
  ASSERT_EQ(m["/camera/calibration"].size(), 1u);
  EXPECT_EQ(m["/camera/calibration"][0]["K"].size(), 9u);
  EXPECT_EQ(m["/camera/calibration"][0]["width"], 320);
  fs::remove(p);
}

// A second destination (a live view's server) gets every message, on the table's channels; an
// empty path writes no file.
TEST(RunLog, WithoutAFileEveryMessageGoesToTheSecondSink) {
  struct Tap final : MessageSink {
    std::vector<std::pair<std::size_t, std::uint64_t>> got;
    void Put(std::size_t channel, std::uint64_t t_ns, std::string_view) override {
      got.emplace_back(channel, t_ns);
    }
  } tap;
  const auto table = RunChannelTable(LogProfile::kJson, RunLogScene{}, {});
  RunLogOptions o;
  o.also = &tap;
  RunLog log("", RunLogScene{}, "", o);
  log.Pose(1.5, Pose2{1, 2, 0});
  log.Close();
  EXPECT_EQ(log.stats().messages, 0u);
  std::vector<std::string> topics;
  for (const auto& [ch, t] : tap.got) {
    ASSERT_LT(ch, table.size());
    topics.push_back(table[ch].topic + "@" + std::to_string(t));
  }
  EXPECT_EQ(topics, (std::vector<std::string>{"/world@0", "/tf_static@0", "/robot/pose@1500000000",
                                              "/tf@1500000000"}));
}

TEST(Cdr, AlignsFromAfterTheEncapsulationHeader) {
  CdrWriter w;
  w.U8(7).F64(1.5).Str("ab").F32(2.0f);
  const std::string b = w.Done();
  // 4 header, 1 byte, 7 padding, 8 double, 4 length, "ab\0", 1 padding, 4 float.
  ASSERT_EQ(b.size(), 4u + 1 + 7 + 8 + 4 + 3 + 1 + 4);
  EXPECT_EQ(b.substr(0, 4), std::string("\x00\x01\x00\x00", 4));
  EXPECT_EQ(b[4], 7);
  CdrReader r(b, "test");
  EXPECT_EQ(r.U8("a"), 7);
  EXPECT_EQ(r.F64("b"), 1.5);
  EXPECT_EQ(r.Str("c"), "ab");
  EXPECT_EQ(r.F32("d"), 2.0f);
  EXPECT_THROW_WITH(r.F64("e"), InputError, "test: e: past the end");
  EXPECT_THROW_WITH(CdrReader(std::string("\x00\x00\x00\x00", 4), "big-endian"), InputError,
                    "big-endian: not little-endian CDR");
}

TEST(Ros2MessageDefinition, DependenciesOnceAfterTheirSeparator) {
  const std::string d = Ros2MessageDefinition("nav_msgs/msg/Odometry");
  EXPECT_EQ(d.rfind("std_msgs/Header header\n", 0), 0u);
  const std::string sep = std::string(80, '=') + "\nMSG: ";
  for (const char* dep :
       {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Pose", "geometry_msgs/Point",
        "geometry_msgs/Quaternion", "geometry_msgs/PoseWithCovariance", "geometry_msgs/Twist",
        "geometry_msgs/Vector3", "geometry_msgs/TwistWithCovariance"}) {
    const std::string block = sep + dep + "\n";
    EXPECT_NE(d.find(block), std::string::npos) << dep;
    EXPECT_EQ(d.find(block), d.rfind(block)) << dep << " twice";
  }
  EXPECT_THROW(Ros2MessageDefinition("foo_msgs/msg/Bar"), InternalError);
}

TEST(LogProfile, NamesAndTheFlagInItsError) {
  EXPECT_EQ(ParseLogProfile("ros2"), LogProfile::kRos2);
  EXPECT_EQ(McapProfileName(LogProfile::kJson), "");
  try {
    ParseLogProfile("ros1");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--log-profile"), std::string::npos);
  }
}

TEST(ReadRunLog, AForeignProfileNamesTheHeaderOffset) {
  const fs::path p = fs::temp_directory_path() / "sv_run_log_ros1.mcap";
  {
    McapWriterOptions o;
    o.profile = "ros1";
    McapWriter w(p, o);
    w.Close();
  }
  try {
    ReadRunLog(p);
    FAIL();
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("offset 8: header profile 'ros1'"), std::string::npos)
        << e.what();
  }
  fs::remove(p);
}

}  // namespace
}  // namespace sv
