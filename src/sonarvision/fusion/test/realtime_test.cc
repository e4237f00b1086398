#include "sonarvision/fusion/realtime.h"

#include <gtest/gtest.h>

#include <mutex>
#include <thread>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/fusion/teacher.h"

namespace sv {
namespace {

// Thread-safe fake robot: a sonar ring that reads 2 m everywhere (1 m ahead after `block_at`),
// a camera that delivers blank frames, and a sink that keeps the last command.
class FakeRobot final : public RangeSource, public FrameSource, public DriveSink {
 public:
  explicit FakeRobot(const Clock& clock) : clock_(clock), ring_(8) {}
  std::vector<RangeReading> TakeRanges() override {
    std::lock_guard<std::mutex> lock(mu_);
    std::vector<RangeReading> out;
    const TimePoint now = clock_.Now();
    for (int i = 0; i < 8; ++i) out.push_back({i, 2.0, true, now});
    return out;
  }
  const std::vector<TransducerPose>& Transducers() const override { return ring_; }
  double MaxRange_m() const override { return 5.0; }
  std::optional<CameraFrame> TakeFrame() override {
    std::lock_guard<std::mutex> lock(mu_);
    if (frames_ >= max_frames) return std::nullopt;  // the camera dies after max_frames
    CameraFrame f;
    f.image = ImageBgr(64, 48);
    f.stamp = clock_.Now();
    f.sequence = ++frames_;
    return f;
  }
  void Drive(const DriveCommand& cmd) override {
    std::lock_guard<std::mutex> lock(mu_);
    last_ = cmd;
    ++drives_;
  }
  DriveCommand last() {
    std::lock_guard<std::mutex> lock(mu_);
    return last_;
  }
  int drives() {
    std::lock_guard<std::mutex> lock(mu_);
    return drives_;
  }
  std::uint64_t max_frames = 1000000;

 private:
  const Clock& clock_;
  std::vector<TransducerPose> ring_;
  std::mutex mu_;
  std::uint64_t frames_ = 0;  // guarded by mu_
  DriveCommand last_;         // guarded by mu_
  int drives_ = 0;            // guarded by mu_
};

TEST(RealtimeFusion, ThreeThreadsDriveTheRobotAndStopCleanly) {
  WallClock clock;
  FakeRobot robot(clock);
  robot.max_frames = 5;
  VisionProcessor a({});
  SonarProcessor b({});
  TeacherPolicy teacher;
  FusionProcessor c({}, &teacher);
  RealtimeConfig cfg;
  cfg.c_period = std::chrono::milliseconds(20);
  cfg.b_period = std::chrono::milliseconds(10);
  RealtimeFusion rt(clock, robot, robot, robot, a, b, c, cfg);
  rt.Start();
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  const auto step = rt.LastStep();
  rt.Stop();
  rt.Stop();  // idempotent
  const RealtimeStats s = rt.stats();
  EXPECT_EQ(s.a_frames, 5u);   // every frame the camera gave was processed
  EXPECT_GE(s.c_cycles, 10u);  // ~20 expected; generous for a loaded machine
  EXPECT_GE(s.b_cycles, 10u);
  ASSERT_TRUE(step.has_value());
  EXPECT_TRUE(step->value.ranges_fresh);
  EXPECT_GT(step->value.command.forward_mps, 0.0);    // 2 m everywhere: open
  EXPECT_EQ(robot.last(), (DriveCommand{0.0, 0.0}));  // Stop() leaves the robot stopped
  EXPECT_GE(robot.drives(), static_cast<int>(s.c_cycles));
}

TEST(RealtimeFusion, RunsFasterThanRealTimeWithAScaledClock) {
  // Virtual time 10x the wall clock: 0.2 s of wall time is 2 s of robot time.
  class ScaledClock final : public Clock {
   public:
    TimePoint Now() const override {
      return TimePoint(std::chrono::duration_cast<Duration>(wall_.Now().time_since_epoch() * 10));
    }
    WallClock wall_;
  } clock;
  FakeRobot robot(clock);
  VisionProcessor a({});
  SonarProcessor b({});
  TeacherPolicy teacher;
  FusionProcessor c({}, &teacher);
  RealtimeConfig cfg;
  cfg.time_scale = 10.0;
  RealtimeFusion rt(clock, robot, robot, robot, a, b, c, cfg);
  rt.Start();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  rt.Stop();
  EXPECT_GE(rt.stats().c_cycles, 10u);  // 2 s at 10 Hz = 20
  RealtimeConfig bad;
  bad.time_scale = 0.0;
  EXPECT_THROW_WITH(bad.Validate(), InputError, "--time-scale: must be in (0, 1000], got 0");
}

}  // namespace
}  // namespace sv
