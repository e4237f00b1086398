#include "sonarvision/nav/realtime_run.h"

#include <unistd.h>

#include <fstream>
#include <mutex>
#include <thread>

#include "sonarvision/core/error.h"
#include "sonarvision/sim/world_io.h"

namespace sv {

void RealtimeNavConfig::Validate() const {
  run.Validate();
  if (!(duration_s > 0 && duration_s <= 7 * 24 * 3600))
    throw InputError("--duration: must be in (0, 604800] s");
  if (!(time_scale > 0 && time_scale <= 1000)) throw InputError("--time-scale: (0, 1000]");
}

long ResidentKb() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  if (!(in >> pages >> resident)) return 0;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

namespace {

// Wall time since construction, times `scale`.
class ScaledWallClock final : public Clock {
 public:
  explicit ScaledWallClock(double scale) : scale_(scale) {}
  TimePoint Now() const override {
    return TimePoint(std::chrono::duration_cast<Duration>(wall_.Now().time_since_epoch() * scale_));
  }

 private:
  WallClock wall_;
  double scale_;
};

// The robot's side of the link: what the simulator thread hands to the processor threads.
class SimLink final : public RangeSource, public FrameSource, public DriveSink {
 public:
  explicit SimLink(std::vector<TransducerPose> ring, double max_range)
      : ring_(std::move(ring)), max_range_(max_range) {}
  std::vector<RangeReading> TakeRanges() override {
    std::lock_guard<std::mutex> lock(mu_);
    std::vector<RangeReading> out;
    out.swap(ranges_);
    return out;
  }
  const std::vector<TransducerPose>& Transducers() const override { return ring_; }
  double MaxRange_m() const override { return max_range_; }
  std::optional<CameraFrame> TakeFrame() override {
    std::lock_guard<std::mutex> lock(mu_);
    std::optional<CameraFrame> f;
    f.swap(frame_);
    return f;
  }
  void Drive(const DriveCommand& cmd) override {
    std::lock_guard<std::mutex> lock(mu_);
    command_ = cmd;
  }
  // Simulator thread side.
  void PutRanges(const std::vector<RangeReading>& r) {
    std::lock_guard<std::mutex> lock(mu_);
    ranges_.insert(ranges_.end(), r.begin(), r.end());
    if (ranges_.size() > 4096) ranges_.erase(ranges_.begin(), ranges_.end() - 4096);  // bounded
  }
  void PutFrame(CameraFrame f) {
    std::lock_guard<std::mutex> lock(mu_);
    frame_ = std::move(f);  // an unread frame is replaced: A always sees the newest
  }
  DriveCommand command() {
    std::lock_guard<std::mutex> lock(mu_);
    return command_;
  }

 private:
  std::vector<TransducerPose> ring_;
  double max_range_;
  std::mutex mu_;
  std::vector<RangeReading> ranges_;  // guarded by mu_
  std::optional<CameraFrame> frame_;  // guarded by mu_
  DriveCommand command_;              // guarded by mu_
};

}  // namespace

RealtimeNavResult RunNavigationRealtime(const std::string& world_spec, SteeringPolicy& policy,
                                        const RealtimeNavConfig& config) {
  config.Validate();
  const NavRunConfig& cfg = config.run;
  World world = HideLandmark(LoadWorld(world_spec), cfg.faults.hide);
  if (world.robots.empty()) throw InputError(world_spec + ": the world has no robot");
  NavRig rig(world, cfg, policy);
  Simulator& sim = rig.sim;
  const double max_range_m = sim.config().sonar.max_range_m;
  SimLink link(sim.transducers(), max_range_m);
  ScaledWallClock clock(config.time_scale);
  RealtimeConfig rc;
  rc.b_period = FromSeconds(cfg.timing.b_period_s);
  rc.c_period = FromSeconds(cfg.timing.c_period_s);
  rc.time_scale = config.time_scale;
  RealtimeFusion rt(clock, link, link, link, rig.a, rig.b, rig.c, rc);

  RealtimeNavResult res;
  const auto wall0 = std::chrono::steady_clock::now();
  const Duration frame_period = FromSeconds(1.0 / cfg.timing.camera_rate_hz);
  const TimePoint end = TimePoint(FromSeconds(config.duration_s));
  TimePoint next_frame{};
  std::uint64_t seq = 0;
  bool rss_sampled = false;
  rt.Start();
  // The simulator thread is this one: keep pace with the clock.
  while (sim.now() < end) {
    const TimePoint target = std::min(clock.Now(), end);
    res.max_lag_s = std::max(res.max_lag_s, ToSeconds(target - sim.now()));
    if (sim.now() >= target) {
      std::this_thread::sleep_for(std::chrono::microseconds(500));
      continue;
    }
    while (sim.now() < target) {
      sim.robot(0).Drive(link.command());
      sim.Step();
      std::vector<RangeReading> r = sim.robot(0).TakeRanges();
      for (RangeReading& x : r) ApplyTransducerFault(cfg.faults, max_range_m, &x);
      link.PutRanges(r);
      if (sim.now() >= next_frame) {
        next_frame = sim.now() + frame_period;
        CameraFrame f;
        if (rig.Capture(&f.image)) {
          f.odometry = sim.robot(0).Odometry();
          f.stamp = sim.now();
          f.sequence = ++seq;
          link.PutFrame(std::move(f));
        }
      }
    }
    if (!rss_sampled && ToSeconds(sim.now()) >= std::min(60.0, config.duration_s / 2)) {
      res.rss_start_kb = ResidentKb();
      rss_sampled = true;
    }
  }
  rt.Stop();
  res.rss_end_kb = ResidentKb();
  res.stats = rt.stats();
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  res.sim_time_s = ToSeconds(sim.now());
  const RobotTruth& t = sim.truth(0);
  NavRunMetrics& m = res.metrics;
  m.world = world_spec;
  m.controller = policy.name();
  m.faults = cfg.faults.Describe();
  m.seed = cfg.seed;
  m.collisions = t.collisions;
  m.min_clearance_m = t.min_clearance_m;
  m.path_length_m = t.distance_m;
  m.time_s = res.sim_time_s;
  m.safety_interventions = res.stats.safety_interventions;
  m.frames = rig.a.frames();
  m.detections = rig.a.detections();
  m.end = "time";
  return res;
}

}  // namespace sv
