#include "sonarvision/drivers/pioneer.h"

#include <gtest/gtest.h>

#include <functional>
#include <thread>
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

// A robot played over the codec in its own thread: answers the handshake (unless told not
// to), sends a SIP every `sip_period` once opened, and records every command it receives.
class FakeRobot {
 public:
  struct Received {
    ArcosCommand command;
    SteadyClock::time_point at;
  };
  std::function<Sip(int n)> make_sip = [](int) { return Sip{}; };
  /// Bytes written after SIP number n (garbage, broken packets), if any.
  std::function<std::vector<std::uint8_t>(int n)> after_sip = [](int) {
    return std::vector<std::uint8_t>{};
  };
  bool answer_sync = true;
  bool send_config = true;
  int stop_sips_after = -1;          ///< go silent after this many SIPs (-1: never)
  bool garbage_when_silent = false;  ///< then send line noise every SIP period instead
  int hang_up_after = -1;            ///< close the link after this many SIPs
  int sips_before_sync = 0;          ///< "still open": SIPs sent before answering SYNC0
  std::string subclass = "p3at-sh";
  std::chrono::milliseconds sip_period = 50ms;

  explicit FakeRobot(std::unique_ptr<ByteStream> link) : link_(std::move(link)) {}
  ~FakeRobot() { Stop(); }
  void Start() {
    thread_ = std::thread([this] { Run(); });
  }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  /// When the last SIP was sent.
  SteadyClock::time_point last_sip_at() const {
    return SteadyClock::time_point(SteadyClock::duration(last_sip_at_.load()));
  }
  std::vector<Received> received() {
    std::lock_guard<std::mutex> lock(mu_);
    return received_;
  }
  /// The commands with this ID (IDs 0-2 with an argument only: bare ones are SYNC0-2).
  std::vector<Received> Commands(std::uint8_t id) {
    std::vector<Received> out;
    for (const auto& r : received())
      if (r.command.id == id && (id > 2 || r.command.arg != ArcosCommand::Arg::kNone))
        out.push_back(r);
    return out;
  }

 private:
  void Run() {
    bool open = false;
    int sips = 0, early = sips_before_sync;
    auto next_sip = SteadyClock::now();
    try {
      while (!stop_) {
        reader_.Feed(link_->Read(1024, 5ms));
        while (auto body = reader_.Next()) {
          const ArcosCommand c = DecodeCommand(*body);
          {
            std::lock_guard<std::mutex> lock(mu_);
            received_.push_back({c, SteadyClock::now()});
          }
          const bool bare = c.arg == ArcosCommand::Arg::kNone;
          if (!open && bare && c.id <= 2 && answer_sync) {
            if (c.id == 0 && early > 0) {  // still open from before: SIPs, not an echo
              for (; early > 0; --early) link_->Write(EncodePacket(EncodeSipBody(Sip{})));
              continue;
            }
            if (c.id < 2)
              link_->Write(EncodePacket(std::vector<std::uint8_t>{c.id}));
            else
              link_->Write(EncodePacket(EncodeSync2Body("FakeSim", "Pioneer", subclass)));
          } else if (c.id == arcos::kOpen && !bare) {
            open = true;
          } else if (c.id == arcos::kConfig && send_config) {
            RobotConfigPacket p;
            p.subtype = subclass;
            p.serial = "FAKE42";
            link_->Write(EncodePacket(EncodeConfigBody(p)));
          } else if (c.id == arcos::kClose && !bare) {
            open = false;
          }
        }
        const bool silent = stop_sips_after >= 0 && sips >= stop_sips_after;
        if (open && silent && garbage_when_silent && SteadyClock::now() >= next_sip) {
          next_sip += sip_period;
          link_->Write({0x13, 0xFA, 0xFB, 0x05, 0x32, 0x00, 0x11, 0x22, 0x33, 0x44});
        }
        if (open && SteadyClock::now() >= next_sip && !silent) {
          last_sip_at_ = SteadyClock::now().time_since_epoch().count();
          next_sip += sip_period;
          link_->Write(EncodePacket(EncodeSipBody(make_sip(sips))));
          const auto extra = after_sip(sips);
          if (!extra.empty()) link_->Write(extra);
          ++sips;
          if (hang_up_after >= 0 && sips >= hang_up_after) {
            link_->Close();
            return;
          }
        }
      }
    } catch (const IoError&) {
      // The driver hung up.
    }
  }

  std::unique_ptr<ByteStream> link_;
  PacketReader reader_;
  std::atomic<bool> stop_{false};
  std::atomic<SteadyClock::rep> last_sip_at_{0};
  std::mutex mu_;
  std::vector<Received> received_;
  std::thread thread_;
};

template <typename Pred>
bool WaitFor(Pred pred, std::chrono::milliseconds within) {
  const auto end = SteadyClock::now() + within;
  while (SteadyClock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return pred();
}

struct Pair {
  std::unique_ptr<ByteStream> driver_end, robot_end;
  Pair() { std::tie(driver_end, robot_end) = MemoryStreamPair(); }
};

TEST(Pioneer, HandshakeNamesTheRobotAndReadsConfig) {
  Pair p;
  FakeRobot robot(std::move(p.robot_end));
  robot.subclass = "p3at";
  robot.Start();
  WallClock clock;
  MemoryEventLog log;
  PioneerDriver d(std::move(p.driver_end), clock, {}, &log);
  EXPECT_EQ(d.identity().name, "FakeSim");
  EXPECT_EQ(d.identity().cls, "Pioneer");
  EXPECT_EQ(d.identity().subclass, "p3at");
  EXPECT_DOUBLE_EQ(d.dist_conv_factor(), 0.465);
  ASSERT_TRUE(d.robot_config().has_value());
  EXPECT_EQ(d.robot_config()->serial, "FAKE42");
  EXPECT_TRUE(log.Contains("connected to FakeSim"));
  // OPEN 1, CONFIG, ENABLE 1, SETV, SETRV were sent, in that order.
  ASSERT_TRUE(WaitFor([&] { return robot.received().size() >= 8; }, 1000ms));
  std::vector<std::uint8_t> ids;
  for (const auto& r : robot.received()) ids.push_back(r.command.id);
  const std::vector<std::uint8_t> want = {
      0, 1, 2, arcos::kOpen, arcos::kConfig, arcos::kEnable, arcos::kSetV, arcos::kSetRV};
  ASSERT_GE(ids.size(), want.size());
  EXPECT_EQ(std::vector<std::uint8_t>(ids.begin(), ids.begin() + 8), want);
  EXPECT_EQ(robot.Commands(arcos::kEnable).at(0).command.value, 1);
  d.Close();
  // Closing: motion zeroed, motors disabled, CLOSE.
  ASSERT_TRUE(WaitFor([&] { return !robot.Commands(arcos::kClose).empty(); }, 1000ms));
  EXPECT_EQ(robot.Commands(arcos::kEnable).back().command.value, 0);
}

TEST(Pioneer, OdometryFollowsCounterDeltasAcrossTheWrap) {
  Pair p;
  FakeRobot robot(std::move(p.robot_end));
  // x counts up by 1000 units (mm for p3at-sh) per SIP from 30000: wraps past 0x7fff.
  robot.make_sip = [](int n) {
    Sip s;
    s.x = static_cast<std::uint16_t>((30000 + 1000 * n) & 0x7fff);
    s.y = 100;
    s.th = static_cast<std::int16_t>(1024);  // 90 degrees, constant
    s.left_vel = s.right_vel = 300;
    s.rot_vel = 150;  // 15 deg/s
    s.sonar = {{3, 1234}, {9, 800}, {4, 5000}};
    return s;
  };
  robot.Start();
  WallClock clock;
  PioneerDriver d(std::move(p.driver_end), clock);
  ASSERT_TRUE(WaitFor([&] { return d.stats().sips >= 8; }, 3000ms));
  const PioneerStats st = d.stats();
  const OdometryReading o = d.Odometry();
  // The pose starts at the first SIP, in its heading's frame: 1000 mm per SIP along +x of the
  // counters, which the first SIP's 90-degree heading makes the pose's -y... rotate by -90.
  const double travelled_m = (st.sips - 1) * 1.0;
  EXPECT_NEAR(o.pose.x_m, 0.0, 1e-9);
  EXPECT_NEAR(o.pose.y_m, -travelled_m, 1.0 + 1e-9);  // a SIP may land between the reads
  EXPECT_LT(o.pose.y_m, -6.0);                        // crossed the 15-bit wrap without a jump
  EXPECT_NEAR(o.pose.heading_rad, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(o.forward_mps, 0.3);
  EXPECT_NEAR(o.turn_radps, 15.0 * 3.14159265358979 / 180.0, 1e-9);
  const auto ranges = d.TakeRanges();
  ASSERT_GE(ranges.size(), 2u);
  EXPECT_EQ(ranges[0].transducer, 3);
  EXPECT_DOUBLE_EQ(ranges[0].range_m, 1.234);
  EXPECT_TRUE(ranges[0].echo);
  EXPECT_EQ(ranges[1].transducer, 4);
  EXPECT_FALSE(ranges[1].echo);          // 5000 mm: no echo
  EXPECT_GE(d.stats().other_sonar, 8u);  // transducer 9 (rear ring) counted, not reported
}

TEST(Pioneer, SendsMotionEveryPeriodAndClampsIt) {
  Pair p;
  FakeRobot robot(std::move(p.robot_end));
  robot.Start();
  WallClock clock;
  PioneerConfig cfg;
  cfg.command_period = 100ms;
  cfg.max_forward_mps = 0.5;
  PioneerDriver d(std::move(p.driver_end), clock, cfg);
  d.Drive({2.0, -0.5});  // 2 m/s: clamped to 0.5
  std::this_thread::sleep_for(700ms);
  const auto vels = robot.Commands(arcos::kVel);
  const auto rvels = robot.Commands(arcos::kRVel);
  ASSERT_GE(vels.size(), 5u);
  EXPECT_EQ(vels.back().command.value, 500);
  EXPECT_EQ(rvels.back().command.value, -29);  // -0.5 rad/s in whole degrees per second
  double max_gap_s = 0;
  for (std::size_t i = 1; i < vels.size(); ++i)
    max_gap_s =
        std::max(max_gap_s, std::chrono::duration<double>(vels[i].at - vels[i - 1].at).count());
  EXPECT_LT(max_gap_s, 0.5);     // inside the 500 ms ARIA keeps, far inside the 2 s watchdog
  d.Drive({std::nan(""), 0.0});  // a NaN command stops the robot
  std::this_thread::sleep_for(150ms);
  EXPECT_EQ(robot.Commands(arcos::kVel).back().command.value, 0);
}

TEST(Pioneer, SurvivesGarbageBadChecksumsAndTruncatedSips) {
  Pair p;
  FakeRobot robot(std::move(p.robot_end));
  robot.make_sip = [](int n) {
    Sip s;
    s.x = static_cast<std::uint16_t>(10 * n);
    return s;
  };
  robot.after_sip = [](int n) {
    std::vector<std::uint8_t> junk;
    if (n % 3 == 0) junk = {0x13, 0xFA, 0x00, 0xFB, 0x37};  // line noise and a lone FA
    if (n % 3 == 1) {
      junk = EncodePacket(EncodeSipBody(Sip{}));
      junk.back() ^= 0x55;  // a bad checksum
    }
    if (n % 3 == 2) {
      const std::vector<std::uint8_t> truncated = {arcos::kSipStopped, 1, 2, 3};  // valid CRC
      junk = EncodePacket(truncated);
    }
    return junk;
  };
  robot.Start();
  WallClock clock;
  MemoryEventLog log;
  PioneerDriver d(std::move(p.driver_end), clock, {}, &log);
  ASSERT_TRUE(WaitFor([&] { return d.stats().sips >= 12; }, 3000ms));
  const PioneerStats st = d.stats();
  EXPECT_TRUE(d.fault().empty());
  EXPECT_GE(st.bad_checksums, 3u);
  EXPECT_GE(st.bad_sips, 3u);
  EXPECT_GE(st.skipped_bytes, 6u);
  EXPECT_TRUE(log.Contains("bad checksum"));
  EXPECT_TRUE(log.Contains("SIP truncated at YPOS"));
  // The good SIPs still count up: x = 10 per SIP, p3at-sh units are mm.
  EXPECT_GT(d.Odometry().pose.x_m, 0.05);
}

TEST(Pioneer, ASilentRobotIsAFaultAndIsStopped) {
  Pair p;
  FakeRobot robot(std::move(p.robot_end));
  robot.stop_sips_after = 5;
  robot.Start();
  WallClock clock;
  MemoryEventLog log;
  PioneerConfig cfg;
  cfg.silence_timeout = 300ms;
  PioneerDriver d(std::move(p.driver_end), clock, cfg, &log);
  d.Drive({0.4, 0.0});
  ASSERT_TRUE(WaitFor([&] { return !d.fault().empty(); }, 2000ms));
  EXPECT_NE(d.fault().find("no SIP"), std::string::npos) << d.fault();
  ASSERT_TRUE(WaitFor([&] { return !robot.Commands(arcos::kEStop).empty(); }, 500ms));
  EXPECT_TRUE(log.Contains("the robot is told to stop"));
  const auto before = robot.Commands(arcos::kVel).size();
  d.Drive({0.4, 0.0});  // ignored after a fault
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(robot.Commands(arcos::kVel).size(), before);
}

// With the default settings a robot that stalls mid-run (connected, but no more SIPs) is a
// fault within 2 s of its last SIP, one line naming the cause, and it is told to stop.
TEST(Pioneer, AStalledRobotIsAFaultWithinTwoSeconds) {
  Pair p;
  FakeRobot robot(std::move(p.robot_end));
  robot.stop_sips_after = 10;
  robot.Start();
  WallClock clock;
  PioneerDriver d(std::move(p.driver_end), clock);
  d.Drive({0.3, 0.0});
  ASSERT_TRUE(WaitFor([&] { return !d.fault().empty(); }, 5000ms));
  const auto latency = SteadyClock::now() - robot.last_sip_at();
  EXPECT_GE(latency, 1000ms);
  EXPECT_LT(latency, 2000ms);
  EXPECT_EQ(d.fault().rfind("no SIP for 1.", 0), 0u) << d.fault();
  EXPECT_NE(d.fault().find("(the robot is silent)"), std::string::npos) << d.fault();
  EXPECT_EQ(d.fault().find('\n'), std::string::npos);
  EXPECT_TRUE(WaitFor([&] { return !robot.Commands(arcos::kEStop).empty(); }, 500ms));
}

// A link that goes on sending bytes, none of them a SIP, is the same fault, and says so.
TEST(Pioneer, ALinkSendingOnlyGarbageIsAFaultThatNamesTheGarbage) {
  Pair p;
  FakeRobot robot(std::move(p.robot_end));
  robot.stop_sips_after = 10;
  robot.garbage_when_silent = true;
  robot.Start();
  WallClock clock;
  PioneerDriver d(std::move(p.driver_end), clock);
  ASSERT_TRUE(WaitFor([&] { return !d.fault().empty(); }, 5000ms));
  EXPECT_LT(SteadyClock::now() - robot.last_sip_at(), 2000ms);
  EXPECT_EQ(d.fault().rfind("no valid SIP for 1.", 0), 0u) << d.fault();
  EXPECT_NE(d.fault().find("the link sends garbage"), std::string::npos) << d.fault();
  EXPECT_GT(d.stats().skipped_bytes, 20u);
}

TEST(Pioneer, AClosedPortIsAFault) {
  Pair p;
  FakeRobot robot(std::move(p.robot_end));
  robot.hang_up_after = 4;
  robot.Start();
  WallClock clock;
  PioneerDriver d(std::move(p.driver_end), clock);
  ASSERT_TRUE(WaitFor([&] { return !d.fault().empty(); }, 2000ms));
  EXPECT_NE(d.fault().find("link failed"), std::string::npos) << d.fault();
  d.Close();  // no throw on a dead link
}

TEST(Pioneer, NoAnswerIsAClearError) {
  Pair p;
  FakeRobot robot(std::move(p.robot_end));
  robot.answer_sync = false;
  robot.Start();
  WallClock clock;
  PioneerConfig cfg;
  cfg.sync_timeout = 50ms;
  cfg.sync_attempts = 2;
  try {
    PioneerDriver d(std::move(p.driver_end), clock, cfg);
    FAIL() << "connected to a robot that never answered";
  } catch (const DriverError& e) {
    EXPECT_NE(std::string(e.what()).find("memory:a: the robot did not complete"), std::string::npos)
        << e.what();
  }
}

TEST(Pioneer, ARobotStillOpenIsClosedAndResynced) {
  Pair p;
  FakeRobot robot(std::move(p.robot_end));
  robot.sips_before_sync = 2;
  robot.send_config = false;
  robot.Start();
  WallClock clock;
  PioneerConfig cfg;
  cfg.config_wait = 100ms;
  PioneerDriver d(std::move(p.driver_end), clock, cfg);
  EXPECT_EQ(d.identity().name, "FakeSim");
  EXPECT_GE(d.stats().resyncs, 1u);
  EXPECT_FALSE(d.robot_config().has_value());  // optional: the defaults are used
  EXPECT_GE(robot.Commands(arcos::kClose).size(), 1u);
}

TEST(Pioneer, ConfigPacketRoundTripsAndNamesTruncation) {
  RobotConfigPacket p;
  p.serial = "XYZ";
  p.trans_vel_max = 750;
  p.shutdown_voltage_dv = 105;
  const auto body = EncodeConfigBody(p);
  EXPECT_EQ(DecodeConfigBody(body), p);
  for (std::size_t n = 1; n < body.size(); ++n) {
    const std::vector<std::uint8_t> cut(body.begin(), body.begin() + static_cast<long>(n));
    SCOPED_TRACE(n);
    EXPECT_THROW_WITH(DecodeConfigBody(cut), ArcosError, "CONFIG packet truncated at");
  }
  try {
    DecodeConfigBody(std::vector<std::uint8_t>(body.begin(), body.end() - 1));
  } catch (const ArcosError& e) {
    EXPECT_NE(std::string(e.what()).find("CONFIG packet truncated at shutdown_voltage"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sv
