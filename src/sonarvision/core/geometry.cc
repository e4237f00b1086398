#include "sonarvision/core/geometry.h"

#include <limits>

namespace sv {

double WrapAngle(double a) {
  // fmod(x, 2 pi) is x itself when |x| < 2 pi (fmod is exact): the call is skipped there.
  const double x = a + kPi;
  a = std::abs(x) < 2.0 * kPi ? x : std::fmod(x, 2.0 * kPi);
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
  return BoxTester(*this).IntersectsSegment(s);
}

BoxTester::BoxTester(const OrientedBox& box)
    : BoxTester(box.pose.position(), std::cos(box.pose.heading_rad), std::sin(box.pose.heading_rad),
                box.half_length_m, box.half_width_m) {}

BoxTester::BoxTester(Vec2 center, double c, double s, double hl, double hw)
    : center_(center), c_(c), s_(s), hl_(hl), hw_(hw) {
  ex_ = hl_ * std::abs(c_) + hw_ * std::abs(s_);
  ey_ = hl_ * std::abs(s_) + hw_ * std::abs(c_);
  radius_ = std::sqrt(hl_ * hl_ + hw_ * hw_);
  const Vec2 u{c_, s_}, v{-s_, c_};
  corners_[0] = center_ + u * hl_ + v * hw_;
  corners_[1] = center_ - u * hl_ + v * hw_;
  corners_[2] = center_ - u * hl_ - v * hw_;
  corners_[3] = center_ + u * hl_ - v * hw_;
}

bool BoxTester::Intersects(const BoxTester& o) const {
  const Vec2 d = o.center_ - center_;
  const double rr = radius_ + o.radius_;
  if (d.SquaredNorm() > rr * rr) return false;
  // Separating axes: the two boxes' own axes.
  const Vec2 axes[4] = {{c_, s_}, {-s_, c_}, {o.c_, o.s_}, {-o.s_, o.c_}};
  for (const Vec2& ax : axes) {
    double amin = Dot(corners_[0], ax), amax = amin, bmin = Dot(o.corners_[0], ax), bmax = bmin;
    for (int i = 1; i < 4; ++i) {
      const double pa = Dot(corners_[i], ax), pb = Dot(o.corners_[i], ax);
      amin = std::min(amin, pa);
      amax = std::max(amax, pa);
      bmin = std::min(bmin, pb);
      bmax = std::max(bmax, pb);
    }
    if (amax < bmin || bmax < amin) return false;
  }
  return true;
}

bool BoxTester::Ray(Vec2 origin, Vec2 dir, double max_m, double* distance_m, Vec2* normal) const {
  // Quick reject: the ray's line passes farther from the centre than the bounding radius.
  if (!MayMeetRay(origin, dir, max_m)) return false;
  const Vec2 o = ToLocal(origin);
  const Vec2 d{c_ * dir.x + s_ * dir.y, -s_ * dir.x + c_ * dir.y};
  double t0 = 0.0, t1 = max_m;
  int axis0 = -1;
  double sign0 = 0.0;
  const double oo[2] = {o.x, o.y}, dd[2] = {d.x, d.y}, h[2] = {hl_, hw_};
  for (int a = 0; a < 2; ++a) {
    if (dd[a] == 0.0) {
      if (std::abs(oo[a]) > h[a]) return false;
      continue;
    }
    double ta = (-h[a] - oo[a]) / dd[a], tb = (h[a] - oo[a]) / dd[a];
    double sg = -1.0;  // entering through the -h face
    if (ta > tb) {
      std::swap(ta, tb);
      sg = 1.0;
    }
    if (ta > t0) {
      t0 = ta;
      axis0 = a;
      sign0 = sg;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (axis0 < 0) return false;  // origin inside
  *distance_m = t0;
  const Vec2 ln = axis0 == 0 ? Vec2{sign0, 0.0} : Vec2{0.0, sign0};
  *normal = {c_ * ln.x - s_ * ln.y, s_ * ln.x + c_ * ln.y};
  return true;
}

bool BoxTester::IntersectsSegment(const Segment& s) const {
  // Cheap reject: the segment's bounds miss the box's axis-aligned bounds.
  if (std::max(s.a.x, s.b.x) < center_.x - ex_ || std::min(s.a.x, s.b.x) > center_.x + ex_ ||
      std::max(s.a.y, s.b.y) < center_.y - ey_ || std::min(s.a.y, s.b.y) > center_.y + ey_) {
    return false;
  }
  // Liang-Barsky clip of the segment, in the box frame, against the box.
  const Vec2 a = ToLocal(s.a), b = ToLocal(s.b);
  const Vec2 d = b - a;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-d.x, d.x, -d.y, d.y};
  const double q[4] = {a.x + hl_, hl_ - a.x, a.y + hw_, hw_ - a.y};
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

bool BoxTester::IntersectsAxisSquare(Vec2 center, double half) const {
  // Separating axes: the world axes, then the box's own axes.
  const Vec2 d = center - center_;
  if (std::abs(d.x) > ex_ + half || std::abs(d.y) > ey_ + half) return false;
  const double r = half * (std::abs(c_) + std::abs(s_));
  if (std::abs(c_ * d.x + s_ * d.y) > hl_ + r) return false;
  if (std::abs(-s_ * d.x + c_ * d.y) > hw_ + r) return false;
  return true;
}

double BoxTester::DistanceToSegment(const Segment& s) const {
  if (IntersectsSegment(s)) return 0.0;
  // In the box frame: the segment against the four edges.
  const Segment l{ToLocal(s.a), ToLocal(s.b)};
  const Vec2 c[4] = {{hl_, hw_}, {-hl_, hw_}, {-hl_, -hw_}, {hl_, -hw_}};
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i)
    best = std::min(best, DistanceSegmentSegment({c[i], c[(i + 1) % 4]}, l));
  return best;
}

bool OrientedBox::Intersects(const OrientedBox& o) const {
  return BoxTester(*this).Intersects(BoxTester(o));
}

double OrientedBox::DistanceToSegment(const Segment& s) const {
  return BoxTester(*this).DistanceToSegment(s);
}

}  // namespace sv
