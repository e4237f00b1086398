// MobileSim's simulator commands as `sim serve` answers them (docs/arcos.md section 8):
// SIM_SET_POSE, SIM_RESET, SIM_STAT (the SIMSTAT packet with the true pose), SIM_MESSAGE,
// SIM_CTRL and SIM_EXIT, from a raw ARIA-style client and from the PioneerDriver.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

#include "aria_client.h"
#include "sonarvision/drivers/pioneer.h"
#include "sonarvision/robot/robot_params.h"
#include "sonarvision/sim/test/axis_sonar.h"

namespace sv {
namespace {

using namespace std::chrono_literals;
using test::AriaClient;
using test::ServedWorld;

constexpr double kPi = 3.141592653589793;

TEST(ArcosSimCommands, SetPoseThenSimStatReportsThePoseAndOdometryStays) {
  ServedWorld w;
  w.Start();
  AriaClient c(w.server->port(0));
  c.Open();
  ASSERT_TRUE(c.NextWithId(arcos::kSipStopped, 1000ms).has_value());
  c.Send(EncodeSimSetPose({4000, 2500, -30}));
  c.Send(EncodeCommand(arcos::kSimStat, 1));
  const auto pkt = c.NextWithId(arcos::kSimStatPac, 1000ms);
  ASSERT_TRUE(pkt.has_value());
  const SimStat st = DecodeSimStatBody(*pkt);
  EXPECT_EQ(st.truth, (SimPose{4000, 2500, -30}));
  EXPECT_EQ(st.flags, arcos::kSimStatHaveMap);
  EXPECT_EQ(st.real_interval_ms, 100);
  EXPECT_EQ(st.sim_interval_ms, 100);
  EXPECT_EQ(st.gps_good, -1);
  EXPECT_NEAR(w.server->truth(0).pose.heading_rad, -30 * kPi / 180, 1e-12);
  // The odometry is untouched: the SIPs still say (0, 0, 0).
  const auto sip = c.NextWithId(arcos::kSipStopped, 1000ms);
  ASSERT_TRUE(sip.has_value());
  EXPECT_EQ(DecodeSip(*sip).x, 0);
  EXPECT_EQ(DecodeSip(*sip).th, 0);
  // SIM_RESET: back at the start pose.
  const Pose2 start = w.sim.world().robots.at(0).start;
  c.Send(EncodeCommand(arcos::kSimReset));
  c.Send(EncodeCommand(arcos::kSimStat));  // no argument: one packet, as 1
  const auto back = c.NextWithId(arcos::kSimStatPac, 1000ms);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(DecodeSimStatBody(*back).truth.x_mm, std::lround(start.x_m * 1000));
  EXPECT_EQ(DecodeSimStatBody(*back).truth.y_mm, std::lround(start.y_m * 1000));
}

TEST(ArcosSimCommands, SimStatTwoStreamsOnePacketBeforeEachSipAndZeroStops) {
  ServedWorld w;
  w.Start();
  AriaClient c(w.server->port(0));
  c.Open();
  c.Send(EncodeCommand(arcos::kSimStat, 2));
  c.During(150ms);  // whatever was in flight
  const test::Packets pkts = c.During(600ms);
  int sips = 0, stats = 0;
  for (std::size_t k = 0; k < pkts.size(); ++k) {
    if (pkts[k][0] == arcos::kSipStopped || pkts[k][0] == arcos::kSipMoving) {
      ++sips;
      ASSERT_GT(k, 0u);
      EXPECT_EQ(pkts[k - 1][0], arcos::kSimStatPac) << "SIP " << sips << " without a SIMSTAT";
    } else if (pkts[k][0] == arcos::kSimStatPac) {
      ++stats;
    }
  }
  EXPECT_GE(sips, 4);
  EXPECT_EQ(stats, sips);
  c.Send(EncodeCommand(arcos::kSimStat, 0));
  c.During(200ms);
  int after = 0;
  for (const auto& p : c.During(400ms)) after += p[0] == arcos::kSimStatPac;
  EXPECT_EQ(after, 0);
  EXPECT_GE(w.server->stats().sim_stats, 4u);
}

TEST(ArcosSimCommands, MessagesSimInfoUnsupportedControlsAndExit) {
  ServedWorld w;
  std::mutex mu;
  std::vector<std::pair<int, std::string>> said;
  w.Start([&](ArcosServer& server) {
    server.SetMessageHook([&](int robot, const std::string& text) {
      std::lock_guard<std::mutex> lock(mu);
      said.emplace_back(robot, text);
    });
  });
  AriaClient c(w.server->port(0));
  c.Open();
  c.Send(EncodeCommand(arcos::kSimMessage, std::string("hello sim")));
  c.Send(EncodeSimCtrl({arcos::kSimCtrlSimInfo, ""}));
  const auto info = c.NextWithId(arcos::kSimInfoPac, 1000ms);
  ASSERT_TRUE(info.has_value());
  const std::string text(info->begin() + 1, info->end());
  EXPECT_EQ(text.substr(0, 12), std::string("sonarvision\0", 12));
  EXPECT_NE(text.find(std::string("sonar\0", 6)), std::string::npos);
  c.Send(EncodeSimCtrl({arcos::kSimCtrlLoadMap, "other.map"}));
  c.Send(EncodeCommand(arcos::kSimExit, 7));
  w.thread.join();  // SIM_EXIT ends Run()
  EXPECT_EQ(w.server->exit_code(), 7);
  std::lock_guard<std::mutex> lock(mu);
  ASSERT_EQ(said.size(), 3u);
  EXPECT_EQ(said[0], (std::pair<int, std::string>{0, "hello sim"}));
  EXPECT_EQ(said[1].second, "SIM_CTRL 1 not supported (ignored)");
  EXPECT_EQ(said[2].second, "SIM_EXIT 7: the simulator exits");
}

TEST(ArcosSimCommands, ATruncatedSetPoseEndsOnlyThatSession) {
  ServedWorld w;
  w.Start();
  AriaClient c(w.server->port(0));
  c.Open();
  c.Send(EncodePacket(std::vector<std::uint8_t>{arcos::kSimSetPose, 0, 1, 2, 3}));
  EXPECT_THROW(c.During(500ms), IoError);  // hung up on
  EXPECT_EQ(w.server->stats().dropped_clients, 1u);
  AriaClient again(w.server->port(0));
  again.Open();
  EXPECT_TRUE(again.NextWithId(arcos::kSipStopped, 1000ms).has_value());
}

// A client streaming SIMSTATs that hangs up: the server's writes to it fail, which ends that
// session and nothing else (the next client is served).
TEST(ArcosSimCommands, AClientGoneMidStreamEndsOnlyItsSession) {
  ServedWorld w;
  w.Start();
  for (int k = 0; k < 3; ++k) {
    auto c = std::make_unique<AriaClient>(w.server->port(0));
    c->Open();
    c->Send(EncodeCommand(arcos::kSimStat, 2));
    ASSERT_TRUE(c->NextWithId(arcos::kSimStatPac, 1000ms).has_value());
    c.reset();  // gone without CLOSE
    std::this_thread::sleep_for(300ms);
  }
  AriaClient last(w.server->port(0));
  last.Open();
  EXPECT_TRUE(last.NextWithId(arcos::kSipStopped, 1000ms).has_value());
  EXPECT_EQ(w.server->stats().sessions, 4u);
}

// The client side: PioneerDriver moves the true pose and reads it back from SIMSTAT.
TEST(ArcosSimCommands, TheDriverRoundTripsAPoseThroughSetPoseAndSimStat) {
  ServedWorld w;
  w.Start();
  WallClock clock;
  PioneerDriver robot(ConnectTcp("127.0.0.1", w.server->port(0), 2000ms), clock);
  EXPECT_TRUE(robot.is_simulator());
  EXPECT_FALSE(robot.true_pose().has_value());
  robot.SimSetPose({4.0, 2.5, 60 * kPi / 180});
  robot.RequestSimStat(1);
  std::optional<SimTruePose> t;
  for (int k = 0; k < 100 && !t; ++k) {
    std::this_thread::sleep_for(10ms);
    t = robot.true_pose();
  }
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(t->pose.x_m, 4.0, 1e-9);
  EXPECT_NEAR(t->pose.y_m, 2.5, 1e-9);
  EXPECT_NEAR(t->pose.heading_rad, 60 * kPi / 180, 1e-9);
  EXPECT_EQ(t->sequence, 1u);
  EXPECT_EQ(robot.stats().sim_stats, 1u);
  EXPECT_NEAR(robot.Odometry().pose.x_m, 0.0, 1e-9);  // odometry is not moved
  robot.Close();
}

// --robot-params on both ends: the server announces the file's subclass and writes its units;
// the driver reads them with the file's factor and places the sonar at the file's poses.
TEST(ArcosSimCommands, ARobotParameterFileSetsTheSubclassUnitsAndSonarPoses) {
  const char* data = std::getenv("SV_DATA_DIR");
  const RobotParams p3dx =
      LoadRobotParams(std::filesystem::path(data ? data : "data") / "robots" / "p3dx.p");
  ServedWorld w;
  w.cfg.robot_params = p3dx;
  w.Start();
  WallClock clock;
  PioneerConfig pc;
  pc.dist_conv_factor = p3dx.dist_conv_factor;
  pc.transducers = p3dx.Transducers();
  PioneerDriver robot(ConnectTcp("127.0.0.1", w.server->port(0), 2000ms), clock, pc);
  EXPECT_EQ(robot.identity().subclass, "p3dx");
  ASSERT_TRUE(robot.robot_config().has_value());
  EXPECT_EQ(robot.robot_config()->subtype, "p3dx");
  EXPECT_EQ(robot.robot_config()->trans_vel_top, 2200);
  EXPECT_EQ(robot.robot_config()->rot_vel_top, 500);
  EXPECT_DOUBLE_EQ(robot.dist_conv_factor(), 0.485);
  ASSERT_EQ(robot.Transducers().size(), 8u);
  EXPECT_DOUBLE_EQ(robot.Transducers()[3].position_m.x, 0.166);
  robot.Drive({0.3, 0.0});
  std::this_thread::sleep_for(1200ms);
  robot.Drive({});
  std::this_thread::sleep_for(300ms);
  // The odometry in the file's units agrees with the distance the simulator drove.
  EXPECT_GT(robot.Odometry().pose.x_m, 0.1);
  EXPECT_NEAR(robot.Odometry().pose.x_m, w.server->truth(0).distance_m, 0.05);
  robot.Close();
}

// sim serve --robot-params p3dx.p: the simulated robot has the file's 16 sonars, and an
// ARIA-protocol client gets each one's reading in the SIPs, at the range its pose in the file
// sees (one axis ray, no noise: the range along the transducer's axis).
TEST(ArcosSimCommands, AP3dxParameterFileServesSixteenSonarsAtTheFilesPoses) {
  const char* data = std::getenv("SV_DATA_DIR");
  const std::filesystem::path file =
      std::filesystem::path(data ? data : "data") / "robots" / "p3dx.p";
  ServedWorld w(1, AxisSonarConfig(LoadRobotBody(file)));
  w.cfg.robot_params = LoadRobotParams(file);
  w.Start();
  AriaClient c(w.server->port(0));
  c.Open();
  std::map<int, int> range_mm;  // transducer -> its latest reading
  for (const Sip& sip : test::SipsOf(c.During(1500ms)))
    for (const auto& [k, r] : sip.sonar) range_mm[k] = r;
  w.Stop();
  ASSERT_EQ(range_mm.size(), 16u);
  EXPECT_EQ(range_mm.begin()->first, 0);
  EXPECT_EQ(range_mm.rbegin()->first, 15);
  const Pose2 pose = w.sim.truth(0).pose;  // the robot stood still
  const RobotParams p = LoadRobotParams(file);
  for (const SonarUnit& u : p.sonar) {
    const Vec2 at = pose.Transform({u.x_mm / 1000, u.y_mm / 1000});
    const Vec2 dir = UnitFromAngle(pose.heading_rad + u.th_deg * kPi / 180);
    const auto hit = w.sim.CastRay(at, dir, 5.0, 0);
    const double expected_mm = hit ? hit->distance_m * 1000 : 5000;
    EXPECT_NEAR(range_mm[u.index], expected_mm, 1.0) << "transducer " << u.index;
  }
  // The rear ring hears what is behind: its readings are not the front ring's.
  EXPECT_NE(range_mm[3], range_mm[12]);
}

}  // namespace
}  // namespace sv
