#pragma once
// What processors A and B hand to processor C, and how C turns it into the MLP's inputs.
//
// Per tick C builds 12 values (the fusion paper, section 3):
//   0..7   the 8 filtered sonar ranges, divided by range_norm_m and clamped to [0, 1]
//          (a transducer without a fresh reading counts as 1: nothing seen);
//   8..11  the landmark: u_left, v_left, u_right, v_right, the two circles' image positions in
//          normalised camera coordinates u = (x - cx) / f (right positive), v = (y - cy) / f
//          (down positive), clamped to [-max_abs_uv, max_abs_uv]. "Not seen" is the fixed
//          code (0, +1, 0, +1): both circles on the centre column, far below the horizon,
//          where no landmark on a wall can be (its circles are above the camera).
// and stacks them at t, t-1 and t-2: 36 inputs (the network adds the bias: 37).
//
// @code
//   InputHistory h;
//   h.Push(Encode(&ranges, &landmark, {}));
//   const FusionInputs& x = h.inputs();  // x[0..11] at t, x[12..23] at t-1, x[24..35] at t-2
// @endcode

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sonarvision/core/geometry.h"
#include "sonarvision/core/time.h"

namespace sv {

inline constexpr int kRingTransducers = 8;
inline constexpr int kObservationValues = 12;
inline constexpr int kHistorySteps = 3;
inline constexpr int kFusionInputs = kObservationValues * kHistorySteps;

using Observation = std::array<double, kObservationValues>;
using FusionInputs = std::array<double, kFusionInputs>;

/// Processor B's output: the filtered range of each transducer (valid = a reading arrived and
/// is not older than B's limit), stamped with the time of the newest reading used.
struct RangeFix {
  std::array<double, kRingTransducers> range_m{};
  std::array<bool, kRingTransducers> valid{};
  TimePoint stamp{};
  /// The robot's odometry pose when the fix was made, when the robot reports one: C keeps
  /// the echoes it has driven past in this frame (the safety layer's memory).
  std::optional<Pose2> odometry_pose;
  int valid_count() const;
};

enum class LandmarkSource {
  kNone,       ///< not seen (or only one circle, which cannot say where the door is)
  kDetected,   ///< both circles detected in this frame
  kPredicted,  ///< not detected in this frame: the last detection moved by odometry
};
const char* ToString(LandmarkSource s);

/// What A's visual sonar saw in one frame (vision/floor_scan.h): the feet of things standing on
/// the floor, in the robot frame at the frame's pose, and the part of the floor the scan
/// covers (depths along the camera's axis, from the camera x_m ahead of the robot's centre).
struct FloorView {
  bool scanned = false;
  std::vector<Vec2> points_m;
  double camera_x_m = 0.0;
  double near_depth_m = 0.0, far_depth_m = 0.0;
  double half_fov_rad = 0.0;
  /// True when robot-frame point p (at the frame's pose) lies where this scan looked: inside
  /// the view, margin_rad in from its sides, between the near and far depths.
  bool Covers(Vec2 p, double margin_rad) const;
};

/// Processor A's output for one camera frame, stamped with the frame's capture time.
struct LandmarkFix {
  LandmarkSource source = LandmarkSource::kNone;
  bool single_circle = false;  ///< the detector saw exactly one circle
  /// That lone circle: its normalised image position and its depth along the optical axis
  /// from its apparent radius (-1 when there is none).
  Vec2 lone_uv;
  double lone_depth_m = -1.0;
  Vec2 left_uv, right_uv;  ///< normalised image coordinates (see the file comment)
  double depth_m = -1.0;   ///< distance to the landmark along the optical axis, if known
  double range_m = -1.0;   ///< distance from the camera to the landmark's centre
  TimePoint stamp{};
  /// The robot's odometry pose when the frame was taken, when A was given one: C moves what
  /// it places from the fix (the door guard's jambs) to its own, later, pose.
  std::optional<Pose2> odometry_pose;
  FloorView floor;  ///< the visual sonar's scan of this frame (scanned = false: none)
  bool seen() const { return source != LandmarkSource::kNone; }
  /// Each circle's depth along the optical axis (m), left then right. Both circles are as high
  /// above the camera, so their depths are in the inverse ratio of their image rows, depth_m
  /// being their mean; with a row on or below the horizon, both are depth_m.
  std::pair<double, double> CircleDepthsM() const;
};

struct EncodingConfig {
  double range_norm_m = 5.0;  ///< the sonar's maximum range
  double max_abs_uv = 2.0;
  void Validate() const;
};

/// The 12 values of one tick; null fixes (stale or missing) encode as nothing seen.
Observation Encode(const RangeFix* ranges, const LandmarkFix* landmark,
                   const EncodingConfig& config);
/// True if the landmark values of `obs` are the "not seen" code.
bool LandmarkUnseen(const Observation& obs);

/// The last three observations, newest first; before three pushes the oldest is repeated.
class InputHistory {
 public:
  void Push(const Observation& obs);
  void Clear() { count_ = 0; }
  const FusionInputs& inputs() const { return inputs_; }
  int count() const { return count_; }

 private:
  FusionInputs inputs_{};
  int count_ = 0;
};

/// Names of the 36 inputs: r0_t .. r7_t, ul_t, vl_t, ur_t, vr_t, then _t1, then _t2.
std::vector<std::string> FusionInputNames();
/// Indices of the inputs a controller variant sees: "fusion" all 36, "sonar-only" the 24
/// ranges, "vision-only" the 12 landmark values. Throws InputError for another name.
std::vector<int> InputSubset(const std::string& variant);

}  // namespace sv
