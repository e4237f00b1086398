#include "sonarvision/vision/landmark_detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"

namespace sv {

const char* ToString(LandmarkFound f) {
  switch (f) {
    case LandmarkFound::kPair:
      return "pair";
    case LandmarkFound::kSingle:
      return "single";
    case LandmarkFound::kNone:
      return "none";
  }
  return "none";
}

void LandmarkDetectorConfig::Validate() const {
  auto bad = [](const std::string& f, const std::string& rule) {
    throw InputError("landmark detector: " + f + ": " + rule);
  };
  if (h_min < 0 || h_max > 180 || h_min > h_max)
    bad("h_min/h_max", "need 0 <= h_min <= h_max <= 180");
  if (s_min < 0 || s_min > 255) bad("s_min", "must be in [0, 255]");
  if (v_min < 0 || v_max > 255 || v_min > v_max)
    bad("v_min/v_max", "need 0 <= v_min <= v_max <= 255");
  if (!(band_above_px >= 0 && band_below_px >= 0)) bad("band", "must be >= 0");
  if (!(min_shape_ratio >= 0 && min_shape_ratio <= 1)) bad("min_shape_ratio", "must be in [0, 1]");
  if (min_pixels < 1 || max_pixels < min_pixels)
    bad("pixels", "need 1 <= min_pixels <= max_pixels");
  if (!(min_fill >= 0 && max_fill <= 1.0001 && min_fill <= max_fill))
    bad("fill", "need 0 <= min <= max <= 1");
  if (!(max_radius_ratio >= 1)) bad("max_radius_ratio", "must be >= 1");
  if (!(min_spacing_over_radius <= max_spacing_over_radius)) bad("spacing", "min must be <= max");
}

namespace {

// The colour table, built with cvtColor itself so that it is exact by construction (2 MiB,
// about 60 ms). Tables are a pure function of the thresholds, so detectors with the same
// thresholds share one (a memo; every run of an evaluation builds a detector).
std::shared_ptr<const std::vector<std::uint64_t>> ColourTable(const LandmarkDetectorConfig& c) {
  using Key = std::array<int, 5>;
  static std::mutex mu;
  static std::map<Key, std::weak_ptr<const std::vector<std::uint64_t>>> memo;  // guarded by mu
  const Key key{c.h_min, c.h_max, c.s_min, c.v_min, c.v_max};
  std::lock_guard<std::mutex> lock(mu);
  if (auto hit = memo[key].lock()) return hit;
  auto lut = std::make_shared<std::vector<std::uint64_t>>((std::size_t{1} << 24) / 64, 0);
  cv::Mat bgr(256, 256, CV_8UC3), hsv, mask;
  const cv::Scalar lo(c.h_min, c.s_min, c.v_min);
  const cv::Scalar hi(c.h_max, 255, c.v_max);
  for (int r = 0; r < 256; ++r) {
    for (int g = 0; g < 256; ++g) {
      auto* row = bgr.ptr<cv::Vec3b>(g);
      for (int b = 0; b < 256; ++b) row[b] = cv::Vec3b(uchar(b), uchar(g), uchar(r));
    }
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, lo, hi, mask);
    for (int g = 0; g < 256; ++g) {
      const uchar* m = mask.ptr<uchar>(g);
      for (int b = 0; b < 256; ++b) {
        if (m[b]) {
          const std::size_t k = std::size_t(b) | (std::size_t(g) << 8) | (std::size_t(r) << 16);
          (*lut)[k >> 6] |= std::uint64_t{1} << (k & 63);
        }
      }
    }
  }
  memo[key] = lut;
  return lut;
}

}  // namespace

LandmarkDetector::LandmarkDetector(LandmarkDetectorConfig config) : config_(config) {
  config_.Validate();
  lut_ = ColourTable(config_);
}

LandmarkDetector::~LandmarkDetector() = default;
LandmarkDetector::LandmarkDetector(LandmarkDetector&&) noexcept = default;
LandmarkDetector& LandmarkDetector::operator=(LandmarkDetector&&) noexcept = default;

void LandmarkDetector::Band(int rows, int* top, int* bottom) const {
  const double scale = rows / 240.0;
  const double vp = config_.vanishing_row >= 0 ? config_.vanishing_row : rows / 2.0;
  *top = std::clamp(static_cast<int>(std::floor(vp - config_.band_above_px * scale)), 0, rows - 1);
  *bottom =
      std::clamp(static_cast<int>(std::ceil(vp + config_.band_below_px * scale)), 0, rows - 1);
}

namespace {
void CheckImage(const cv::Mat& bgr) {
  if (bgr.empty()) throw InputError("landmark detector: empty image");
  if (bgr.type() != CV_8UC3) throw InputError("landmark detector: expected an 8-bit BGR image");
}
}  // namespace

namespace {

// The components that pass every per-circle rule, as circles, left to right.
std::vector<DetectedCircle> AcceptedCircles(const std::vector<ComponentStats>& comps,
                                            const LandmarkDetectorConfig& c,
                                            const LandmarkDetection& d, int rows, int cols) {
  const double area_scale = (rows / 240.0) * (rows / 240.0);
  const double min_px = c.min_pixels * area_scale, max_px = c.max_pixels * area_scale;
  std::vector<DetectedCircle> ok;
  for (const ComponentStats& s : comps) {
    // Strictly inside the band: a component touching its edge rows may extend beyond them.
    if (s.top <= d.band_top || s.top + s.height - 1 >= d.band_bottom) continue;
    // Likewise clear of the frame's side columns: a circle cut by the frame's edge is not one
    // (its centroid and size are cut inward: it reads too near the image centre, and the
    // pair's spacing too small).
    if (s.left <= 0 || s.left + s.width >= cols) continue;
    if (s.pixels < min_px || s.pixels > max_px) continue;
    const double lx = s.width, ly = s.height;
    const double ratio = lx >= ly ? ly / lx : lx / ly;  // eq. (1)
    if (!(ratio > c.min_shape_ratio)) continue;
    const double fill = s.pixels / (lx * ly);
    if (fill < c.min_fill || fill > c.max_fill) continue;
    DetectedCircle dc;
    dc.center_px = {s.cx + 0.5, s.cy + 0.5};
    dc.radius_px = (lx + ly) / 4.0;
    dc.pixels = s.pixels;
    dc.shape_ratio = ratio;
    dc.fill = fill;
    ok.push_back(dc);
  }
  std::sort(ok.begin(), ok.end(), [](const DetectedCircle& a, const DetectedCircle& b) {
    return a.center_px.x != b.center_px.x ? a.center_px.x < b.center_px.x
                                          : a.center_px.y < b.center_px.y;
  });
  return ok;
}

// The best pair of circles: similar radii, level, spaced as the landmark's circles are. False
// when no pair qualifies.
bool BestPair(const std::vector<DetectedCircle>& ok, const LandmarkDetectorConfig& c, int* bi,
              int* bj) {
  double best = 1e300;
  *bi = *bj = -1;
  for (std::size_t i = 0; i < ok.size(); ++i) {
    for (std::size_t j = i + 1; j < ok.size(); ++j) {
      const DetectedCircle &a = ok[i], &b = ok[j];
      const double r = (a.radius_px + b.radius_px) / 2;
      const double rr = std::max(a.radius_px, b.radius_px) / std::min(a.radius_px, b.radius_px);
      const double dy = std::abs(a.center_px.y - b.center_px.y);
      const double sp = (b.center_px - a.center_px).Norm() / r;
      if (rr > c.max_radius_ratio || dy > c.max_dy_over_radius * r ||
          sp < c.min_spacing_over_radius || sp > c.max_spacing_over_radius) {
        continue;
      }
      const double score = (rr - 1.0) + dy / r;
      if (score < best) {
        best = score;
        *bi = static_cast<int>(i);
        *bj = static_cast<int>(j);
      }
    }
  }
  return *bi >= 0;
}

}  // namespace

LandmarkDetection LandmarkDetector::ApplyRules(const std::vector<ComponentStats>& comps, int rows,
                                               int cols) const {
  LandmarkDetection d;
  Band(rows, &d.band_top, &d.band_bottom);
  const std::vector<DetectedCircle> ok = AcceptedCircles(comps, config_, d, rows, cols);
  d.candidates = static_cast<int>(ok.size());
  int bi = -1, bj = -1;
  if (BestPair(ok, config_, &bi, &bj)) {
    d.found = LandmarkFound::kPair;
    d.circles = {ok[static_cast<std::size_t>(bi)], ok[static_cast<std::size_t>(bj)]};
  } else if (!ok.empty()) {
    d.found = LandmarkFound::kSingle;
    d.circles = {*std::max_element(
        ok.begin(), ok.end(), [](const auto& a, const auto& b) { return a.pixels < b.pixels; })};
  }
  return d;
}

LandmarkDetection LandmarkDetector::DetectReference(const cv::Mat& bgr) const {
  CheckImage(bgr);
  cv::Mat hsv, mask, labels, stats, centroids;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(config_.h_min, config_.s_min, config_.v_min),
              cv::Scalar(config_.h_max, 255, config_.v_max), mask);
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<ComponentStats> comps;
  for (int i = 1; i < n; ++i) {
    ComponentStats s;
    s.left = stats.at<int>(i, cv::CC_STAT_LEFT);
    s.top = stats.at<int>(i, cv::CC_STAT_TOP);
    s.width = stats.at<int>(i, cv::CC_STAT_WIDTH);
    s.height = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    s.pixels = stats.at<int>(i, cv::CC_STAT_AREA);
    s.cx = centroids.at<double>(i, 0);
    s.cy = centroids.at<double>(i, 1);
    comps.push_back(s);
  }
  return ApplyRules(comps, bgr.rows, bgr.cols);
}

namespace {

// Runs of in-range pixels, row by row, joined 8-connected by union-find.
class RunLabeller {
 public:
  struct Run {
    int row, x0, x1, parent;
  };

  explicit RunLabeller(const std::uint64_t* lut) : lut_(lut) { runs_.reserve(256); }

  // The root run of run i's component (halving the path on the way).
  int Find(int i) {
    while (runs_[static_cast<std::size_t>(i)].parent != i) {
      auto& p = runs_[static_cast<std::size_t>(i)].parent;
      p = runs_[static_cast<std::size_t>(p)].parent;
      i = p;
    }
    return i;
  }

  // Adds the runs of row y (W BGR pixels at p), each joined with the previous row's runs it
  // touches, diagonally included.
  void AddRow(const uchar* p, int W, int y) {
    const int row_begin = static_cast<int>(runs_.size());
    int x = 0;
    while (x < W) {
      if (!In(p, x)) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < W && In(p, x)) ++x;
      const int id = static_cast<int>(runs_.size());
      runs_.push_back({y, x0, x - 1, id});
      for (int k = prev_begin_; k < prev_end_; ++k) {
        const Run& q = runs_[static_cast<std::size_t>(k)];
        if (q.x1 < x0 - 1) continue;
        if (q.x0 > x) break;
        const int a = Find(k), b = Find(id);
        if (a != b) runs_[static_cast<std::size_t>(std::max(a, b))].parent = std::min(a, b);
      }
    }
    prev_begin_ = row_begin;
    prev_end_ = static_cast<int>(runs_.size());
  }

  const std::vector<Run>& runs() const { return runs_; }

 private:
  bool In(const uchar* p, int x) const {
    const uchar* q = p + 3 * x;
    const std::size_t key =
        std::size_t(q[0]) | (std::size_t(q[1]) << 8) | (std::size_t(q[2]) << 16);
    return (lut_[key >> 6] >> (key & 63)) & 1u;
  }

  const std::uint64_t* lut_;
  std::vector<Run> runs_;
  int prev_begin_ = 0, prev_end_ = 0;
};

// Statistics per component, with integer sums as connectedComponentsWithStats keeps them, in
// the order of each component's first run.
std::vector<ComponentStats> ComponentsOfRuns(RunLabeller* labeller) {
  struct Acc {
    long long sx = 0, sy = 0;
    int pixels = 0, x0 = 1 << 30, x1 = -1, y0 = 1 << 30, y1 = -1;
  };
  const auto& runs = labeller->runs();
  std::vector<int> slot(runs.size(), -1);
  std::vector<Acc> acc;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const int root = labeller->Find(static_cast<int>(i));
    if (slot[static_cast<std::size_t>(root)] < 0) {
      slot[static_cast<std::size_t>(root)] = static_cast<int>(acc.size());
      acc.emplace_back();
    }
    Acc& a = acc[static_cast<std::size_t>(slot[static_cast<std::size_t>(root)])];
    const RunLabeller::Run& r = runs[i];
    const int len = r.x1 - r.x0 + 1;
    a.pixels += len;
    a.sx += static_cast<long long>(r.x0 + r.x1) * len / 2;
    a.sy += static_cast<long long>(r.row) * len;
    a.x0 = std::min(a.x0, r.x0);
    a.x1 = std::max(a.x1, r.x1);
    a.y0 = std::min(a.y0, r.row);
    a.y1 = std::max(a.y1, r.row);
  }
  std::vector<ComponentStats> comps;
  comps.reserve(acc.size());
  for (const Acc& a : acc) {
    ComponentStats s;
    s.left = a.x0;
    s.top = a.y0;
    s.width = a.x1 - a.x0 + 1;
    s.height = a.y1 - a.y0 + 1;
    s.pixels = a.pixels;
    s.cx = static_cast<double>(a.sx) / a.pixels;
    s.cy = static_cast<double>(a.sy) / a.pixels;
    comps.push_back(s);
  }
  return comps;
}

}  // namespace

LandmarkDetection LandmarkDetector::Detect(const cv::Mat& bgr) const {
  CheckImage(bgr);
  int top, bottom;
  Band(bgr.rows, &top, &bottom);
  RunLabeller labeller(lut_->data());
  for (int y = top; y <= bottom; ++y) labeller.AddRow(bgr.ptr<uchar>(y), bgr.cols, y);
  return ApplyRules(ComponentsOfRuns(&labeller), bgr.rows, bgr.cols);
}

void EstimateLandmarkPose(const CameraIntrinsics& cam, const LandmarkGeometry& g,
                          LandmarkDetection* d) {
  if (d->found == LandmarkFound::kNone || d->circles.empty()) return;
  if (d->found == LandmarkFound::kPair) {
    const Vec2 a = d->circles[0].center_px, b = d->circles[1].center_px;
    const Vec2 mid = (a + b) * 0.5;
    d->bearing_rad = std::atan2(cam.cx - mid.x, cam.focal_px);
    const double sep = (b - a).Norm();
    d->range_m = sep > 0 ? cam.focal_px * g.spacing_m / sep : -1.0;
  } else {
    const DetectedCircle& c = d->circles[0];
    d->bearing_rad = std::atan2(cam.cx - c.center_px.x, cam.focal_px);
    d->range_m = c.radius_px > 0 ? cam.focal_px * g.radius_m / c.radius_px : -1.0;
  }
}

cv::Mat ReadImageBgr(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such image file");
  cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  if (img.empty()) throw InputError(path + ": not a readable image");
  return img;
}

cv::Mat AnnotateLandmark(const cv::Mat& bgr, const LandmarkDetection& d) {
  cv::Mat out = bgr.clone();
  cv::rectangle(out, cv::Point(0, d.band_top), cv::Point(out.cols - 1, d.band_bottom),
                cv::Scalar(0, 200, 255), 1);
  const cv::Scalar color =
      d.found == LandmarkFound::kPair ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 160, 255);
  for (const DetectedCircle& c : d.circles) {
    cv::circle(out, cv::Point(static_cast<int>(c.center_px.x), static_cast<int>(c.center_px.y)),
               std::max(2, static_cast<int>(std::lround(c.radius_px))) + 2, color, 2);
    cv::drawMarker(out, cv::Point(static_cast<int>(c.center_px.x), static_cast<int>(c.center_px.y)),
                   color, cv::MARKER_CROSS, 6, 1);
  }
  return out;
}

void WriteImage(const std::string& path, const cv::Mat& image) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (ext.empty()) ext = ".png";
  std::vector<uchar> buf;
  if (!cv::imencode(ext, image, buf)) throw InputError(path + ": cannot encode image as " + ext);
  WriteFileAtomic(path, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

}  // namespace sv
