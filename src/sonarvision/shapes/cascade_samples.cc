#include "sonarvision/shapes/cascade_samples.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "sonarvision/core/error.h"
#include "sonarvision/core/rng.h"
#include "sonarvision/recognition/scenarios.h"
#include "sonarvision/sim/camera.h"
#include "sonarvision/sim/nxt_sim.h"
#include "sonarvision/sim/world_io.h"
#include "sonarvision/vision/cascade.h"

namespace sv {

void CascadeSampleConfig::Validate() const {
  if (per_class < 1 || negatives < 1) throw InputError("cascade samples: counts must be >= 1");
  if (width < 4 || height < 4) throw InputError("cascade samples: window too small");
  if (!(min_distance_m > 0 && max_distance_m > min_distance_m))
    throw InputError("cascade samples: need 0 < min_distance_m < max_distance_m");
}

namespace {

// The projected bounding box of a world box's solid, or an empty rect when it is not wholly
// in front of the camera.
cv::Rect ProjectedBox(const CameraRenderer& cam, const Pose2& robot, const Box& b) {
  Vec2 corners[4];
  b.Footprint().Corners(corners);
  std::vector<Vec3> pts;
  for (const Vec2& c : corners) {
    pts.push_back({c.x, c.y, 0.0});
    if (b.shape == BoxShape::kBox) pts.push_back({c.x, c.y, b.height_m});
  }
  if (b.shape == BoxShape::kPyramid) pts.push_back({b.pose.x_m, b.pose.y_m, b.height_m});
  if (b.shape == BoxShape::kPrism) {
    const Vec2 ax = UnitFromAngle(b.pose.heading_rad) * (b.length_m / 2);
    pts.push_back({b.pose.x_m + ax.x, b.pose.y_m + ax.y, b.height_m});
    pts.push_back({b.pose.x_m - ax.x, b.pose.y_m - ax.y, b.height_m});
  }
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const Vec3& p : pts) {
    const auto q = cam.Project(robot, p);
    if (!q) return {};
    x0 = std::min(x0, q->x);
    y0 = std::min(y0, q->y);
    x1 = std::max(x1, q->x);
    y1 = std::max(y1, q->y);
  }
  return cv::Rect(cv::Point(int(std::floor(x0)), int(std::floor(y0))),
                  cv::Point(int(std::ceil(x1)), int(std::ceil(y1))));
}

}  // namespace

LabelledView RenderLabelledView(std::uint64_t arena_seed, bool with_objects,
                                const CascadeSampleConfig& c, std::uint64_t view_seed) {
  ShapeArena arena = MakeShapeArena(arena_seed);
  Rng rng(view_seed);
  const World full = ParseWorldYaml(ShapeArenaYaml(arena), "arena.yaml", ".");
  // Aim at an object from a random distance and bearing, a little off-centre.
  const ShapeObject& target = arena.objects[rng.UniformInt(arena.objects.size())];
  Pose2 pose;
  const NxtSimConfig nc;
  bool placed = false;
  for (int tries = 0; tries < 200 && !placed; ++tries) {
    const double d = rng.Uniform(c.min_distance_m, c.max_distance_m);
    const double a = rng.Uniform(-kPi, kPi);
    const Vec2 cam = target.pose.position() + UnitFromAngle(a) * d;
    const double heading = a + kPi + rng.Uniform(-0.3, 0.3);
    pose = {cam.x - std::cos(heading) * nc.camera.forward_m,
            cam.y - std::sin(heading) * nc.camera.forward_m, heading};
    if (pose.x_m < 0.15 || pose.y_m < 0.15 || pose.x_m > arena.size_m - 0.15 ||
        pose.y_m > arena.size_m - 0.15)
      continue;
    placed = true;
    for (const ShapeObject& o : arena.objects) {
      if ((o.pose.position() - pose.position()).Norm() < 0.25) placed = false;
    }
  }
  if (!with_objects) arena.objects.clear();
  const World world =
      with_objects ? full : ParseWorldYaml(ShapeArenaYaml(arena), "arena.yaml", ".");
  NxtSimConfig sc;
  sc.image.illumination *= arena.illumination;
  const CameraRenderer cam(world, sc.camera);
  LabelledView v;
  ImageBgr img;
  cam.Render(pose, 0.0, {}, &img);
  cam.ApplyEffects(sc.image, rng, &img);
  v.bgr = ToMat(img);
  const cv::Rect frame(0, 0, v.bgr.cols, v.bgr.rows);
  for (std::size_t k = 0; k < world.boxes.size(); ++k) {
    const cv::Rect r = ProjectedBox(cam, pose, world.boxes[k]);
    if (r.area() < 64 || (r & frame) != r) continue;  // not wholly in view
    // Not hidden behind another object: along the ray to its centre, its footprint comes
    // first.
    const Pose2 cp = cam.CameraPose(pose);
    const Vec2 to = world.boxes[k].pose.position() - cp.position();
    const Vec2 dir = to * (1.0 / to.Norm());
    double dk = 0, dj = 0;
    Vec2 n;
    if (!BoxTester(world.boxes[k].Footprint()).Ray(cp.position(), dir, 20.0, &dk, &n)) continue;
    bool hidden = false;
    for (std::size_t j = 0; j < world.boxes.size() && !hidden; ++j) {
      hidden = j != k && BoxTester(world.boxes[j].Footprint()).Ray(cp.position(), dir, dk, &dj, &n);
    }
    if (hidden) continue;
    v.boxes.push_back(r);
    v.classes.push_back(arena.objects[k].shape);
  }
  return v;
}

CascadeSamples MakeCascadeSamples(const CascadeSampleConfig& c,
                                  const std::function<void(int, int)>& progress) {
  c.Validate();
  CascadeSamples s;
  int per[2] = {0, 0};
  const int total = 2 * c.per_class + c.negatives;
  std::uint64_t k = 0;
  const double aspect = double(c.width) / c.height;
  while (per[0] < c.per_class || per[1] < c.per_class) {
    if (k > 100000) throw InputError("cascade samples: too few views of the objects");
    const LabelledView v = RenderLabelledView(c.seed * 1000003 + k / 4, true, c, c.seed * 7919 + k);
    ++k;
    for (std::size_t i = 0; i < v.boxes.size(); ++i) {
      const int cls = v.classes[i] == ShapeClass::kTriangle ? 0 : 1;
      if (per[cls] >= c.per_class) continue;
      // The box grown by 10% and to the window's aspect, about its centre.
      cv::Rect2d r = v.boxes[i];
      double w = r.width * 1.2, h = r.height * 1.2;
      if (w / h < aspect)
        w = h * aspect;
      else
        h = w / aspect;
      const cv::Rect crop(int(std::lround(r.x + r.width / 2 - w / 2)),
                          int(std::lround(r.y + r.height / 2 - h / 2)), int(std::lround(w)),
                          int(std::lround(h)));
      if ((crop & cv::Rect(0, 0, v.bgr.cols, v.bgr.rows)) != crop) continue;
      cv::Mat p = PrepareSample(v.bgr, crop, c.width, c.height), m;
      cv::flip(p, m, 1);
      s.positives.push_back(p);
      s.positives.push_back(m);
      s.positive_classes.push_back(v.classes[i]);
      s.positive_classes.push_back(v.classes[i]);
      ++per[cls];
    }
    if (progress) progress(per[0] + per[1], total);
  }
  for (int i = 0; i < c.negatives; ++i) {
    const LabelledView v = RenderLabelledView(c.seed * 1000003 + 500000 + std::uint64_t(i), false,
                                              c, c.seed * 104729 + std::uint64_t(i));
    cv::Mat g, e;
    cv::cvtColor(v.bgr, g, cv::COLOR_BGR2GRAY);
    cv::equalizeHist(g, e);
    s.negatives.push_back(e);
    if (progress) progress(2 * c.per_class + i + 1, total);
  }
  return s;
}

std::vector<LabelledView> RenderLabelledViews(int count, std::uint64_t seed,
                                              const CascadeSampleConfig& c) {
  std::vector<LabelledView> out;
  for (int i = 0; i < count; ++i) {
    out.push_back(
        RenderLabelledView(seed + std::uint64_t(i), true, c, seed * 31 + std::uint64_t(i)));
  }
  return out;
}

}  // namespace sv
