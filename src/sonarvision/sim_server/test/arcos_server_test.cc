#include "sonarvision/sim_server/arcos_server.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "sonarvision/core/rng.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/drivers/arcos.h"
#include "sonarvision/drivers/pioneer.h"
#include "sonarvision/nav/nav_worlds.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

using namespace std::chrono_literals;

// An ARIA-like client over the codec: reads packets with a deadline.
class Client {
 public:
  explicit Client(int port) : link_(ConnectTcp("127.0.0.1", port, 2000ms)) {}
  void Send(const std::vector<std::uint8_t>& pkt) { link_->Write(pkt); }
  std::optional<std::vector<std::uint8_t>> Next(std::chrono::milliseconds within) {
    const auto end = std::chrono::steady_clock::now() + within;
    while (true) {
      if (auto b = reader_.Next()) return b;
      if (std::chrono::steady_clock::now() >= end) return std::nullopt;
      reader_.Feed(link_->Read(4096, 20ms));
    }
  }
  // The packets of the next `d` of wall time.
  std::vector<std::vector<std::uint8_t>> During(std::chrono::milliseconds d) {
    std::vector<std::vector<std::uint8_t>> out;
    const auto end = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < end) {
      if (auto b = Next(20ms)) out.push_back(*b);
    }
    return out;
  }
  void Sync() {
    Send(EncodeCommand(arcos::kSync0));
    ASSERT_EQ(Next(1000ms), (std::vector<std::uint8_t>{0}));
    Send(EncodeCommand(arcos::kSync1));
    ASSERT_EQ(Next(1000ms), (std::vector<std::uint8_t>{1}));
    Send(EncodeCommand(arcos::kSync2));
    const auto id = Next(1000ms);
    ASSERT_TRUE(id.has_value());
    const std::string s(id->begin(), id->end());
    EXPECT_EQ((*id)[0], 2);
    EXPECT_NE(s.find("Pioneer"), std::string::npos);
    EXPECT_NE(s.find("p3at"), std::string::npos);
  }
  ByteStream& link() { return *link_; }

 private:
  std::unique_ptr<ByteStream> link_;
  PacketReader reader_;
};

struct Served {
  Simulator sim{LoadNavWorld("builtin:door"), SimConfig{}, 1};
  ArcosServerConfig cfg;
  std::unique_ptr<ArcosServer> server;
  std::atomic<bool> stop{false};
  std::thread thread;
  explicit Served(std::chrono::milliseconds watchdog = 2000ms, bool pty = false,
                  std::function<std::optional<DriveCommand>(int)> drive_override = {}) {
    cfg.port = 0;
    cfg.watchdog = watchdog;
    cfg.pty = pty;
    server = std::make_unique<ArcosServer>(sim, cfg);
    if (drive_override) server->SetDriveOverride(std::move(drive_override));
    thread = std::thread([this] { server->Run(stop); });
  }
  ~Served() { Stop(); }
  /// Stops serving (after this the simulator may be read from the test's thread).
  void Stop() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
};

std::vector<Sip> Sips(const std::vector<std::vector<std::uint8_t>>& pkts) {
  std::vector<Sip> out;
  for (const auto& p : pkts) {
    if (p[0] == arcos::kSipStopped || p[0] == arcos::kSipMoving) out.push_back(DecodeSip(p));
  }
  return out;
}

TEST(ArcosServer, AnAriaStyleSessionDrivesTheRobotAndReadsSonar) {
  Served s;
  Client c(s.server->port(0));
  c.Sync();
  c.Send(EncodeCommand(arcos::kOpen, 1));
  c.Send(EncodeCommand(arcos::kEnable, 1));
  c.Send(EncodeCommand(arcos::kVel, 300));
  std::vector<std::vector<std::uint8_t>> pkts;
  for (int k = 0; k < 5; ++k) {  // a PULSE every 200 ms, as ARIA keeps the link alive
    auto part = c.During(200ms);
    pkts.insert(pkts.end(), part.begin(), part.end());
    c.Send(EncodeCommand(arcos::kPulse));
  }
  const std::vector<Sip> sips = Sips(pkts);
  ASSERT_GE(sips.size(), 7u);  // about 10 per second
  ASSERT_LE(sips.size(), 13u);
  // Moving forward: x in p3at units (mm / 0.465) grows and the wheels report forward speed
  // (ramping to 300 mm/s at 300 mm/s^2: about 150 mm in the first second when the machine is
  // idle, less when the server's thread is starved, so the bounds leave room); the front
  // ring reports ranges.
  EXPECT_GT((sips.back().x - sips.front().x) * 0.465, 30.0);
  EXPECT_GT(sips.back().left_vel, 50);
  EXPECT_GT(sips.back().right_vel, 50);
  EXPECT_TRUE(sips.back().flags & 1);
  int sonar = 0;
  for (const Sip& p : sips) {
    for (const auto& [i, r] : p.sonar) {
      EXPECT_LT(i, 8);
      EXPECT_LE(r, 5000);
      ++sonar;
    }
  }
  EXPECT_GT(sonar, 10);
  EXPECT_GT(s.server->truth(0).pose.x_m, 1.1);
  // CLOSE: the server stops the robot and hangs up; a new session works.
  c.Send(EncodeCommand(arcos::kClose, 1));
  EXPECT_THROW_WITH(c.During(300ms), IoError, "closed by the peer");
  Client again(s.server->port(0));
  again.Sync();
  EXPECT_EQ(s.server->stats().sessions, 2u);
}

TEST(ArcosServer, GarbageIsSkippedAndTheWatchdogStopsASilentClient) {
  Served s(300ms);
  Client c(s.server->port(0));
  c.Send({'W', 'M', 'S', '2', '\r', 0xFA, 0xFB, 0x01, 0x13, 0x37});  // a serial greeting, junk
  std::vector<std::uint8_t> bad = EncodeCommand(arcos::kVel, 500);
  bad.back() ^= 1;
  c.Send(bad);
  c.Sync();
  c.Send(EncodeCommand(arcos::kOpen, 1));
  c.Send(EncodeCommand(arcos::kEnable, 1));
  c.Send(EncodeCommand(arcos::kVel, 300));
  c.During(200ms);
  EXPECT_GT(s.server->truth(0).drive.forward_mps, 0.05);
  c.During(900ms);  // silence beyond the 300 ms watchdog
  EXPECT_LT(s.server->truth(0).drive.forward_mps, 0.01);
  EXPECT_GE(s.server->stats().bad_packets, 1u);
  // SIM_SET_POSE moves the robot, odometry untouched.
  std::vector<std::uint8_t> body{arcos::kSimSetPose, 0x3B};
  for (std::int32_t v : {4000, 2500, 0}) {
    for (int b = 0; b < 4; ++b) body.push_back(static_cast<std::uint8_t>((v >> (8 * b)) & 0xff));
  }
  c.Send(EncodePacket(body));
  c.During(200ms);
  EXPECT_NEAR(s.server->truth(0).pose.x_m, 4.0, 0.05);
  EXPECT_NEAR(s.server->truth(0).pose.y_m, 2.5, 0.05);
}

// A drive override (a viewer's teleop) drives the robot in place of its client while it gives a
// command; the client's SIPs show it; then the client's own command drives it again.
TEST(ArcosServer, ADriveOverrideTakesTheRobotFromItsClientAndGivesItBack) {
  std::atomic<bool> viewer{false};
  Served s(2000ms, false, [&](int robot) -> std::optional<DriveCommand> {
    if (robot == 0 && viewer) return DriveCommand{-0.3, 0.0};
    return std::nullopt;
  });
  Client c(s.server->port(0));
  c.Sync();
  c.Send(EncodeCommand(arcos::kOpen, 1));
  c.Send(EncodeCommand(arcos::kEnable, 1));
  c.Send(EncodeCommand(arcos::kVel, 200));
  const auto wheels = [&](std::chrono::milliseconds d) {
    const std::vector<Sip> sips = Sips(c.During(d));
    c.Send(EncodeCommand(arcos::kPulse));
    EXPECT_FALSE(sips.empty());
    return sips.empty() ? 0 : (sips.back().left_vel + sips.back().right_vel) / 2;
  };
  EXPECT_GT(wheels(800ms), 50);  // the client's 200 mm/s forward
  viewer = true;
  EXPECT_LT(wheels(1000ms), -50);  // the override's 0.3 m/s backward
  EXPECT_LT(s.server->truth(0).drive.forward_mps, -0.05);
  viewer = false;
  EXPECT_GT(wheels(1200ms), 50);  // the client's command again
}

TEST(ArcosServer, HundredSessionsComeAndGo) {
  // Connect, sync, open, close, a hundred times: each ends cleanly and the next is served
  // (run under ASan by the test command: nothing leaks).
  Served s;
  for (int k = 0; k < 100; ++k) {
    Client c(s.server->port(0));
    c.Sync();
    if (k % 2 == 0) {
      c.Send(EncodeCommand(arcos::kOpen, 1));
      c.Send(EncodeCommand(arcos::kClose, 1));
      EXPECT_THROW_WITH(c.During(2000ms), IoError, "closed by the peer");  // the server hangs up
    }
    // Odd rounds vanish without a word: the server notices and drops the session.
  }
  // The last client vanished without CLOSE: wait until the server has noticed.
  for (int i = 0; i < 100 && s.server->stats().dropped_clients + 50 < 100; ++i)
    std::this_thread::sleep_for(20ms);
  const ArcosServerStats st = s.server->stats();
  EXPECT_EQ(st.sessions, 100u);
  EXPECT_EQ(st.bad_packets, 0u);
}

// A simulator with `n` robots on free spots of a grid over the world.
std::unique_ptr<Simulator> CrowdedSim(int n) {
  auto owned = std::make_unique<Simulator>(LoadNavWorld("builtin:door"), SimConfig{}, 1);
  Simulator& sim = *owned;
  const Vec2 size = sim.world().size_m;
  for (double y = 0.5; y < size.y - 0.4 && sim.robot_count() < n; y += 0.7) {
    for (double x = 0.5; x < size.x - 0.4 && sim.robot_count() < n; x += 0.7) {
      const Pose2 p{x, y, 0.0};
      if (!sim.Collides(sim.Footprint(p), -1))
        sim.AddRobot({"c" + std::to_string(sim.robot_count()), "p3at", p});
    }
  }
  return owned;
}

// A well-behaved client: syncs, opens and reads for `d`; the arrival times of its SIPs.
std::vector<double> SipTimes(int port, std::chrono::milliseconds d) {
  Client c(port);
  c.Sync();
  c.Send(EncodeCommand(arcos::kOpen, 1));
  std::vector<double> t_s;
  const auto t0 = std::chrono::steady_clock::now(), end = t0 + d;
  auto next_pulse = t0;
  while (std::chrono::steady_clock::now() < end) {
    const auto b = c.Next(20ms);
    if (b && ((*b)[0] == arcos::kSipStopped || (*b)[0] == arcos::kSipMoving))
      t_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (std::chrono::steady_clock::now() >= next_pulse) {
      c.Send(EncodeCommand(arcos::kPulse));  // as ARIA keeps the link alive
      next_pulse += 200ms;
    }
  }
  return t_s;
}

// The misbehaving clients, by kind: garbage without reading, a session that floods CONFIG
// requests and never reads an answer, a session that never reads at all.
void Misbehave(int port, int kind, std::chrono::milliseconds d) {
  const auto end = std::chrono::steady_clock::now() + d;
  try {
    Client c(port);
    if (kind == 0) {
      Rng rng(static_cast<std::uint64_t>(port));
      while (std::chrono::steady_clock::now() < end) {
        std::vector<std::uint8_t> junk(512);
        for (auto& b : junk) b = static_cast<std::uint8_t>(rng.UniformInt(256));
        std::vector<std::uint8_t> bad = EncodeCommand(arcos::kVel, 500);
        bad.back() ^= 1;  // a false checksum
        junk.insert(junk.end(), bad.begin(), bad.end());
        c.Send(junk);
        std::this_thread::sleep_for(5ms);
      }
      return;
    }
    c.Sync();
    c.Send(EncodeCommand(arcos::kOpen, 1));
    std::vector<std::uint8_t> flood;
    for (int k = 0; k < 1000; ++k) {
      const auto p = EncodeCommand(arcos::kConfig);
      flood.insert(flood.end(), p.begin(), p.end());
    }
    while (std::chrono::steady_clock::now() < end) {
      if (kind == 1) c.Send(flood);
      std::this_thread::sleep_for(5ms);
    }
  } catch (const IoError&) {
    // Hung up on by the server: what a flooder earns.
  }
}

TEST(ArcosServer, FiftyClientsHalfOfThemMisbehavingLeaveTheOthersTheirFullSipRate) {
  // Fifty clients connect at once, one per robot: 25 read every SIP; 9 send garbage, 8 flood
  // CONFIG requests without reading and 8 open a session and never read. No client may hold up
  // another: each reader gets its 10 SIPs a second, and only the flooders are cut off.
  const std::unique_ptr<Simulator> sim = CrowdedSim(50);
  ASSERT_EQ(sim->robot_count(), 50);
  ArcosServerConfig cfg;
  cfg.port = 0;
  ArcosServer server(*sim, cfg);
  std::atomic<bool> stop{false};
  std::thread serving([&] { server.Run(stop); });
  std::vector<std::vector<double>> times(25);
  std::vector<std::thread> clients;
  for (int i = 0; i < 50; ++i) {
    const int port = server.port(i);
    if (i % 2 == 0) {
      clients.emplace_back(
          [&times, i, port] { times[static_cast<std::size_t>(i / 2)] = SipTimes(port, 3500ms); });
    } else {
      const int kind = (i / 2) % 3;  // 9 of kind 0, 8 of kinds 1 and 2
      clients.emplace_back([kind, port] { Misbehave(port, kind, 3500ms); });
    }
  }
  for (auto& t : clients) t.join();
  stop = true;
  serving.join();
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::vector<double>& t = times[k];
    // From 0.5 s after OPEN (the flooders are at full speed by then) to the end, 3 s.
    const auto from = std::lower_bound(t.begin(), t.end(), 0.5);
    const auto n = std::distance(from, t.end());
    EXPECT_GE(n, 27) << "reader " << k;
    EXPECT_LE(n, 32) << "reader " << k;
    double gap = 0;
    for (auto it = from; it != t.end() && it + 1 != t.end(); ++it)
      gap = std::max(gap, it[1] - it[0]);
    EXPECT_LT(gap, 0.5) << "reader " << k;
  }
  const ArcosServerStats st = server.stats();
  EXPECT_EQ(st.sessions, 50u);
  EXPECT_EQ(st.overflowed_clients, 8u) << st.commands << " commands, " << st.dropped_clients
                                       << " dropped, " << st.sips_sent << " SIPs";
  EXPECT_GE(st.bad_packets, 9u);
}

// The toolkit's own Pioneer driver against the served robot: the same code a real P3-AT runs.
void DriveForward(std::unique_ptr<ByteStream> link, Served& s, PioneerConfig cfg = {}) {
  WallClock clock;
  MemoryEventLog log;
  PioneerDriver d(std::move(link), clock, cfg, &log);
  EXPECT_EQ(d.identity().name, "sonarvision");
  EXPECT_EQ(d.identity().subclass, "p3at");
  EXPECT_DOUBLE_EQ(d.dist_conv_factor(), 0.465);
  ASSERT_TRUE(d.robot_config().has_value()) << "CONFIG was not answered";
  EXPECT_EQ(d.robot_config()->serial, "SIM");
  EXPECT_EQ(d.robot_config()->sip_cycle_ms, 100);
  d.Drive({0.3, 0.0});
  std::this_thread::sleep_for(1500ms);
  const OdometryReading o = d.Odometry();
  const auto ranges = d.TakeRanges();
  const PioneerStats st = d.stats();
  d.Close();
  EXPECT_TRUE(d.fault().empty()) << d.fault();
  EXPECT_GT(o.pose.x_m, 0.25);  // ~1.2 s at 0.3 m/s after acceleration
  EXPECT_LT(o.pose.x_m, 0.55);
  EXPECT_NEAR(o.pose.y_m, 0.0, 0.05);
  EXPECT_GT(ranges.size(), 20u);
  EXPECT_GE(st.sips, 12u);
  EXPECT_LT(st.max_sip_gap_s, 0.4);
  EXPECT_EQ(st.bad_checksums + st.bad_sips, 0u);
  // The simulator's truth agrees with the odometry the SIPs carried.
  EXPECT_NEAR(s.server->truth(0).distance_m, o.pose.x_m, 0.08);
}

TEST(ArcosServer, ThePioneerDriverDrivesItOverTcp) {
  Served s;
  DriveForward(ConnectTcp("127.0.0.1", s.server->port(0), 2000ms), s);
}

TEST(ArcosServer, ThePioneerDriverDrivesItOverAPseudoTerminalAndSwitchesBaud) {
  Served s(2000ms, /*pty=*/true);
  const std::string path = s.server->serial_path(0);
  PioneerConfig cfg;
  cfg.host_baud = 2;  // 38400, as ARIA's SwitchToBaudRate
  DriveForward(OpenSerial(path, 9600), s, cfg);
  // The terminal stays: a second client syncs again on the same device.
  std::this_thread::sleep_for(100ms);
  WallClock clock;
  PioneerDriver again(OpenSerial(path, 9600), clock);
  EXPECT_EQ(again.identity().name, "sonarvision");
  again.Close();
  EXPECT_GE(s.server->stats().sessions, 2u);
}

}  // namespace
}  // namespace sv
