#include "sonarvision/fusion/realtime.h"

#include <string>

#include "sonarvision/core/error.h"

namespace sv {

void RealtimeConfig::Validate() const {
  if (a_poll <= Duration::zero() || b_period <= Duration::zero() || c_period <= Duration::zero())
    throw InputError("realtime: periods must be > 0");
  if (!(time_scale > 0 && time_scale <= 1000))
    throw InputError("--time-scale: must be in (0, 1000], got " + std::to_string(time_scale));
}

RealtimeFusion::RealtimeFusion(const Clock& clock, FrameSource& frames, RangeSource& ranges,
                               DriveSink& drive, VisionProcessor& a, SonarProcessor& b,
                               FusionProcessor& c, RealtimeConfig config)
    : clock_(clock),
      frames_(frames),
      ranges_(ranges),
      drive_(drive),
      a_(a),
      b_(b),
      c_(c),
      config_(config) {
  config_.Validate();
}

RealtimeFusion::~RealtimeFusion() { Stop(); }

void RealtimeFusion::SleepFor(Duration d) const {
  std::this_thread::sleep_for(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double, std::nano>(
          static_cast<double>(d.count()) / config_.time_scale)));
}

void RealtimeFusion::Start() {
  if (running_.exchange(true)) return;
  ta_ = std::thread([this] { RunA(); });
  tb_ = std::thread([this] { RunB(); });
  tc_ = std::thread([this] { RunC(); });
}

void RealtimeFusion::Stop() {
  if (!running_.exchange(false)) return;
  landmark_box_.Stop();
  range_box_.Stop();
  steps_.Stop();
  for (std::thread* t : {&ta_, &tb_, &tc_})
    if (t->joinable()) t->join();
  drive_.Drive({0.0, 0.0});
}

void RealtimeFusion::RunA() {
  while (running_.load()) {
    if (auto frame = frames_.TakeFrame()) {
      const LandmarkFix fix = a_.Process(*frame);
      landmark_box_.Put(fix, fix.stamp);
      a_frames_.fetch_add(1);
    } else {
      SleepFor(config_.a_poll);
    }
  }
}

void RealtimeFusion::RunB() {
  // A range source that is a robot (every RobotInterface) also says where the robot is: the
  // fixes carry that pose, for C's echo memory.
  const auto* odometry = dynamic_cast<const OdometrySource*>(&ranges_);
  while (running_.load()) {
    b_.Add(ranges_.TakeRanges());
    const TimePoint now = clock_.Now();
    RangeFix fix = b_.Fix(now);
    if (odometry != nullptr) fix.odometry_pose = odometry->Odometry().pose;
    range_box_.Put(fix, now);
    b_cycles_.fetch_add(1);
    SleepFor(config_.b_period);
  }
}

void RealtimeFusion::RunC() {
  TimePoint next = clock_.Now();
  while (running_.load()) {
    const TimePoint now = clock_.Now();
    if (now - next > config_.c_period) {
      c_misses_.fetch_add(1);
      next = now;  // resynchronise instead of bursting to catch up
    }
    const auto wall0 = std::chrono::steady_clock::now();
    std::optional<RangeFix> r;
    if (auto s = range_box_.Latest()) r = s->value;
    std::optional<LandmarkFix> l;
    if (auto s = landmark_box_.Latest()) {
      l = s->value;
      if (now - s->stamp > c_.config().max_landmark_age) c_stale_.fetch_add(1);
    }
    const FusionStep step = c_.Step(r, l, now);
    drive_.Drive(step.command);
    steps_.Put(step, now);
    interventions_.store(c_.safety_interventions());
    c_cycles_.fetch_add(1);
    const std::int64_t ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::steady_clock::now() - wall0)
                                .count();
    std::int64_t prev = c_max_cycle_ns_.load();
    while (ns > prev && !c_max_cycle_ns_.compare_exchange_weak(prev, ns)) {
    }
    next += config_.c_period;
    const Duration wait = next - clock_.Now();
    if (wait > Duration::zero()) SleepFor(wait);
  }
}

RealtimeStats RealtimeFusion::stats() const {
  RealtimeStats s;
  s.a_frames = a_frames_.load();
  s.b_cycles = b_cycles_.load();
  s.c_cycles = c_cycles_.load();
  s.c_deadline_misses = c_misses_.load();
  s.c_max_cycle_s = static_cast<double>(c_max_cycle_ns_.load()) * 1e-9;
  s.safety_interventions = interventions_.load();
  s.c_stale_landmark = c_stale_.load();
  return s;
}

}  // namespace sv
