#include "sonarvision/sim_server/nxt_brick.h"

#include <gtest/gtest.h>

#include <thread>

#include "sonarvision/drivers/nxt_driver.h"
#include "sonarvision/shapes/shape_worlds.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

using namespace std::chrono_literals;
constexpr double kPi = 3.14159265358979;

World Arena(const std::string& shape) {
  return ParseWorldYaml(OneObjectArenaYaml(shape, 0), "arena", ".");
}

// The driver on one end of a link, the simulated brick serving the other.
struct Bench {
  explicit Bench(Pose2 start, const std::string& shape = "box")
      : robot(Arena(shape), start, NxtSimConfig{}, 3), brick(robot, {}) {
    std::tie(host_end, brick_end) = MemoryStreamPair();
    thread = std::thread([this] { brick.Serve(*brick_end, stop); });
  }
  ~Bench() {
    stop = true;
    thread.join();
  }
  NxtSim robot;
  NxtBrickSim brick;
  std::unique_ptr<ByteStream> host_end, brick_end;
  std::atomic<bool> stop{false};
  std::thread thread;
};

TEST(NxtBrick, TheDriverConnectsAndDrives) {
  Bench b({0.5, 0.5, 0.0});
  WallClock clock;
  MemoryEventLog log;
  NxtDriver nxt(std::move(b.host_end), clock, &b.brick.webcam(), {}, &log);
  EXPECT_EQ(nxt.battery_mv(), 8200);
  EXPECT_TRUE(log.Contains("battery 8200 mV"));
  nxt.Drive({0.1, 0.0});
  nxt.Wait(1000ms);
  nxt.Drive({});
  const OdometryReading o = nxt.Odometry();
  // One second at 0.1 m/s (power rounds to whole percent: 20 of 900 deg/s -> 0.0977 m/s).
  EXPECT_NEAR(o.pose.x_m, 0.1, 0.025);
  EXPECT_NEAR(o.pose.y_m, 0.0, 0.005);
  EXPECT_NEAR(b.robot.pose().x_m - 0.5, o.pose.x_m, 0.02);  // the wheels moved the robot
  nxt.Close();
}

TEST(NxtBrick, PingsReadTheSimulatedUltrasonicSensor) {
  // Facing the box at (1.5, 1.5) from 0.6 m away (its near face at 0.52 m from the pivot's
  // origin side, less the sensor's 9 cm offset).
  Bench b({0.9, 1.5, 0.0});
  WallClock clock;
  NxtDriver nxt(std::move(b.host_end), clock, &b.brick.webcam());
  int echoes = 0;
  double sum_cm = 0;
  for (int i = 0; i < 10; ++i) {
    const UltrasonicReading r = nxt.Ping();
    if (!r.echo) continue;
    ++echoes;
    sum_cm += r.range_cm;
  }
  ASSERT_GE(echoes, 8);
  EXPECT_NEAR(sum_cm / echoes, 100 * (1.5 - 0.08 - 0.9 - 0.09), 4.0);
  EXPECT_EQ(nxt.stats().failed_pings, 0u);
}

TEST(NxtBrick, MountMovesTurnTheSensorAndPansTurnTheRobot) {
  Bench b({0.5, 0.5, 0.0}, "");
  WallClock clock;
  NxtDriver nxt(std::move(b.host_end), clock, &b.brick.webcam());
  nxt.MoveMount(Angle::Degrees(0), Angle::Degrees(20));
  EXPECT_NEAR(b.robot.true_mount().tilt.degrees(), 20.0, 2.5);  // servo error of the model
  EXPECT_NEAR(nxt.Mount().tilt.degrees(), 20.0, 1e-9);
  nxt.MoveMount(Angle::Degrees(30), Angle::Degrees(0));  // by the wheels, in place
  EXPECT_NEAR(b.robot.pose().heading_rad * 180 / kPi, 30.0, 3.0);
  EXPECT_NEAR(b.robot.pose().x_m, 0.5, 0.01);
  EXPECT_NEAR(nxt.Odometry().pose.heading_rad * 180 / kPi, 30.0, 3.0);
  const CameraFrame f = nxt.Grab();
  EXPECT_EQ(f.image.width, 320);
  EXPECT_EQ(f.image.height, 240);
}

TEST(NxtBrick, RefusedRequestsGetTheDocumentedStatus) {
  NxtSim robot(Arena(""), {0.5, 0.5, 0}, NxtSimConfig{}, 1);
  NxtBrickSim brick(robot, {});
  using B = std::vector<std::uint8_t>;
  EXPECT_EQ(brick.Handle(B{0x00, 0x42}), (B{0x02, 0x42, nxt::kUnknownOpcode}));
  EXPECT_EQ(brick.Handle(B{0x00, nxt::kSetOutputState, 0x01}),
            (B{0x02, nxt::kSetOutputState, nxt::kInsanePacket}));
  EXPECT_EQ(brick.Handle(B{0x00, nxt::kGetOutputState, 0x07}),
            (B{0x02, nxt::kGetOutputState, nxt::kBadInputOutput}));
  // The ultrasonic port is not yet a low-speed port: a bus error, as the brick reports it.
  EXPECT_EQ(brick.Handle(nxt::LsWrite(3, {0x02, 0x42}, 1, true)),
            (B{0x02, nxt::kLsWrite, nxt::kBusError}));
  EXPECT_TRUE(brick.Handle(nxt::KeepAlive(false)).empty());  // no reply asked for
  EXPECT_EQ(brick.refused(), 4u);
}

TEST(NxtBrick, ASilentBrickIsANamedError) {
  auto [host, brick_end] = MemoryStreamPair();
  WallClock clock;
  NxtDriverConfig cfg;
  cfg.reply_timeout = 50ms;
  try {
    NxtDriver nxt(std::move(host), clock, nullptr, cfg);
    FAIL();
  } catch (const DriverError& e) {
    EXPECT_NE(std::string(e.what()).find("no reply to KEEPALIVE within 50 ms"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sv
