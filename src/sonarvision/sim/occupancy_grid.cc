#include "sonarvision/sim/occupancy_grid.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>

#include "sonarvision/core/error.h"

namespace sv {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution_m, Vec2 origin_m)
    : width_(width), height_(height), resolution_m_(resolution_m), origin_m_(origin_m) {
  if (width <= 0 || height <= 0 || !(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw InputError("occupancy grid: size and resolution must be positive");
  }
  if (static_cast<double>(width) * height > 2e9) {
    throw InputError("occupancy grid: more than 2e9 cells");
  }
  blocks_x_ = (width + 7) >> kBlockShift;
  blocks_y_ = (height + 7) >> kBlockShift;
  bits_.assign((static_cast<std::size_t>(width) * static_cast<std::size_t>(height) + 63) / 64, 0);
  block_count_.assign(static_cast<std::size_t>(blocks_x_) * static_cast<std::size_t>(blocks_y_), 0);
}

void OccupancyGrid::Set(int ix, int iy, bool occupied) {
  SV_CHECK(ix >= 0 && iy >= 0 && ix < width_ && iy < height_);
  const std::size_t i = static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) +
                        static_cast<std::size_t>(ix);
  const bool was = (bits_[i >> 6] >> (i & 63)) & 1u;
  if (was == occupied) return;
  auto& count = block_count_[static_cast<std::size_t>(iy >> kBlockShift) *
                                 static_cast<std::size_t>(blocks_x_) +
                             static_cast<std::size_t>(ix >> kBlockShift)];
  if (occupied) {
    bits_[i >> 6] |= (std::uint64_t{1} << (i & 63));
    ++count;
  } else {
    bits_[i >> 6] &= ~(std::uint64_t{1} << (i & 63));
    --count;
  }
}

std::size_t OccupancyGrid::OccupiedCount() const {
  std::size_t n = 0;
  for (auto w : bits_) n += static_cast<std::size_t>(__builtin_popcountll(w));
  return n;
}

std::size_t OccupancyGrid::MemoryBytes() const {
  return bits_.capacity() * sizeof(std::uint64_t) + block_count_.capacity() * sizeof(std::uint16_t);
}

Vec2 OccupancyGrid::EstimateNormal(int ix, int iy, Vec2 dir, Vec2 face_normal) const {
  // The surface direction is the principal axis of the occupied cells around the hit (a thin
  // line or the edge of a filled region alike); the normal is perpendicular, facing the ray.
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (int dy = -3; dy <= 3; ++dy) {
    for (int dx = -3; dx <= 3; ++dx) {
      if (!Occupied(ix + dx, iy + dy)) continue;
      n += 1;
      sx += dx;
      sy += dy;
      sxx += dx * dx;
      syy += dy * dy;
      sxy += dx * dy;
    }
  }
  if (n < 3) return face_normal;
  const double mx = sx / n, my = sy / n;
  const double cxx = sxx / n - mx * mx, cyy = syy / n - my * my, cxy = sxy / n - mx * my;
  // Eigen-decomposition of the 2x2 covariance.
  const double tr = cxx + cyy, det = cxx * cyy - cxy * cxy;
  const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
  const double l1 = tr / 2 + disc, l2 = tr / 2 - disc;
  if (l1 < 1.5 * std::max(l2, 1e-12)) return face_normal;  // no clear direction (corner, blob)
  Vec2 t = std::abs(cxy) > 1e-12 ? Vec2{l1 - cyy, cxy} : (cxx >= cyy ? Vec2{1, 0} : Vec2{0, 1});
  t = t * (1.0 / t.Norm());
  Vec2 normal{-t.y, t.x};
  if (Dot(normal, dir) > 0.0) normal = -normal;
  return normal;
}

std::optional<SurfaceHit> OccupancyGrid::Cast(Vec2 origin, Vec2 dir, double max_range_m) const {
  // Work in cell units: g = (p - origin) / resolution.
  const double inv_res = 1.0 / resolution_m_;
  const double gx = (origin.x - origin_m_.x) * inv_res, gy = (origin.y - origin_m_.y) * inv_res;
  const double max_t = max_range_m * inv_res;
  // Clip the ray to the map rectangle.
  double t_enter = 0.0, t_exit = max_t;
  const double o[2] = {gx, gy}, d[2] = {dir.x, dir.y}, hi[2] = {double(width_), double(height_)};
  for (int a = 0; a < 2; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < 0.0 || o[a] >= hi[a]) return std::nullopt;
    } else {
      double t0 = (0.0 - o[a]) / d[a], t1 = (hi[a] - o[a]) / d[a];
      if (t0 > t1) std::swap(t0, t1);
      t_enter = std::max(t_enter, t0);
      t_exit = std::min(t_exit, t1);
    }
  }
  if (t_enter > t_exit) return std::nullopt;

  const int step_x = dir.x > 0 ? 1 : -1, step_y = dir.y > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double tdx = dir.x != 0.0 ? std::abs(1.0 / dir.x) : inf;
  const double tdy = dir.y != 0.0 ? std::abs(1.0 / dir.y) : inf;

  double t = t_enter;
  Vec2 face{0, 0};
  if (t_enter > 0.0) {
    // Entered from outside: the face normal is that of the map border crossed.
    face = (std::abs((gx + dir.x * t) - 0.0) < 1e-9 || std::abs(gx + dir.x * t - hi[0]) < 1e-9)
               ? Vec2{double(-step_x), 0.0}
               : Vec2{0.0, double(-step_y)};
  }
  while (t <= t_exit) {
    // (Re)start a DDA at parameter t.
    const double px = gx + dir.x * t, py = gy + dir.y * t;
    int ix = std::clamp(static_cast<int>(std::floor(px)), 0, width_ - 1);
    int iy = std::clamp(static_cast<int>(std::floor(py)), 0, height_ - 1);
    double tmx = dir.x != 0.0 ? ((step_x > 0 ? ix + 1 - gx : ix - gx) / dir.x) : inf;
    double tmy = dir.y != 0.0 ? ((step_y > 0 ? iy + 1 - gy : iy - gy) / dir.y) : inf;
    const int bx = ix >> kBlockShift, by = iy >> kBlockShift;
    if (!BlockOccupied(bx, by)) {
      // Skip the empty block: advance t to where the ray leaves it.
      const double bxe = step_x > 0 ? double((bx + 1) << kBlockShift) : double(bx << kBlockShift);
      const double bye = step_y > 0 ? double((by + 1) << kBlockShift) : double(by << kBlockShift);
      const double tbx = dir.x != 0.0 ? (bxe - gx) / dir.x : inf;
      const double tby = dir.y != 0.0 ? (bye - gy) / dir.y : inf;
      const double tb = std::min(tbx, tby);
      face = tbx < tby ? Vec2{double(-step_x), 0.0} : Vec2{0.0, double(-step_y)};
      t = std::max(tb, t) + 1e-9;
      continue;
    }
    // Cell-by-cell inside an occupied block.
    for (;;) {
      if (Occupied(ix, iy)) {
        if (t > max_t) return std::nullopt;
        return SurfaceHit{t * resolution_m_, EstimateNormal(ix, iy, dir, face)};
      }
      if (tmx < tmy) {
        t = tmx;
        tmx += tdx;
        ix += step_x;
        face = {double(-step_x), 0.0};
      } else {
        t = tmy;
        tmy += tdy;
        iy += step_y;
        face = {0.0, double(-step_y)};
      }
      if (t > t_exit || ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return std::nullopt;
      if ((ix >> kBlockShift) != bx || (iy >> kBlockShift) != by) break;
    }
    t += 1e-9;
  }
  return std::nullopt;
}

bool OccupancyGrid::Collides(const OrientedBox& box) const {
  const double r = box.BoundingRadius();
  const double inv = 1.0 / resolution_m_;
  const Vec2 c = box.pose.position() - origin_m_;
  const int x0 = std::max(0, static_cast<int>(std::floor((c.x - r) * inv)));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::floor((c.x + r) * inv)));
  const int y0 = std::max(0, static_cast<int>(std::floor((c.y - r) * inv)));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::floor((c.y + r) * inv)));
  const double h = resolution_m_ / 2;
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      if (!BlockOccupied(ix >> kBlockShift, iy >> kBlockShift)) {
        ix |= 7;  // skip to the end of this block's row segment
        continue;
      }
      if (!Occupied(ix, iy)) continue;
      const OrientedBox cell{
          {origin_m_.x + (ix + 0.5) * resolution_m_, origin_m_.y + (iy + 0.5) * resolution_m_, 0.0},
          h,
          h};
      if (box.Intersects(cell)) return true;
    }
  }
  return false;
}

double OccupancyGrid::Clearance(const OrientedBox& box, double radius_m) const {
  const double r = box.BoundingRadius() + radius_m;
  const double inv = 1.0 / resolution_m_;
  const Vec2 c = box.pose.position() - origin_m_;
  const int x0 = std::max(0, static_cast<int>(std::floor((c.x - r) * inv)));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::floor((c.x + r) * inv)));
  const int y0 = std::max(0, static_cast<int>(std::floor((c.y - r) * inv)));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::floor((c.y + r) * inv)));
  double best = radius_m;
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      if (!BlockOccupied(ix >> kBlockShift, iy >> kBlockShift)) {
        ix |= 7;
        continue;
      }
      if (!Occupied(ix, iy)) continue;
      const Vec2 p{origin_m_.x + (ix + 0.5) * resolution_m_,
                   origin_m_.y + (iy + 0.5) * resolution_m_};
      const Vec2 l = box.pose.InverseTransform(p);
      const double dx = std::max(0.0, std::abs(l.x) - box.half_length_m);
      const double dy = std::max(0.0, std::abs(l.y) - box.half_width_m);
      best = std::min(best, std::max(0.0, std::hypot(dx, dy) - resolution_m_ / 2));
    }
  }
  return best;
}

namespace {
[[noreturn]] void MapError(const std::filesystem::path& file, const YAML::Mark& m,
                           const std::string& what) {
  throw InputError(file.string() + ":" + std::to_string(m.line + 1) + ":" +
                   std::to_string(m.column + 1) + ": " + what);
}

double MapNumber(const std::filesystem::path& file, const YAML::Node& n, const char* key) {
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) MapError(file, n.Mark(), std::string(key) + ": must be finite");
    return v;
  } catch (const YAML::Exception&) {
    MapError(file, n.Mark(), std::string(key) + ": expected a number");
  }
}
}  // namespace

OccupancyGrid LoadRosMap(const std::filesystem::path& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path.string());
  } catch (const YAML::BadFile&) {
    throw InputError(yaml_path.string() + ": cannot open map file");
  } catch (const YAML::ParserException& e) {
    MapError(yaml_path, e.mark, e.msg);
  }
  if (!root.IsMap()) MapError(yaml_path, root.Mark(), "a map file must be a YAML mapping");
  static const std::set<std::string> kKeys = {"image",           "resolution",  "origin", "negate",
                                              "occupied_thresh", "free_thresh", "mode"};
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (!kKeys.count(key)) MapError(yaml_path, kv.first.Mark(), "unknown key '" + key + "'");
  }
  for (const char* req : {"image", "resolution", "origin"}) {
    if (!root[req]) MapError(yaml_path, root.Mark(), std::string("missing key '") + req + "'");
  }
  const double res = MapNumber(yaml_path, root["resolution"], "resolution");
  if (res <= 0.0) MapError(yaml_path, root["resolution"].Mark(), "resolution: must be > 0");
  const YAML::Node origin = root["origin"];
  if (!origin.IsSequence() || origin.size() != 3) {
    MapError(yaml_path, origin.Mark(), "origin: expected [x, y, yaw]");
  }
  const double ox = MapNumber(yaml_path, origin[0], "origin");
  const double oy = MapNumber(yaml_path, origin[1], "origin");
  const double yaw = MapNumber(yaml_path, origin[2], "origin");
  if (yaw != 0.0) MapError(yaml_path, origin[2].Mark(), "origin: a non-zero yaw is not supported");
  const bool negate = root["negate"] ? MapNumber(yaml_path, root["negate"], "negate") != 0 : false;
  const double occ_th = root["occupied_thresh"]
                            ? MapNumber(yaml_path, root["occupied_thresh"], "occupied_thresh")
                            : 0.65;
  if (occ_th < 0.0 || occ_th > 1.0) {
    MapError(yaml_path, root["occupied_thresh"].Mark(), "occupied_thresh: must be in [0, 1]");
  }
  if (root["free_thresh"]) {
    const double f = MapNumber(yaml_path, root["free_thresh"], "free_thresh");
    if (f < 0.0 || f > occ_th) {
      MapError(yaml_path, root["free_thresh"].Mark(),
               "free_thresh: must be in [0, occupied_thresh]");
    }
  }
  if (root["mode"]) {
    const auto mode = root["mode"].as<std::string>();
    if (mode != "trinary" && mode != "scale" && mode != "raw") {
      MapError(yaml_path, root["mode"].Mark(), "mode: expected trinary, scale or raw");
    }
  }
  std::filesystem::path image = root["image"].as<std::string>();
  if (image.is_relative()) image = yaml_path.parent_path() / image;
  if (!std::filesystem::exists(image)) {
    MapError(yaml_path, root["image"].Mark(), "image: file '" + image.string() + "' is missing");
  }
  const cv::Mat img = cv::imread(image.string(), cv::IMREAD_UNCHANGED);
  if (img.empty() || img.depth() != CV_8U) {
    MapError(yaml_path, root["image"].Mark(),
             "image: '" + image.string() + "' is not a readable 8-bit PGM/PNG image");
  }
  OccupancyGrid grid(img.cols, img.rows, res, {ox, oy});
  const int ch = img.channels();
  const int colour = std::min(ch, 3);
  for (int row = 0; row < img.rows; ++row) {
    const unsigned char* p = img.ptr<unsigned char>(row);
    for (int col = 0; col < img.cols; ++col) {
      // As map_server: the mean of the colour channels; alpha is ignored.
      int sum = 0;
      for (int k = 0; k < colour; ++k) sum += p[col * ch + k];
      const double v = double(sum) / colour;
      const double occ = negate ? v / 255.0 : (255.0 - v) / 255.0;
      if (occ > occ_th) grid.Set(col, img.rows - 1 - row, true);
    }
  }
  return grid;
}

}  // namespace sv
