#include "sonarvision/core/geometry.h"

#include <limits>

namespace sv {

double WrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

double DistancePointSegment(Vec2 p, const Segment& s) {
  const Vec2 d = s.b - s.a;
  const double len2 = d.SquaredNorm();
  double t = len2 > 0.0 ? Dot(p - s.a, d) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (s.a + d * t - p).Norm();
}

namespace {
int Orientation(Vec2 a, Vec2 b, Vec2 c) {
  const double v = Cross(b - a, c - a);
  return (v > 0.0) - (v < 0.0);
}
bool OnSegment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}
}  // namespace

bool SegmentsIntersect(const Segment& s, const Segment& t) {
  const int o1 = Orientation(s.a, s.b, t.a), o2 = Orientation(s.a, s.b, t.b);
  const int o3 = Orientation(t.a, t.b, s.a), o4 = Orientation(t.a, t.b, s.b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && OnSegment(s.a, s.b, t.a)) return true;
  if (o2 == 0 && OnSegment(s.a, s.b, t.b)) return true;
  if (o3 == 0 && OnSegment(t.a, t.b, s.a)) return true;
  if (o4 == 0 && OnSegment(t.a, t.b, s.b)) return true;
  return false;
}

double DistanceSegmentSegment(const Segment& s, const Segment& t) {
  if (SegmentsIntersect(s, t)) return 0.0;
  return std::min({DistancePointSegment(s.a, t), DistancePointSegment(s.b, t),
                   DistancePointSegment(t.a, s), DistancePointSegment(t.b, s)});
}

double RaySegment(Vec2 o, Vec2 d, const Segment& s) {
  const Vec2 e = s.b - s.a;
  const double denom = Cross(d, e);
  if (denom == 0.0) return -1.0;  // parallel: a grazing ray sees no surface
  const Vec2 w = s.a - o;
  const double t = Cross(w, e) / denom;
  const double u = Cross(w, d) / denom;
  if (t < 0.0 || u < 0.0 || u > 1.0) return -1.0;
  return t;
}

void OrientedBox::Corners(Vec2 out[4]) const {
  out[0] = pose.Transform({half_length_m, half_width_m});
  out[1] = pose.Transform({-half_length_m, half_width_m});
  out[2] = pose.Transform({-half_length_m, -half_width_m});
  out[3] = pose.Transform({half_length_m, -half_width_m});
}

bool OrientedBox::Contains(Vec2 p) const {
  const Vec2 l = pose.InverseTransform(p);
  return std::abs(l.x) <= half_length_m && std::abs(l.y) <= half_width_m;
}

bool OrientedBox::IntersectsSegment(const Segment& s) const {
  // Liang-Barsky clip of the segment, in the box frame, against the box.
  const Vec2 a = pose.InverseTransform(s.a), b = pose.InverseTransform(s.b);
  const Vec2 d = b - a;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-d.x, d.x, -d.y, d.y};
  const double q[4] = {a.x + half_length_m, half_length_m - a.x, a.y + half_width_m,
                       half_width_m - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
    } else {
      const double r = q[i] / p[i];
      if (p[i] < 0.0) {
        t0 = std::max(t0, r);
      } else {
        t1 = std::min(t1, r);
      }
      if (t0 > t1) return false;
    }
  }
  return true;
}

bool OrientedBox::Intersects(const OrientedBox& o) const {
  // Separating axis theorem over the four face normals.
  Vec2 ca[4], cb[4];
  Corners(ca);
  o.Corners(cb);
  const Vec2 axes[4] = {UnitFromAngle(pose.heading_rad), UnitFromAngle(pose.heading_rad + kPi / 2),
                        UnitFromAngle(o.pose.heading_rad),
                        UnitFromAngle(o.pose.heading_rad + kPi / 2)};
  for (const Vec2& ax : axes) {
    double amin = std::numeric_limits<double>::infinity(), amax = -amin;
    double bmin = amin, bmax = -amin;
    for (int i = 0; i < 4; ++i) {
      const double pa = Dot(ca[i], ax), pb = Dot(cb[i], ax);
      amin = std::min(amin, pa);
      amax = std::max(amax, pa);
      bmin = std::min(bmin, pb);
      bmax = std::max(bmax, pb);
    }
    if (amax < bmin || bmax < amin) return false;
  }
  return true;
}

double OrientedBox::DistanceToSegment(const Segment& s) const {
  if (IntersectsSegment(s)) return 0.0;
  Vec2 c[4];
  Corners(c);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    best = std::min(best, DistanceSegmentSegment({c[i], c[(i + 1) % 4]}, s));
  }
  return best;
}

}  // namespace sv
