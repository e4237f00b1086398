#include "sonarvision/nav/sim_robot.h"

#include "sonarvision/core/error.h"

namespace sv {

TimePoint ScaledWallClock::Now() const {
  return TimePoint(std::chrono::duration_cast<Duration>(wall_.Now().time_since_epoch() * scale_));
}

void SimulatedRobotConfig::Validate() const {
  run.Validate();
  if (!(time_scale > 0 && time_scale <= 1000))
    throw InputError("--time-scale: must be in (0, 1000]");
  if (!(end_s >= 0 && end_s <= 7 * 24 * 3600))
    throw InputError("end time: must be in [0, 604800] s");
}

namespace {

SimulatedRobotConfig Validated(SimulatedRobotConfig c) {
  c.Validate();
  return c;
}

World WithARobot(World w) {
  if (w.robots.empty()) throw InputError("the world has no robot");
  return w;
}

}  // namespace

SimulatedRobot::SimulatedRobot(World world, SimulatedRobotConfig config)
    : config_(Validated(std::move(config))),
      rng_(config_.run.seed),
      fault_rng_(rng_.Fork(11)),
      image_rng_(rng_.Fork(12)),
      sim_(WithARobot(std::move(world)), NavSimConfig(config_.run), rng_.Fork(10).NextU64()),
      camera_(sim_.world(), config_.run.camera),
      transducers_(sim_.transducers()),
      max_range_m_(sim_.config().sonar.max_range_m),
      clock_(config_.time_scale) {
  effects_.noise_sigma = config_.run.image_noise_sigma;
  odometry_ = sim_.robot(0).Odometry();
  truth_ = sim_.truth(0);
}

SimulatedRobot::~SimulatedRobot() { Stop(); }

void SimulatedRobot::Start() {
  if (running_.exchange(true)) return;
  // The robot's time starts now, not at construction: set-up between the two (the caller's
  // processors, a detector's tables) must not count as lag for the simulator to catch up.
  clock_ = ScaledWallClock(config_.time_scale);
  thread_ = std::thread([this] { Run(); });
}

void SimulatedRobot::Stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

bool SimulatedRobot::WaitFinished(Duration wall) {
  std::unique_lock<std::mutex> lock(mu_);
  done_cv_.wait_for(lock, wall, [this] { return finished_.load(); });
  return finished_.load();
}

std::vector<RangeReading> SimulatedRobot::TakeRanges() {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<RangeReading> out;
  out.swap(ranges_);
  return out;
}

OdometryReading SimulatedRobot::Odometry() const {
  std::lock_guard<std::mutex> lock(mu_);
  return odometry_;
}

void SimulatedRobot::Drive(const DriveCommand& cmd) {
  std::lock_guard<std::mutex> lock(mu_);
  command_ = cmd;
}

std::optional<CameraFrame> SimulatedRobot::TakeFrame() {
  std::lock_guard<std::mutex> lock(mu_);
  std::optional<CameraFrame> f;
  f.swap(frame_);
  return f;
}

RobotTruth SimulatedRobot::truth() const {
  std::lock_guard<std::mutex> lock(mu_);
  return truth_;
}

double SimulatedRobot::sim_time_s() const {
  std::lock_guard<std::mutex> lock(mu_);
  return sim_time_s_;
}

double SimulatedRobot::max_lag_s() const {
  std::lock_guard<std::mutex> lock(mu_);
  return max_lag_s_;
}

std::uint64_t SimulatedRobot::frames_rendered() const {
  std::lock_guard<std::mutex> lock(mu_);
  return frames_;
}

void SimulatedRobot::StepOnce(TimePoint* next_frame) {
  const NavRunConfig& cfg = config_.run;
  DriveCommand cmd;
  {
    std::lock_guard<std::mutex> lock(mu_);
    cmd = command_;
  }
  sim_.robot(0).Drive(cmd);
  sim_.Step();
  std::vector<RangeReading> r = sim_.robot(0).TakeRanges();
  for (RangeReading& x : r) ApplyTransducerFault(cfg.faults, max_range_m_, &x);
  std::optional<CameraFrame> frame;
  if (config_.camera && sim_.now() >= *next_frame) {
    const Duration period = FromSeconds(1.0 / cfg.timing.camera_rate_hz);
    *next_frame += period;  // on the camera's own beat, not the step's rounding of it
    if (*next_frame <= sim_.now()) *next_frame = sim_.now() + period;
    const bool lost =
        cfg.faults.frame_loss_prob > 0 && fault_rng_.Bernoulli(cfg.faults.frame_loss_prob);
    if (!lost) {  // rendered outside the lock: the simulator is this thread's alone
      frame.emplace();
      camera_.Render(sim_.truth(0).pose, ToSeconds(sim_.now()), {}, &frame->image);
      camera_.ApplyEffects(effects_, image_rng_, &frame->image);
      frame->odometry = sim_.robot(0).Odometry();
      frame->stamp = sim_.now();
    }
  }
  std::lock_guard<std::mutex> lock(mu_);
  ranges_.insert(ranges_.end(), r.begin(), r.end());
  if (ranges_.size() > 4096) ranges_.erase(ranges_.begin(), ranges_.end() - 4096);  // bounded
  if (frame) {
    frame->sequence = ++frames_;
    frame_ = std::move(frame);  // an unread frame is replaced: readers see the newest
  }
  odometry_ = sim_.robot(0).Odometry();
  truth_ = sim_.truth(0);
  sim_time_s_ = ToSeconds(sim_.now());
}

void SimulatedRobot::Run() {
  const bool bounded = config_.end_s > 0;
  const TimePoint end = TimePoint(FromSeconds(config_.end_s));
  TimePoint next_frame{};
  while (running_) {
    TimePoint target = clock_.Now();
    if (bounded) target = std::min(target, end);
    {
      std::lock_guard<std::mutex> lock(mu_);
      max_lag_s_ = std::max(max_lag_s_, ToSeconds(target - sim_.now()));
    }
    if (bounded && sim_.now() >= end) break;
    if (sim_.now() >= target) {
      std::this_thread::sleep_for(std::chrono::microseconds(500));
      continue;
    }
    while (running_ && sim_.now() < target) StepOnce(&next_frame);
  }
  if (bounded && sim_.now() >= end) {
    std::lock_guard<std::mutex> lock(mu_);
    finished_ = true;
    done_cv_.notify_all();
  }
}

}  // namespace sv
