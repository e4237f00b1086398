#pragma once
// The 2D simulator: robots with their sonar rings in a World, stepped in virtual time. Every
// robot of a run has the body SimConfig::body gives (by default a Pioneer 3-AT with its front
// ring; sim/robot_body.h reads another model from an ARIA `.p` file). Deterministic: the same
// world, config and seed give the same run, bit for bit. One thread drives a Simulator (its queries
// update counters and index marks); real-time runs put the simulator behind the robot interfaces
// and mailboxes.
//
// @code
//   Simulator sim(LoadWorld("builtin:corridor"), SimConfig{}, /*seed=*/1);
//   sim.robot(0).Drive({0.3, 0.0});
//   for (int i = 0; i < 100; ++i) sim.Step();    // 1 s of virtual time at the default 10 ms
//   auto readings = sim.robot(0).TakeRanges();  // sonar fired meanwhile, oldest first
// @endcode

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "sonarvision/core/rng.h"
#include "sonarvision/core/time.h"
#include "sonarvision/robot/robot.h"
#include "sonarvision/sim/kinematics.h"
#include "sonarvision/sim/point_grid.h"
#include "sonarvision/sim/robot_body.h"
#include "sonarvision/sim/segment_grid.h"
#include "sonarvision/sim/sonar_model.h"
#include "sonarvision/sim/world.h"

namespace sv {

struct OdometryNoise {
  double forward_frac_sigma = 0.0;  ///< multiplicative noise on the forward speed
  double turn_frac_sigma = 0.0;     ///< multiplicative noise on the turn rate
  double turn_bias_radps = 0.0;     ///< constant gyro-like drift
};

struct SimConfig {
  Duration step = std::chrono::milliseconds(10);
  SonarModelConfig sonar;
  DriveLimits limits;
  OdometryNoise odometry;
  RobotBody body;                   ///< every robot's footprint and sonar ring
  bool track_clearance = true;      ///< compute each robot's minimum clearance every step
  double clearance_radius_m = 2.0;  ///< clearances beyond this read as this
  void Validate() const;
};

/// Ground truth of one simulated robot.
struct RobotTruth {
  std::string name;
  Pose2 pose;
  DriveState drive;
  bool stalled = false;
  bool in_contact = false;
  int collisions = 0;
  double distance_m = 0.0;
  double min_clearance_m = 0.0;
};

class Simulator {
 public:
  Simulator(World world, SimConfig config, std::uint64_t seed);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Adds a robot; throws InputError if its start overlaps anything.
  int AddRobot(const RobotSpec& spec);
  int robot_count() const { return static_cast<int>(robots_.size()); }
  RobotInterface& robot(int i);
  const RobotTruth& truth(int i) const;
  /// The last firing of transducer k of robot i, with ground truth (for pictures and tests).
  const std::optional<SonarMeasurement>& last_sonar(int i, int k) const;

  /// Moves robot i to `pose`, odometry unchanged (MobileSim's SIM_SET_POSE). Returns false,
  /// moving nothing, when the pose overlaps a wall, box, map or robot.
  bool Teleport(int i, const Pose2& pose);
  /// Robot i back at its start pose, standing, with its odometry at the origin (SIM_RESET).
  void ResetRobot(int i);

  /// Advances virtual time by one step: motion with collisions, then the sonars due.
  void Step();
  TimePoint now() const { return clock_.Now(); }
  const Clock& clock() const { return clock_; }
  const World& world() const { return world_; }
  const SimConfig& config() const { return config_; }
  const std::vector<TransducerPose>& transducers() const { return transducers_; }

  /// Nearest surface along a ray (walls, present boxes, map, robots other than ignore_robot).
  std::optional<SurfaceHit> CastRay(Vec2 origin, Vec2 dir, double max_m, int ignore_robot) const;
  bool Collides(const OrientedBox& box, int ignore_robot) const;
  /// Distance to the nearest obstacle, searched up to radius_m (returns radius_m if none).
  double Clearance(const OrientedBox& box, int ignore_robot, double radius_m) const;
  /// The body's rectangle of a robot whose centre of rotation is at `pose`.
  OrientedBox Footprint(const Pose2& pose) const;

  std::uint64_t rays_cast() const { return rays_cast_; }
  std::uint64_t robot_steps() const { return robot_steps_; }
  std::size_t MemoryBytes() const;

 private:
  class Robot;
  void RebuildRobotIndex();
  template <typename F>
  void ForRobotsNear(Vec2 lo, Vec2 hi, int ignore, F&& f) const;
  void MoveRobot(Robot& r, double dt);
  struct Sweep;
  /// Moves r's footprint along one step of dt at (v, w), in sub-steps, stopping at the first
  /// contact (bisected); `bound` gets the static distance bound at the last pose checked.
  Sweep SweepFootprint(Robot& r, double v, double w, double dt, double sweep, bool check_static,
                       double* bound) const;
  bool CollidesStatic(const BoxTester& box) const;
  bool CollidesRobots(const BoxTester& box, int ignore_robot) const;
  /// CollidesStatic(), also giving a lower bound on the distance from the box to walls,
  /// present boxes and the map when there is no collision.
  bool CollidesStaticWithBound(const BoxTester& box, double* bound_m) const;
  /// The first time after `after_s` at which a box appears (+inf if none).
  double NextAppearance(double after_s) const;
  /// Voids every robot's static distance bound (and the pose of its last clearance search).
  void ForgetStaticBounds();
  void FireSonars(Robot& r);
  /// Clearance() of walls, present boxes and the map alone (`outside_map`: the box overlaps no
  /// map cell, OccupancyGrid::ClearanceOutside()).
  double StaticClearance(const OrientedBox& box, const BoxTester& tester, double radius,
                         bool outside_map) const;
  /// `best` lowered to the distance to any other robot nearer than it.
  double RobotClearance(const OrientedBox& box, const BoxTester& tester, int ignore_robot,
                        double best) const;
  /// True when the bounding circle of another robot whose footprint changed after
  /// `changed_after` (every robot: 0) is nearer to r than m (RobotClearance() may then return
  /// less than m).
  bool RobotNearerThan(const Robot& r, double m, std::uint64_t changed_after) const;
  /// Marks r's footprint as changed (a new value of footprint_changes_).
  void FootprintChanged(Robot& r);
  /// Lowers r's minimum clearance to its clearance now, when that is less.
  void UpdateClearance(Robot& r);
  /// Brings active_edges_ up to date with the boxes that have appeared by `now_s`.
  void UpdateActiveEdges(double now_s);
  /// A lower bound, now, on the gap between r's bounding circle and every other robot's: the
  /// last search's value less twice the longest travel of any robot since (its sweep bound).
  double RobotGapBound(const Robot& r) const;
  /// Searches r's gap to the other robots again (up to kRobotGapReach_m) when its bound is
  /// about to fall to nothing.
  void RefreshRobotGap(Robot& r);
  /// Voids every robot's gap bound (a robot was placed or moved outside a step).
  void ForgetRobotGaps();
  /// Ends a move phase: its longest sweep joins the summed travel (rebased when that grows).
  void EndMovePhase();

  World world_;
  SimConfig config_;
  std::uint64_t seed_;
  SimulatedClock clock_;
  SonarModel sonar_;
  std::vector<TransducerPose> transducers_;
  std::unique_ptr<SegmentGrid> walls_;
  std::vector<std::unique_ptr<Robot>> robots_;
  // Robot index: a uniform grid rebuilt every step (CSR).
  double robot_cell_m_ = 2.0;
  double robot_pad_m_ = 0.5;  // how far a footprint reaches from its robot's indexed pose
  Vec2 robot_lo_, robot_hi_;
  int robot_nx_ = 1, robot_ny_ = 1;
  std::vector<std::uint32_t> robot_cell_start_, robot_cell_items_;
  double next_appear_s_ = 0.0;
  // Wall ends and corners (the sonar's point reflectors), with the time each appears.
  struct EdgePoint {
    Vec2 p;
    double appear_s;
  };
  std::vector<EdgePoint> edges_;
  PointGrid active_edges_;            // those present now, indexed for the sonar's edge range
  std::vector<Vec2> edges_in_reach_;  // one firing's share of them
  double next_edge_appear_s_ = -std::numeric_limits<double>::infinity();
  std::uint64_t footprint_changes_ = 0;  // how many times any robot's footprint changed
  // The robots' gap bounds: the summed longest sweep of every finished move phase, the longest
  // sweep of the one under way, and how many phases have begun.
  double travel_done_m_ = 0.0;
  double phase_sweep_m_ = 0.0;
  double last_phase_sweep_m_ = 0.0;
  std::uint64_t move_phases_ = 0;
  mutable std::uint64_t rays_cast_ = 0;
  std::uint64_t robot_steps_ = 0;

  /// What a ray meets of the walls, boxes and map (CastRay() without the robots).
  std::optional<SurfaceHit> CastStatic(Vec2 origin, Vec2 dir, double max_m) const;
  /// Sets beam_robots_ to the robots whose bounding circle may meet one firing's beam: the rays
  /// from `origin` within half the cone of `axis`, at most `range_m` long, in ForRobotsNear()'s
  /// order.
  void GatherBeamRobots(Vec2 origin, Vec2 axis, double range_m, int ignore_robot);
  /// CastRay() for a ray of the beam gathered last: the robots from beam_robots_.
  std::optional<SurfaceHit> CastBeamRay(Vec2 origin, Vec2 dir, double max_m) const;
  std::vector<const BoxTester*> beam_robots_;
  // cos and sin of half the cone and the beam's sagitta per metre (set by the constructor).
  double beam_cos_ = 0.0, beam_sin_ = 0.0, beam_sagitta_ = 0.0;
};

}  // namespace sv
