#pragma once
// Small 2D value types: vectors, poses and segments in metres and radians.

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sv {

inline constexpr double kPi = std::numbers::pi;

/// A 2D vector or point, in metres unless a name says otherwise.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr bool operator==(const Vec2&) const = default;
  double Norm() const { return std::sqrt(x * x + y * y); }
  constexpr double SquaredNorm() const { return x * x + y * y; }
};

constexpr double Dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
constexpr double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline Vec2 Rotate(Vec2 v, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}
inline Vec2 UnitFromAngle(double angle_rad) { return {std::cos(angle_rad), std::sin(angle_rad)}; }

/// Wraps an angle into (-pi, pi].
double WrapAngle(double angle_rad);

/// An angle with explicit units at construction and read-out.
class Angle {
 public:
  constexpr Angle() = default;
  static constexpr Angle Radians(double r) { return Angle(r); }
  static constexpr Angle Degrees(double d) { return Angle(d * kPi / 180.0); }
  constexpr double radians() const { return rad_; }
  constexpr double degrees() const { return rad_ * 180.0 / kPi; }
  constexpr bool operator==(const Angle&) const = default;

 private:
  constexpr explicit Angle(double r) : rad_(r) {}
  double rad_ = 0.0;
};

/// A planar pose: position in metres, heading in radians (counter-clockwise from +x).
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;

  Vec2 position() const { return {x_m, y_m}; }
  /// Maps a point from this pose's frame into the parent frame.
  Vec2 Transform(Vec2 local) const { return position() + Rotate(local, heading_rad); }
  /// Maps a parent-frame point into this pose's frame.
  Vec2 InverseTransform(Vec2 world) const { return Rotate(world - position(), -heading_rad); }
  bool operator==(const Pose2&) const = default;
};

/// A line segment between two points.
struct Segment {
  Vec2 a;
  Vec2 b;
  double Length() const { return (b - a).Norm(); }
};

/// Distance from point p to segment s.
double DistancePointSegment(Vec2 p, const Segment& s);
/// True when the closed segments intersect (touching counts).
bool SegmentsIntersect(const Segment& s, const Segment& t);
/// Shortest distance between two segments (0 when they intersect).
double DistanceSegmentSegment(const Segment& s, const Segment& t);

/// Ray/segment intersection: returns the ray parameter t >= 0 (distance when dir is unit) or a
/// negative value when the ray misses.
double RaySegment(Vec2 origin, Vec2 dir, const Segment& s);

/// An oriented rectangle: a pose (centre and heading) and half extents along its own axes.
struct OrientedBox {
  Pose2 pose;
  double half_length_m = 0.0;  // along the heading
  double half_width_m = 0.0;   // across the heading

  void Corners(Vec2 out[4]) const;
  bool Contains(Vec2 p) const;
  bool IntersectsSegment(const Segment& s) const;
  bool Intersects(const OrientedBox& other) const;
  /// Shortest distance to a segment (0 when touching or overlapping).
  double DistanceToSegment(const Segment& s) const;
  double BoundingRadius() const { return std::hypot(half_length_m, half_width_m); }
};

/// An OrientedBox with its rotation precomputed, for many tests against the same box.
class BoxTester {
 public:
  explicit BoxTester(const OrientedBox& box);
  /// The same box from its centre and the cosine and sine of its heading (no trigonometry).
  BoxTester(Vec2 center, double cos_heading, double sin_heading, double half_length_m,
            double half_width_m);
  Vec2 ToLocal(Vec2 p) const {
    const Vec2 d = p - center_;
    return {c_ * d.x + s_ * d.y, -s_ * d.x + c_ * d.y};
  }
  bool IntersectsSegment(const Segment& seg) const;
  /// Overlap with the axis-aligned square of half side `half` centred at `center`.
  bool IntersectsAxisSquare(Vec2 center, double half) const;
  double DistanceToSegment(const Segment& seg) const;
  bool Intersects(const BoxTester& other) const;
  /// False when the ray (unit dir) provably misses the bounding circle within max_m: Ray()'s
  /// first test, inline for callers that reject many boxes.
  bool MayMeetRay(Vec2 origin, Vec2 dir, double max_m) const {
    const Vec2 w = center_ - origin;
    const double along = Dot(w, dir);
    if (along + radius_ < 0.0 || along - radius_ > max_m) return false;
    const double perp = Cross(dir, w);
    return !(perp * perp > radius_ * radius_);
  }
  /// Ray (unit dir) entry distance and face normal; false on a miss, beyond max_m, or when the
  /// origin is inside.
  bool Ray(Vec2 origin, Vec2 dir, double max_m, double* distance_m, Vec2* normal) const;
  Vec2 center() const { return center_; }
  double cos_heading() const { return c_; }
  double sin_heading() const { return s_; }
  double radius() const { return radius_; }
  const Vec2* corners() const { return corners_; }

 private:
  Vec2 center_;
  double c_, s_, hl_, hw_;
  double ex_, ey_;  // half extents of the box's axis-aligned bounds
  double radius_;
  Vec2 corners_[4];
};

}  // namespace sv
