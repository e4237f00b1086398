#include "sonarvision/sim/simulator.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "sonarvision/core/error.h"
#include "sonarvision/sonar/ring.h"

namespace sv {
namespace {
constexpr std::size_t kBruteForceRobots = 8;
// How far beyond a robot's minimum clearance its static clearance is searched.
constexpr double kStaticSearchMargin_m = 0.02;
// How far, at least, a robot's gap to the other robots is searched when its bound is refreshed.
constexpr double kRobotGapReach_m = 0.3;
// Summed travel beyond which every robot's gap bound is rebased (keeps the sums' rounding far
// below the 1e-9 margins).
constexpr double kRebaseTravel_m = 1.0;
}  // namespace

void SimConfig::Validate() const {
  if (step <= Duration::zero() || step > std::chrono::seconds(1)) {
    throw InputError("sim: step must be in (0, 1] s");
  }
  sonar.Validate();
  limits.Validate();
  body.Validate();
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
    start = spec.start;
    footprint = BoxTester(sim.Footprint(spec.start));
    footprint_heading_rad = spec.start.heading_rad;
    truth.min_clearance_m = sim.config_.clearance_radius_m;
    odom_pose = {0, 0, 0};  // like ARIA: odometry starts at the origin
    // Stagger the first firing so robots do not all fire on the same step.
    next_fire = sim.now();
  }

  std::vector<RangeReading> TakeRanges() override {
    std::vector<RangeReading> out;
    if (pending.empty()) return out;  // most steps fire nothing: no allocation
    out.swap(pending);
    pending.reserve(out.capacity());
    return out;
  }
  const std::vector<TransducerPose>& Transducers() const override { return sim_.transducers_; }
  double MaxRange_m() const override { return sim_.config_.sonar.max_range_m; }
  OdometryReading Odometry() const override {
    return {odom_pose, odom_v, odom_w, truth.stalled, sim_.now()};
  }
  void Drive(const DriveCommand& cmd) override { command = cmd; }

  /// After a step's motion: one contact, one collision (pushing on, or creeping back into the
  /// bisection gap, is the same contact until the robot has moved 1 cm freely).
  void UpdateContact(bool hit, double sweep) {
    if (hit) {
      truth.drive = {0.0, 0.0};
      truth.stalled = true;
      if (!truth.in_contact) ++truth.collisions;
      truth.in_contact = true;
      free_travel_m = 0.0;
    } else {
      truth.stalled = false;
      free_travel_m += sweep;
      if (free_travel_m > 0.01) truth.in_contact = false;
    }
  }
  /// Odometry integrates what the wheels did (v, w for `moved` seconds), with optional noise.
  void IntegrateOdometry(const OdometryNoise& on, double v, double w, double moved, bool hit) {
    double ov = v, ow = w;
    if (on.forward_frac_sigma > 0) ov *= 1.0 + odom_rng_.Normal(0.0, on.forward_frac_sigma);
    if (on.turn_frac_sigma > 0) ow *= 1.0 + odom_rng_.Normal(0.0, on.turn_frac_sigma);
    ow += on.turn_bias_radps;
    odom_pose = OdometryStep(ov, ow, moved);
    odom_v = hit ? 0.0 : ov;
    odom_w = hit ? 0.0 : ow;
  }

  /// IntegrateUnicycle(odom_pose, v, w, dt), bit for bit, with the sine and cosine of the
  /// starting heading kept from the step before (where it was the end heading).
  Pose2 OdometryStep(double v, double w, double dt) {
    const Pose2& p = odom_pose;
    const double dth = w * dt;
    if (dt == 0.0 && p.x_m != 0.0 && p.y_m != 0.0 && std::isfinite(v)) {
      // What IntegrateUnicycle() gives over no time (a stalled robot): its displacement v * 0 *
      // cos(...) is a zero, and adding a zero leaves a non-zero coordinate as it is.
      return {p.x_m, p.y_m, WrapAngle(p.heading_rad + dth)};
    }
    if (std::abs(dth) < 1e-9) return IntegrateUnicycle(p, v, w, dt);
    const double h1 = p.heading_rad + dth;
    const double s1 = std::sin(h1), c1 = std::cos(h1);
    if (std::bit_cast<std::uint64_t>(odom_trig_heading_rad) !=
        std::bit_cast<std::uint64_t>(p.heading_rad)) {
      odom_sin = std::sin(p.heading_rad);
      odom_cos = std::cos(p.heading_rad);
    }
    const double r = v / w;
    const Pose2 next{p.x_m + r * (s1 - odom_sin), p.y_m + -r * (c1 - odom_cos), WrapAngle(h1)};
    // Kept only when the end heading needed no wrapping (the values are those of h1).
    odom_trig_heading_rad =
        std::bit_cast<std::uint64_t>(next.heading_rad) == std::bit_cast<std::uint64_t>(h1)
            ? h1
            : std::numeric_limits<double>::quiet_NaN();
    odom_sin = s1;
    odom_cos = c1;
    return next;
  }

  Simulator& sim_;
  int index_;
  Rng sonar_rng_, odom_rng_;
  RobotTruth truth;
  BoxTester footprint{OrientedBox{}};  // at truth.pose, kept in step with it
  double footprint_heading_rad = 0.0;  // the heading whose cosine and sine it holds
  double static_free_m = 0.0;          // lower bound on the distance to static geometry
  // The pose of the last Clearance() search (its static part cannot drop while it stays there).
  Pose2 clearance_pose{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
  // That search's static clearance, less the footprint travel since (a lower bound on it).
  double static_seen_m = 0.0;
  double free_travel_m = 0.0;  // footprint travel since the last contact
  // When the footprint last changed, and how many footprint changes the last robot part of a
  // clearance search had seen (as values of Simulator::footprint_changes_).
  std::uint64_t footprint_changed = 0;
  std::uint64_t robots_seen = 0;
  // A lower bound on the bounding-circle gap to every other robot when the summed travel
  // (Simulator::travel_done_m_) was robot_gap_travel_m (-inf: none), and the move phase before
  // which it is not searched again.
  double robot_gap_m = -std::numeric_limits<double>::infinity();
  double robot_gap_travel_m = 0.0;
  std::uint64_t robot_gap_retry = 0;
  // The inputs of a step whose first sub-step met static geometry with nothing to bisect (a
  // robot pushing against a wall), and where it left the robot. Static geometry never goes
  // away, so the same inputs give that same step again.
  struct StaticStall {
    Pose2 pose{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
    double cos_heading = 0.0, sin_heading = 0.0, v = 0.0, w = 0.0, dt = 0.0;
    Pose2 free;
    BoxTester free_box{OrientedBox{}};
  } stall;
  DriveCommand command;
  Pose2 odom_pose;
  double odom_v = 0.0, odom_w = 0.0;
  // The heading whose sine and cosine odom_sin and odom_cos hold (NaN: none).
  double odom_trig_heading_rad = std::numeric_limits<double>::quiet_NaN();
  double odom_sin = 0.0, odom_cos = 0.0;
  TimePoint next_fire;
  Pose2 start;
  int next_transducer = 0;
  std::vector<RangeReading> pending;
  std::vector<std::optional<SonarMeasurement>> last_;
};

Simulator::Simulator(World world, SimConfig config, std::uint64_t seed)
    : world_(std::move(world)),
      config_(config),
      seed_(seed),
      sonar_(config.sonar),
      transducers_(config.body.transducers) {
  config_.Validate();
  robot_pad_m_ = std::max(0.5, config_.body.ReachFromCenter_m() + 0.1);
  // The beam's half-angle a: cos a, sin a and the sagitta per metre of its arc, 1 - cos(a/2).
  const double a = config_.sonar.cone.radians() / 2;
  beam_cos_ = std::cos(a);
  beam_sin_ = std::sin(a);
  beam_sagitta_ = 1.0 - std::cos(a / 2);
  std::vector<IndexedSegment> segs;
  segs.reserve(world_.walls.size());
  for (const Wall& w : world_.walls) segs.push_back({w.segment, w.appear_s});
  walls_ = std::make_unique<SegmentGrid>(std::move(segs));
  // Every wall end is a point reflector; ends shared by two walls (corners) count once.
  for (const Wall& w : world_.walls) {
    edges_.push_back({w.segment.a, w.appear_s});
    edges_.push_back({w.segment.b, w.appear_s});
  }
  std::sort(edges_.begin(), edges_.end(), [](const EdgePoint& l, const EdgePoint& r) {
    return l.p.x != r.p.x ? l.p.x < r.p.x
                          : (l.p.y != r.p.y ? l.p.y < r.p.y : l.appear_s < r.appear_s);
  });
  edges_.erase(std::unique(edges_.begin(), edges_.end(),
                           [](const EdgePoint& l, const EdgePoint& r) {
                             return std::abs(l.p.x - r.p.x) < 1e-9 &&
                                    std::abs(l.p.y - r.p.y) < 1e-9;
                           }),
               edges_.end());
  // Robot index covers the world's extent (and the map's); positions outside are clamped.
  robot_lo_ = {0, 0};
  Vec2 hi = world_.size_m;
  if (world_.grid) {
    robot_lo_ = {std::min(0.0, world_.grid->origin_m().x),
                 std::min(0.0, world_.grid->origin_m().y)};
    const Vec2 ghi = world_.grid->origin_m() + world_.grid->extent_m();
    hi = {std::max(hi.x, ghi.x), std::max(hi.y, ghi.y)};
  }
  robot_hi_ = hi;
  next_appear_s_ = NextAppearance(-std::numeric_limits<double>::infinity());
  for (const RobotSpec& r : world_.robots) AddRobot(r);
}

Simulator::~Simulator() = default;

double Simulator::NextAppearance(double after_s) const {
  double next = std::numeric_limits<double>::infinity();
  for (const Wall& w : world_.walls) {
    if (w.appear_s > after_s) next = std::min(next, w.appear_s);
  }
  return next;
}

int Simulator::AddRobot(const RobotSpec& spec) {
  const OrientedBox fp = Footprint(spec.start);
  RebuildRobotIndex();
  if (Collides(fp, -1)) {
    throw InputError("robot '" + spec.name + "': start pose overlaps a wall, box, map or robot");
  }
  const int index = robot_count();
  robots_.push_back(std::make_unique<Robot>(*this, index, spec));
  FootprintChanged(*robots_.back());
  ForgetRobotGaps();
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
  const RobotBody& b = config_.body;
  if (b.center_offset_m == 0.0) return {pose, b.length_m / 2, b.width_m / 2};
  const Vec2 c = pose.Transform({b.center_offset_m, 0.0});
  return {{c.x, c.y, pose.heading_rad}, b.length_m / 2, b.width_m / 2};
}

std::size_t Simulator::MemoryBytes() const {
  std::size_t n = walls_->MemoryBytes() + (world_.grid ? world_.grid->MemoryBytes() : 0) +
                  robots_.size() * (sizeof(Robot) +
                                    transducers_.size() * sizeof(std::optional<SonarMeasurement>)) +
                  (robot_cell_start_.capacity() + robot_cell_items_.capacity()) * 4 +
                  active_edges_.MemoryBytes();
  return n;
}

void Simulator::RebuildRobotIndex() {
  if (robots_.size() <= kBruteForceRobots) {
    // Few robots are tested one by one (and big worlds skip the per-step index cost).
    robot_cell_start_.assign(2, 0);
    robot_nx_ = robot_ny_ = 1;
    return;
  }
  // Cells of at least 2 m, and not many more cells than four per robot.
  const Vec2 ext = robot_hi_ - robot_lo_;
  const double min_cell = std::sqrt(ext.x * ext.y / (4.0 * double(robots_.size())));
  robot_cell_m_ = std::max(2.0, min_cell);
  robot_nx_ = std::clamp(static_cast<int>(std::ceil(ext.x / robot_cell_m_)), 1, 4096);
  robot_ny_ = std::clamp(static_cast<int>(std::ceil(ext.y / robot_cell_m_)), 1, 4096);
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
  if (robots_.size() <= kBruteForceRobots) {
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      if (static_cast<int>(i) != ignore) f(*robots_[i]);
    }
    return;
  }
  // Robots move less than a cell between index rebuilds; widen by one robot's reach + slack.
  const double pad = robot_pad_m_;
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
  std::optional<SurfaceHit> best = CastStatic(origin, dir, max_m);
  double reach = best ? best->distance_m : max_m;
  if (!robots_.empty()) {
    const Vec2 end = origin + dir * reach;
    const Vec2 lo{std::min(origin.x, end.x), std::min(origin.y, end.y)};
    const Vec2 hi{std::max(origin.x, end.x), std::max(origin.y, end.y)};
    ForRobotsNear(lo, hi, ignore_robot, [&](const Robot& r) {
      // Most robots near the ray's bounds are off its line.
      if (!r.footprint.MayMeetRay(origin, dir, reach)) return;
      SurfaceHit h;
      if (r.footprint.Ray(origin, dir, reach, &h.distance_m, &h.normal) && h.distance_m < reach) {
        best = h;
        reach = h.distance_m;
      }
    });
  }
  return best;
}

bool Simulator::Collides(const OrientedBox& box, int ignore_robot) const {
  const BoxTester tester(box);
  return CollidesStatic(tester) || CollidesRobots(tester, ignore_robot);
}

bool Simulator::CollidesStatic(const BoxTester& tester) const {
  const double now_s = ToSeconds(now());
  if (walls_->Collides(tester, now_s)) return true;
  return world_.grid && world_.grid->Collides(tester);
}

bool Simulator::CollidesStaticWithBound(const BoxTester& tester, double* bound_m) const {
  // A margin of 0.3 m lets a robot in the open skip static checks for many steps.
  constexpr double kMargin_m = 0.3;
  if (walls_->CollidesWithBound(tester, kMargin_m, ToSeconds(now()), bound_m)) return true;
  if (world_.grid) {
    if (world_.grid->Collides(tester)) {
      *bound_m = 0.0;
      return true;
    }
    *bound_m = std::min(*bound_m, world_.grid->ClearanceLowerBound(tester));
  }
  return false;
}

bool Simulator::CollidesRobots(const BoxTester& tester, int ignore_robot) const {
  const double r = tester.radius();
  const Vec2 c = tester.center();
  bool hit = false;
  ForRobotsNear(c - Vec2{r, r}, c + Vec2{r, r}, ignore_robot, [&](const Robot& o) {
    if (!hit && tester.Intersects(o.footprint)) hit = true;
  });
  return hit;
}

double Simulator::Clearance(const OrientedBox& box, int ignore_robot, double radius) const {
  const BoxTester tester(box);
  return RobotClearance(box, tester, ignore_robot,
                        StaticClearance(box, tester, radius, /*outside_map=*/false));
}

double Simulator::StaticClearance(const OrientedBox& box, const BoxTester& tester, double radius,
                                  bool outside_map) const {
  const double best = walls_->Clearance(tester, radius, ToSeconds(now()));
  if (!world_.grid || !(best > 0.0)) return best;
  return std::min(best, outside_map ? world_.grid->ClearanceOutside(box, tester, best)
                                    : world_.grid->Clearance(box, tester, best));
}

double Simulator::RobotClearance(const OrientedBox& box, const BoxTester& tester, int ignore_robot,
                                 double best) const {
  const double r = box.BoundingRadius() + best;
  const Vec2 c = box.pose.position();
  const double hl = box.half_length_m, hw = box.half_width_m;
  ForRobotsNear(c - Vec2{r, r}, c + Vec2{r, r}, ignore_robot, [&](const Robot& o) {
    // Bounding circles first: most robots are farther than the current best.
    const double gap = (o.footprint.center() - c).Norm() - o.footprint.radius() - tester.radius();
    if (gap >= best) return;
    const Vec2* k = o.footprint.corners();
    // In the box's frame, how far a piece of o lies beyond the box along either axis: a lower
    // bound on its distance (far above rounding with the margin below).
    Vec2 l[4];
    for (int i = 0; i < 4; ++i) l[i] = tester.ToLocal(k[i]);
    auto beyond = [&](Vec2 lo, Vec2 hi) {
      return std::max(std::max(lo.x - hl, -hl - hi.x), std::max(lo.y - hw, -hw - hi.y));
    };
    const double far = best + 1e-9;
    Vec2 lo = l[0], hi = l[0];
    for (int i = 1; i < 4; ++i) {
      lo = {std::min(lo.x, l[i].x), std::min(lo.y, l[i].y)};
      hi = {std::max(hi.x, l[i].x), std::max(hi.y, l[i].y)};
    }
    if (beyond(lo, hi) > far) return;
    for (int i = 0; i < 4; ++i) {
      const Vec2 a = l[i], b = l[(i + 1) % 4];
      if (beyond({std::min(a.x, b.x), std::min(a.y, b.y)},
                 {std::max(a.x, b.x), std::max(a.y, b.y)}) > far) {
        continue;
      }
      const Segment edge{k[i], k[(i + 1) % 4]};
      // The box lies within its radius of c: an edge that far beyond the best cannot lower it.
      if (DistancePointSegment(c, edge) - tester.radius() > best + 1e-9) continue;
      best = std::min(best, tester.DistanceToSegment(edge));
    }
  });
  return best;
}

/// How far a robot got in one step: the last free pose (with its footprint) and the fraction of
/// the step it reached, and whether it stopped at a contact.
struct Simulator::Sweep {
  Pose2 free;
  BoxTester free_box;
  bool hit = false;
  double free_frac = 0.0;
};

namespace {
bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
}  // namespace

inline Simulator::Sweep Simulator::SweepFootprint(Robot& r, double v, double w, double dt,
                                                  double sweep, bool check_static,
                                                  double* bound) const {
  const RobotTruth& t = r.truth;
  // Sub-steps small enough that no footprint point moves more than 1 cm between checks.
  const int n = std::max(1, static_cast<int>(std::ceil(sweep / 0.01)));
  const double c0 = r.footprint.cos_heading(), s0 = r.footprint.sin_heading();
  const double hl = config_.body.length_m / 2, hw = config_.body.width_m / 2;
  const double off = config_.body.center_offset_m;
  // Pose after `frac` of the step, with the footprint there (one sincos).
  auto advance = [&](double frac, BoxTester* box) {
    double c1, s1;
    const Pose2 p = IntegrateUnicycle(t.pose, c0, s0, v, w, dt * frac, &c1, &s1);
    const Vec2 center = off == 0.0 ? Vec2{p.x_m, p.y_m} : Vec2{p.x_m + off * c1, p.y_m + off * s1};
    *box = BoxTester(center, c1, s1, hl, hw);
    return p;
  };
  // No sub-step's footprint can meet another robot while r's gap bound (which counts r's sweep)
  // stays positive.
  const bool check_robots = !(RobotGapBound(r) > 1e-9);
  bool static_hit = false;  // whether the static part of the last check met something
  auto collides = [&](const BoxTester& box) {
    static_hit = check_static && CollidesStaticWithBound(box, bound);
    return static_hit || (check_robots && CollidesRobots(box, r.index_));
  };
  Sweep m{t.pose, r.footprint};
  const Robot::StaticStall& st = r.stall;
  if (check_static && SameBits(st.pose.x_m, t.pose.x_m) && SameBits(st.pose.y_m, t.pose.y_m) &&
      SameBits(st.pose.heading_rad, t.pose.heading_rad) && SameBits(st.cos_heading, c0) &&
      SameBits(st.sin_heading, s0) && SameBits(st.v, v) && SameBits(st.w, w) &&
      SameBits(st.dt, dt)) {
    // The step of r.stall again: the first sub-step's footprint (the same doubles) meets static
    // geometry as it did (walls, boxes and map only ever appear), whatever the robots do; the
    // bisection has no iteration (the same sweep), so the robot ends at advance(0) of the same
    // inputs, where that step left it.
    m.free = st.free;
    m.free_box = st.free_box;
    m.hit = true;
    return m;
  }
  BoxTester box = r.footprint;
  for (int s = 1; s <= n; ++s) {
    const double frac = double(s) / n;
    const Pose2 p = advance(frac, &box);
    if (collides(box)) {
      // Bisect between the last free sub-step and this one, to 0.5 mm of footprint travel.
      double lo = m.free_frac, hi = frac;
      const double span_m = sweep / n;
      const int iterations =
          span_m > 0.0005 ? static_cast<int>(std::ceil(std::log2(span_m / 0.0005))) : 0;
      const bool stall = s == 1 && static_hit && iterations == 0;
      for (int k = 0; k < iterations; ++k) {
        const double mid = (lo + hi) / 2;
        advance(mid, &box);
        if (collides(box)) {
          hi = mid;
        } else {
          lo = mid;
        }
      }
      m.free_frac = lo;
      m.free = advance(lo, &m.free_box);
      m.hit = true;
      if (stall) r.stall = {t.pose, c0, s0, v, w, dt, m.free, m.free_box};
      break;
    }
    m.free = p;
    m.free_box = box;
    m.free_frac = frac;
  }
  return m;
}

void Simulator::MoveRobot(Robot& r, double dt) {
  RobotTruth& t = r.truth;
  t.drive = StepDrive(t.drive, r.command, config_.limits, dt);
  const double v = t.drive.forward_mps, w = t.drive.turn_radps;
  if (v == 0.0 && w == 0.0) {
    r.odom_v = r.odom_w = 0.0;
    return;
  }
  // `sweep` bounds how far any footprint point moves this step.
  const double sweep =
      std::abs(v) * dt +
      std::abs(w) * dt * (r.footprint.radius() + std::abs(config_.body.center_offset_m));
  // Static geometry (walls, boxes, map) is skipped while the robot provably cannot reach it:
  // static_free_m is a lower bound on its distance, spent as the robot moves. The last
  // clearance search bounds it too: a map cell's clearance is measured from its centre, so its
  // square may reach (sqrt(2) - 1) / 2 of a cell nearer.
  const double cell_m = world_.grid ? world_.grid->resolution_m() : 0.0;
  r.static_free_m = std::max(r.static_free_m, r.static_seen_m - 0.5 * cell_m - 1e-9);
  const bool check_static = !(r.static_free_m > sweep);
  r.static_seen_m -= sweep;
  phase_sweep_m_ = std::max(phase_sweep_m_, sweep);
  double bound = 0.0;  // static distance bound at the last pose checked
  const Sweep m = SweepFootprint(r, v, w, dt, sweep, check_static, &bound);
  t.distance_m += (m.free.position() - t.pose.position()).Norm();
  // The heading IntegrateUnicycle() took the footprint's cosine and sine of (before wrapping).
  const double footprint_heading_rad = t.pose.heading_rad + w * (dt * m.free_frac);
  // Bit for bit: UpdateClearance() skips robots whose pose and footprint stand still.
  const bool changed = !(m.free == t.pose) || footprint_heading_rad != r.footprint_heading_rad ||
                       !(m.free_box.center() == r.footprint.center()) ||
                       m.free_box.cos_heading() != r.footprint.cos_heading() ||
                       m.free_box.sin_heading() != r.footprint.sin_heading();
  r.footprint_heading_rad = footprint_heading_rad;
  t.pose = m.free;
  r.footprint = m.free_box;
  if (changed) FootprintChanged(r);
  r.static_free_m = !check_static ? r.static_free_m - sweep : (m.hit ? 0.0 : bound);
  r.UpdateContact(m.hit, sweep);
  r.IntegrateOdometry(config_.odometry, v, w, m.free_frac * dt, m.hit);
}

void Simulator::FootprintChanged(Robot& r) { r.footprint_changed = ++footprint_changes_; }

double Simulator::RobotGapBound(const Robot& r) const {
  // Each of two robots moved at most the longest sweep of every phase since the search, and of
  // the phase under way (phase_sweep_m_ holds r's own sweep once it moves).
  return r.robot_gap_m - 2.0 * ((travel_done_m_ - r.robot_gap_travel_m) + phase_sweep_m_);
}

void Simulator::RefreshRobotGap(Robot& r) {
  // The bound serves the motion checks while it exceeds the sweep, and the clearance while it
  // reaches r's minimum: it is searched again, a little beyond both, when it would not survive
  // two more phases like the last one (at most once per few phases for a robot with company).
  constexpr double kBeyond_m = 0.1;
  constexpr std::uint64_t kRetryPhases = 4;
  if (move_phases_ < r.robot_gap_retry) return;
  const double travel = 4.0 * last_phase_sweep_m_;
  const double needed = std::max(travel, config_.track_clearance ? r.truth.min_clearance_m : 0.0);
  if (RobotGapBound(r) >= needed + travel + 1e-9) return;
  const double reach = std::max(kRobotGapReach_m, needed + travel + kBeyond_m);
  // Every robot whose gap is below the reach has its centre, hence its footprint, in the square
  // (all footprints have r's radius); the index finds every footprint meeting it.
  const Vec2 c = r.footprint.center();
  const double own = r.footprint.radius();
  const double q = 2.0 * own + reach;
  double gap = reach;
  ForRobotsNear(c - Vec2{q, q}, c + Vec2{q, q}, r.index_, [&](const Robot& o) {
    gap = std::min(gap, (o.footprint.center() - c).Norm() - o.footprint.radius() - own);
  });
  r.robot_gap_m = gap;
  r.robot_gap_travel_m = travel_done_m_;
  r.robot_gap_retry = gap < needed + travel ? move_phases_ + kRetryPhases : 0;
}

void Simulator::ForgetRobotGaps() {
  for (auto& r : robots_) {
    r->robot_gap_m = -std::numeric_limits<double>::infinity();
    r->robot_gap_retry = 0;
  }
}

void Simulator::EndMovePhase() {
  travel_done_m_ += phase_sweep_m_;
  last_phase_sweep_m_ = phase_sweep_m_;
  phase_sweep_m_ = 0.0;
  if (travel_done_m_ < kRebaseTravel_m) return;
  // Spend each bound's travel now, so that the sums start again from zero (1e-12 covers the
  // rounding of the subtraction).
  for (auto& r : robots_) {
    r->robot_gap_m -= 2.0 * (travel_done_m_ - r->robot_gap_travel_m) + 1e-12;
    r->robot_gap_travel_m = 0.0;
  }
  travel_done_m_ = 0.0;
}

bool Simulator::RobotNearerThan(const Robot& r, double m, std::uint64_t changed_after) const {
  // RobotClearance()'s bounding-circle test, as it computes it: false when it passes over every
  // other robot (and so returns m itself).
  const OrientedBox box = Footprint(r.truth.pose);
  const double reach = box.BoundingRadius() + m;
  const Vec2 c = box.pose.position();
  const double own = r.footprint.radius();
  bool near = false;
  ForRobotsNear(c - Vec2{reach, reach}, c + Vec2{reach, reach}, r.index_, [&](const Robot& o) {
    if (o.footprint_changed <= changed_after) return;
    const double gap = (o.footprint.center() - c).Norm() - o.footprint.radius() - own;
    if (!(gap >= m)) near = true;
  });
  return near;
}

void Simulator::UpdateClearance(Robot& r) {
  // Only a nearer obstacle can lower the minimum m: search no further than it. The static part
  // (walls, boxes, map) returns m itself while a lower bound on its distance exceeds m (with a
  // margin far above rounding): the bound of the motion checks, the last static search's value
  // less the travel since, or the pose of that search.
  RobotTruth& t = r.truth;
  const double m = t.min_clearance_m;
  if (!(m > 0.0)) return;
  const bool static_far =
      r.static_free_m >= m + 1e-9 || r.static_seen_m >= m + 1e-9 || t.pose == r.clearance_pose;
  // Nor can the robot part when r and every robot nearer than m stand as they stood at the
  // last search (it then found nothing nearer than m, which has only dropped since).
  const std::uint64_t changed_after = r.footprint_changed <= r.robots_seen ? r.robots_seen : 0;
  // No robot is nearer than m while r's gap bound is at least m.
  const bool robots_far = RobotGapBound(r) >= m + 1e-9;
  if (static_far && (robots_far || !RobotNearerThan(r, m, changed_after))) return;
  const OrientedBox box = Footprint(t.pose);
  // BoxTester(box) is the footprint itself unless wrapping changed the heading.
  const BoxTester tester =
      t.pose.heading_rad == r.footprint_heading_rad ? r.footprint : BoxTester(box);
  double best = m;
  if (!static_far) {
    // Searched beyond m, the value bounds the static distance for the steps that follow; the
    // minimum over the same values below m is the same number.
    // A robot's footprint overlaps no map cell (every pose it takes passed Collides(), or a
    // bound kept it away from the map).
    const double s = StaticClearance(box, tester, m + kStaticSearchMargin_m, /*outside_map=*/true);
    r.static_seen_m = s;
    r.clearance_pose = t.pose;
    best = std::min(m, s);
  }
  // RobotClearance() passes over every robot whose bounding circle is best or more away.
  t.min_clearance_m =
      RobotGapBound(r) >= best + 1e-9 ? best : RobotClearance(box, tester, r.index_, best);
  r.robots_seen = footprint_changes_;
}

void Simulator::UpdateActiveEdges(double now_s) {
  if (now_s < next_edge_appear_s_) return;
  std::vector<Vec2> active;
  next_edge_appear_s_ = std::numeric_limits<double>::infinity();
  for (const EdgePoint& e : edges_) {
    if (e.appear_s <= now_s) {
      active.push_back(e.p);
    } else {
      next_edge_appear_s_ = std::min(next_edge_appear_s_, e.appear_s);
    }
  }
  active_edges_ = PointGrid(std::move(active), config_.sonar.edge_range_m);
}

void Simulator::FireSonars(Robot& r) {
  const TimePoint t_now = now();
  if (config_.sonar.edge_echoes) UpdateActiveEdges(ToSeconds(t_now));
  while (r.next_fire <= t_now) {
    const int k = r.next_transducer;
    const TransducerPose& tp = transducers_[static_cast<std::size_t>(k)];
    const Vec2 at = r.truth.pose.Transform(tp.position_m);
    const Pose2 world_pose{at.x, at.y, r.truth.pose.heading_rad + tp.heading_rad};
    const int self = r.index_;
    // The sonar model skips every edge beyond its edge range: it sees only those within.
    if (config_.sonar.edge_echoes) active_edges_.Within(at, &edges_in_reach_);
    // Every ray of the firing (the cone's and those to edges in it) lies in this beam.
    GatherBeamRobots(at, UnitFromAngle(world_pose.heading_rad),
                     std::max(config_.sonar.max_range_m,
                              config_.sonar.edge_echoes ? config_.sonar.edge_range_m : 0.0),
                     self);
    const SonarMeasurement m = sonar_.Fire(
        world_pose, [&](Vec2 o, Vec2 d, double max_m) { return CastBeamRay(o, d, max_m); },
        std::span<const Vec2>(edges_in_reach_), r.sonar_rng_);
    r.last_[static_cast<std::size_t>(k)] = m;
    r.pending.push_back({k, m.range_m, m.echo, r.next_fire});
    if (r.pending.size() > 4096) r.pending.erase(r.pending.begin());  // nobody reads: bound it
    r.next_transducer = (k + 1) % static_cast<int>(transducers_.size());
    r.next_fire += config_.sonar.firing_interval;
  }
}

bool Simulator::Teleport(int i, const Pose2& pose) {
  Robot& r = *robots_.at(static_cast<std::size_t>(i));
  if (Collides(Footprint(pose), i)) return false;
  r.truth.pose = pose;
  r.footprint = BoxTester(Footprint(pose));
  FootprintChanged(r);
  r.footprint_heading_rad = pose.heading_rad;
  r.static_free_m = 0.0;
  r.static_seen_m = 0.0;
  r.free_travel_m = 0.0;
  ForgetRobotGaps();
  RebuildRobotIndex();
  return true;
}

void Simulator::ResetRobot(int i) {
  Robot& r = *robots_.at(static_cast<std::size_t>(i));
  r.command = {};
  r.truth.drive = {};
  r.odom_pose = {0, 0, 0};
  r.odom_v = r.odom_w = 0.0;
  if (!Teleport(i, r.start)) {
    // Something stands on the start now: stay where it is, but stopped and re-zeroed.
    r.static_free_m = 0.0;
  }
}

void Simulator::ForgetStaticBounds() {
  for (auto& r : robots_) {
    r->static_free_m = 0.0;
    r->static_seen_m = 0.0;
    r->clearance_pose.x_m = std::numeric_limits<double>::quiet_NaN();
  }
}

void Simulator::Step() {
  const double dt = ToSeconds(config_.step);
  // A box appears during this step: every robot's static distance bound is void, and so are
  // the bounds this step's motion finds (they are taken at its start, before the box).
  const bool box_appears = ToSeconds(now()) + dt >= next_appear_s_;
  if (box_appears) {
    ForgetStaticBounds();
    next_appear_s_ = NextAppearance(ToSeconds(now()) + dt);
  }
  ++move_phases_;
  for (auto& r : robots_) MoveRobot(*r, dt);
  EndMovePhase();
  if (box_appears) ForgetStaticBounds();
  clock_.Advance(config_.step);
  RebuildRobotIndex();
  for (auto& r : robots_) {
    RefreshRobotGap(*r);
    FireSonars(*r);
    if (config_.track_clearance) UpdateClearance(*r);
  }
  robot_steps_ += robots_.size();
}

std::optional<SurfaceHit> Simulator::CastStatic(Vec2 origin, Vec2 dir, double max_m) const {
  std::optional<SurfaceHit> best = walls_->Cast(origin, dir, max_m, ToSeconds(now()));
  const double reach = best ? best->distance_m : max_m;
  if (world_.grid) {
    if (auto g = world_.grid->Cast(origin, dir, reach); g && g->distance_m < reach) best = g;
  }
  return best;
}

void Simulator::GatherBeamRobots(Vec2 origin, Vec2 axis, double range_m, int ignore_robot) {
  beam_robots_.clear();
  if (robots_.empty()) return;
  // The beam's rays lie within angle a of the axis (up to rounding), so within the bounds of
  // the origin and the ends at -a, 0 and a, widened by the arc's sagitta range (1 - cos(a/2)).
  const double ca = beam_cos_, sa = beam_sin_;
  const Vec2 left{axis.x * ca - axis.y * sa, axis.y * ca + axis.x * sa};
  const Vec2 right{axis.x * ca + axis.y * sa, axis.y * ca - axis.x * sa};
  constexpr double kMargin_m = 1e-6;  // far above the rounding of the rays' directions
  const double sag = range_m * beam_sagitta_ + kMargin_m;
  Vec2 lo = origin, hi = origin;
  for (const Vec2 u : {left, axis, right}) {
    const Vec2 e = origin + u * range_m;
    lo = {std::min(lo.x, e.x), std::min(lo.y, e.y)};
    hi = {std::max(hi.x, e.x), std::max(hi.y, e.y)};
  }
  lo = lo - Vec2{sag, sag};
  hi = hi + Vec2{sag, sag};
  // A ray's own bounds (CastRay()) lie within these, so ForRobotsNear() visits a superset of
  // its robots in the same (cell, then index) order. Of those, a robot whose bounding circle
  // lies beyond range_m, or wholly outside one of the cone's edge lines (each point of the
  // beam has perp cos(a) - along sin(a) <= 0, a function that changes no faster than the point
  // moves), meets no ray: dropping it leaves the same robots met, in the same order.
  ForRobotsNear(lo, hi, ignore_robot, [&](const Robot& r) {
    const BoxTester& f = r.footprint;
    const Vec2 v = f.center() - origin;
    const double reach = range_m + f.radius() + kMargin_m;
    if (Dot(v, v) > reach * reach) return;
    const double along = Dot(v, axis), perp = std::abs(Cross(axis, v));
    if (perp * ca - along * sa > f.radius() + kMargin_m) return;
    beam_robots_.push_back(&f);
  });
}

std::optional<SurfaceHit> Simulator::CastBeamRay(Vec2 origin, Vec2 dir, double max_m) const {
  ++rays_cast_;
  std::optional<SurfaceHit> best = CastStatic(origin, dir, max_m);
  double reach = best ? best->distance_m : max_m;
  for (const BoxTester* f : beam_robots_) {
    if (!f->MayMeetRay(origin, dir, reach)) continue;
    SurfaceHit h;
    if (f->Ray(origin, dir, reach, &h.distance_m, &h.normal) && h.distance_m < reach) {
      best = h;
      reach = h.distance_m;
    }
  }
  return best;
}

}  // namespace sv
