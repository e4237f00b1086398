#include "sonarvision/sim/simulator.h"

#include <algorithm>
#include <cmath>

#include "sonarvision/core/error.h"
#include "sonarvision/sonar/ring.h"

namespace sv {

void SimConfig::Validate() const {
  if (step <= Duration::zero() || step > std::chrono::seconds(1)) {
    throw InputError("sim: step must be in (0, 1] s");
  }
  sonar.Validate();
  limits.Validate();
  if (!(clearance_radius_m > 0.0)) throw InputError("sim: clearance_radius_m must be > 0");
  if (odometry.forward_frac_sigma < 0 || odometry.turn_frac_sigma < 0) {
    throw InputError("sim: odometry noise sigmas must be >= 0");
  }
}

/// One simulated robot: the RobotInterface the controllers see, plus its truth.
class Simulator::Robot final : public RobotInterface {
 public:
  Robot(Simulator& sim, int index, const RobotSpec& spec)
      : sim_(sim),
        index_(index),
        sonar_rng_(Rng(sim.seed_).Fork(2 * static_cast<std::uint64_t>(index) + 1)),
        odom_rng_(Rng(sim.seed_).Fork(2 * static_cast<std::uint64_t>(index) + 2)),
        last_(sim.transducers_.size()) {
    truth.name = spec.name;
    truth.pose = spec.start;
    truth.min_clearance_m = sim.config_.clearance_radius_m;
    odom_pose = {0, 0, 0};  // like ARIA: odometry starts at the origin
    // Stagger the first firing so robots do not all fire on the same step.
    next_fire = sim.now();
  }

  std::vector<RangeReading> TakeRanges() override {
    std::vector<RangeReading> out;
    out.swap(pending);
    return out;
  }
  const std::vector<TransducerPose>& Transducers() const override { return sim_.transducers_; }
  double MaxRange_m() const override { return sim_.config_.sonar.max_range_m; }
  OdometryReading Odometry() const override {
    return {odom_pose, odom_v, odom_w, truth.stalled, sim_.now()};
  }
  void Drive(const DriveCommand& cmd) override { command = cmd; }

  Simulator& sim_;
  int index_;
  Rng sonar_rng_, odom_rng_;
  RobotTruth truth;
  DriveCommand command;
  Pose2 odom_pose;
  double odom_v = 0.0, odom_w = 0.0;
  TimePoint next_fire;
  int next_transducer = 0;
  std::vector<RangeReading> pending;
  std::vector<std::optional<SonarMeasurement>> last_;
};

Simulator::Simulator(World world, SimConfig config, std::uint64_t seed)
    : world_(std::move(world)),
      config_(config),
      seed_(seed),
      sonar_(config.sonar),
      transducers_(Pioneer3AtFrontRing()) {
  config_.Validate();
  std::vector<IndexedSegment> segs;
  segs.reserve(world_.walls.size());
  for (const Wall& w : world_.walls) segs.push_back({w.segment, w.appear_s});
  walls_ = std::make_unique<SegmentGrid>(std::move(segs));
  // Robot index covers the world's extent (and the map's); positions outside are clamped.
  robot_lo_ = {0, 0};
  Vec2 hi = world_.size_m;
  if (world_.grid) {
    robot_lo_ = {std::min(0.0, world_.grid->origin_m().x),
                 std::min(0.0, world_.grid->origin_m().y)};
    const Vec2 ghi = world_.grid->origin_m() + world_.grid->extent_m();
    hi = {std::max(hi.x, ghi.x), std::max(hi.y, ghi.y)};
  }
  robot_nx_ =
      std::clamp(static_cast<int>(std::ceil((hi.x - robot_lo_.x) / robot_cell_m_)), 1, 4096);
  robot_ny_ =
      std::clamp(static_cast<int>(std::ceil((hi.y - robot_lo_.y) / robot_cell_m_)), 1, 4096);
  for (const RobotSpec& r : world_.robots) AddRobot(r);
}

Simulator::~Simulator() = default;

int Simulator::AddRobot(const RobotSpec& spec) {
  const OrientedBox fp = Footprint(spec.start);
  RebuildRobotIndex();
  if (Collides(fp, -1)) {
    throw InputError("robot '" + spec.name + "': start pose overlaps a wall, box, map or robot");
  }
  const int index = robot_count();
  robots_.push_back(std::make_unique<Robot>(*this, index, spec));
  robots_.back()->truth.min_clearance_m = config_.track_clearance
                                              ? Clearance(fp, index, config_.clearance_radius_m)
                                              : config_.clearance_radius_m;
  RebuildRobotIndex();
  return index;
}

RobotInterface& Simulator::robot(int i) {
  SV_CHECK(i >= 0 && i < robot_count());
  return *robots_[static_cast<std::size_t>(i)];
}
const RobotTruth& Simulator::truth(int i) const {
  SV_CHECK(i >= 0 && i < robot_count());
  return robots_[static_cast<std::size_t>(i)]->truth;
}
const std::optional<SonarMeasurement>& Simulator::last_sonar(int i, int k) const {
  SV_CHECK(i >= 0 && i < robot_count() && k >= 0 && k < static_cast<int>(transducers_.size()));
  return robots_[static_cast<std::size_t>(i)]->last_[static_cast<std::size_t>(k)];
}

OrientedBox Simulator::Footprint(const Pose2& pose) const {
  return {pose, kP3atLength_m / 2, kP3atWidth_m / 2};
}

std::size_t Simulator::MemoryBytes() const {
  std::size_t n = walls_->MemoryBytes() + (world_.grid ? world_.grid->MemoryBytes() : 0) +
                  robots_.size() * (sizeof(Robot) + 8 * sizeof(std::optional<SonarMeasurement>)) +
                  (robot_cell_start_.capacity() + robot_cell_items_.capacity()) * 4;
  return n;
}

void Simulator::RebuildRobotIndex() {
  const std::size_t ncell =
      static_cast<std::size_t>(robot_nx_) * static_cast<std::size_t>(robot_ny_);
  robot_cell_start_.assign(ncell + 1, 0);
  robot_cell_items_.resize(robots_.size());
  auto cell_of = [&](const Pose2& p) {
    const int x =
        std::clamp(static_cast<int>((p.x_m - robot_lo_.x) / robot_cell_m_), 0, robot_nx_ - 1);
    const int y =
        std::clamp(static_cast<int>((p.y_m - robot_lo_.y) / robot_cell_m_), 0, robot_ny_ - 1);
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(robot_nx_) +
           static_cast<std::size_t>(x);
  };
  for (const auto& r : robots_) ++robot_cell_start_[cell_of(r->truth.pose) + 1];
  for (std::size_t c = 0; c < ncell; ++c) robot_cell_start_[c + 1] += robot_cell_start_[c];
  std::vector<std::uint32_t> fill(robot_cell_start_.begin(), robot_cell_start_.end() - 1);
  for (std::uint32_t i = 0; i < robots_.size(); ++i) {
    robot_cell_items_[fill[cell_of(robots_[i]->truth.pose)]++] = i;
  }
}

template <typename F>
void Simulator::ForRobotsNear(Vec2 lo, Vec2 hi, int ignore, F&& f) const {
  if (robots_.empty()) return;
  // Robots move less than a cell between index rebuilds; widen by one robot radius + slack.
  const double pad = 0.5;
  const int x0 =
      std::clamp(static_cast<int>((lo.x - pad - robot_lo_.x) / robot_cell_m_), 0, robot_nx_ - 1);
  const int x1 =
      std::clamp(static_cast<int>((hi.x + pad - robot_lo_.x) / robot_cell_m_), 0, robot_nx_ - 1);
  const int y0 =
      std::clamp(static_cast<int>((lo.y - pad - robot_lo_.y) / robot_cell_m_), 0, robot_ny_ - 1);
  const int y1 =
      std::clamp(static_cast<int>((hi.y + pad - robot_lo_.y) / robot_cell_m_), 0, robot_ny_ - 1);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const std::size_t c = static_cast<std::size_t>(y) * static_cast<std::size_t>(robot_nx_) +
                            static_cast<std::size_t>(x);
      for (std::uint32_t k = robot_cell_start_[c]; k < robot_cell_start_[c + 1]; ++k) {
        const std::uint32_t i = robot_cell_items_[k];
        if (static_cast<int>(i) == ignore || i >= robots_.size()) continue;
        f(*robots_[i]);
      }
    }
  }
}

std::optional<SurfaceHit> Simulator::CastRay(Vec2 origin, Vec2 dir, double max_m,
                                             int ignore_robot) const {
  ++rays_cast_;
  const double now_s = ToSeconds(now());
  std::optional<SurfaceHit> best = walls_->Cast(origin, dir, max_m, now_s);
  double reach = best ? best->distance_m : max_m;
  if (world_.grid) {
    if (auto g = world_.grid->Cast(origin, dir, reach); g && g->distance_m < reach) {
      best = g;
      reach = g->distance_m;
    }
  }
  if (robots_.size() > 1 || (robots_.size() == 1 && ignore_robot != 0)) {
    const Vec2 end = origin + dir * reach;
    const Vec2 lo{std::min(origin.x, end.x), std::min(origin.y, end.y)};
    const Vec2 hi{std::max(origin.x, end.x), std::max(origin.y, end.y)};
    ForRobotsNear(lo, hi, ignore_robot, [&](const Robot& r) {
      if (auto h = RayBox(origin, dir, Footprint(r.truth.pose), reach);
          h && h->distance_m < reach) {
        best = h;
        reach = h->distance_m;
      }
    });
  }
  return best;
}

bool Simulator::Collides(const OrientedBox& box, int ignore_robot) const {
  const double now_s = ToSeconds(now());
  if (walls_->Collides(box, now_s)) return true;
  if (world_.grid && world_.grid->Collides(box)) return true;
  const double r = box.BoundingRadius();
  const Vec2 c = box.pose.position();
  bool hit = false;
  ForRobotsNear(c - Vec2{r, r}, c + Vec2{r, r}, ignore_robot, [&](const Robot& o) {
    if (!hit && box.Intersects(Footprint(o.truth.pose))) hit = true;
  });
  return hit;
}

double Simulator::Clearance(const OrientedBox& box, int ignore_robot, double radius) const {
  double best = walls_->Clearance(box, radius, ToSeconds(now()));
  if (world_.grid && best > 0.0) best = std::min(best, world_.grid->Clearance(box, best));
  const double r = box.BoundingRadius() + best;
  const Vec2 c = box.pose.position();
  ForRobotsNear(c - Vec2{r, r}, c + Vec2{r, r}, ignore_robot, [&](const Robot& o) {
    Vec2 corners[4];
    const OrientedBox ob = Footprint(o.truth.pose);
    ob.Corners(corners);
    for (int k = 0; k < 4; ++k) {
      best = std::min(best, box.DistanceToSegment({corners[k], corners[(k + 1) % 4]}));
    }
  });
  return best;
}

void Simulator::MoveRobot(Robot& r, double dt) {
  RobotTruth& t = r.truth;
  t.drive = StepDrive(t.drive, r.command, config_.limits, dt);
  const double v = t.drive.forward_mps, w = t.drive.turn_radps;
  if (v == 0.0 && w == 0.0) {
    r.odom_v = r.odom_w = 0.0;
    return;
  }
  // Sub-steps small enough that no footprint point moves more than 1 cm between checks.
  const double sweep = std::abs(v) * dt + std::abs(w) * dt * Footprint(t.pose).BoundingRadius();
  const int n = std::max(1, static_cast<int>(std::ceil(sweep / 0.01)));
  Pose2 free = t.pose;
  bool hit = false;
  double free_frac = 0.0;
  for (int s = 1; s <= n; ++s) {
    const double frac = double(s) / n;
    const Pose2 p = IntegrateUnicycle(t.pose, v, w, dt * frac);
    if (Collides(Footprint(p), r.index_)) {
      // Bisect between the last free sub-step and this one.
      double lo = free_frac, hi = frac;
      for (int k = 0; k < 10; ++k) {
        const double mid = (lo + hi) / 2;
        if (Collides(Footprint(IntegrateUnicycle(t.pose, v, w, dt * mid)), r.index_)) {
          hi = mid;
        } else {
          lo = mid;
        }
      }
      free_frac = lo;
      free = IntegrateUnicycle(t.pose, v, w, dt * lo);
      hit = true;
      break;
    }
    free = p;
    free_frac = frac;
  }
  t.distance_m += (free.position() - t.pose.position()).Norm();
  t.pose = free;
  if (hit) {
    t.drive = {0.0, 0.0};
    t.stalled = true;
    if (!t.in_contact) ++t.collisions;
    t.in_contact = true;
  } else {
    t.stalled = false;
    t.in_contact = false;
  }
  // Odometry integrates what the wheels did, with optional noise.
  const OdometryNoise& on = config_.odometry;
  const double moved = free_frac * dt;
  double ov = v, ow = w;
  if (on.forward_frac_sigma > 0) ov *= 1.0 + r.odom_rng_.Normal(0.0, on.forward_frac_sigma);
  if (on.turn_frac_sigma > 0) ow *= 1.0 + r.odom_rng_.Normal(0.0, on.turn_frac_sigma);
  ow += on.turn_bias_radps;
  r.odom_pose = IntegrateUnicycle(r.odom_pose, ov, ow, moved);
  r.odom_v = hit ? 0.0 : ov;
  r.odom_w = hit ? 0.0 : ow;
}

void Simulator::FireSonars(Robot& r) {
  const TimePoint t_now = now();
  while (r.next_fire <= t_now) {
    const int k = r.next_transducer;
    const TransducerPose& tp = transducers_[static_cast<std::size_t>(k)];
    const Pose2 world_pose{r.truth.pose.Transform(tp.position_m).x,
                           r.truth.pose.Transform(tp.position_m).y,
                           r.truth.pose.heading_rad + tp.heading_rad};
    const int self = r.index_;
    const SonarMeasurement m = sonar_.Fire(
        world_pose, [&](Vec2 o, Vec2 d, double max_m) { return CastRay(o, d, max_m, self); },
        r.sonar_rng_);
    r.last_[static_cast<std::size_t>(k)] = m;
    r.pending.push_back({k, m.range_m, m.echo, r.next_fire});
    if (r.pending.size() > 4096) r.pending.erase(r.pending.begin());  // nobody reads: bound it
    r.next_transducer = (k + 1) % static_cast<int>(transducers_.size());
    r.next_fire += config_.sonar.firing_interval;
  }
}

void Simulator::Step() {
  const double dt = ToSeconds(config_.step);
  for (auto& r : robots_) MoveRobot(*r, dt);
  clock_.Advance(config_.step);
  RebuildRobotIndex();
  for (auto& r : robots_) {
    FireSonars(*r);
    if (config_.track_clearance) {
      // Only a nearer obstacle can lower the minimum: search no further than it.
      RobotTruth& t = r->truth;
      if (t.min_clearance_m > 0.0) {
        t.min_clearance_m = Clearance(Footprint(t.pose), r->index_, t.min_clearance_m);
      }
    }
  }
  robot_steps_ += robots_.size();
}

}  // namespace sv
