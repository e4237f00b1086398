#include "floor_plan.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "sonarvision/core/geometry.h"
#include "sonarvision/core/rng.h"

namespace sv::bench {
namespace {

constexpr double kRes_m = 0.02;
constexpr int kWidthCells = 7000, kHeightCells = 3000;

/// A row of rooms between two walls; doors on the corridor side, or (no corridor) onto the
/// neighbouring row through a connecting door.
struct Row {
  double y0, y1;
  int door_side;                                    // 0: the wall at y0, 1: the wall at y1
  bool crossed;                                     // cut by the cross corridors and the lobby
  std::vector<std::pair<double, double>> excluded;  // x-ranges outside the building
};

struct Rect {
  double x0, y0, x1, y1;
};

/// Draws the plan into the grid, keeping the door openings and furniture's free zones.
class PlanPainter {
 public:
  PlanPainter(OccupancyGrid& g, std::uint64_t seed) : g_(g), rng_(seed) {}

  void Plan();
  FloorPlanStats stats;

 private:
  void Fill(const Rect& r, bool occupied = true);
  void FillBox(Vec2 c, double half_l, double half_w, double angle);
  void ThickSegment(Vec2 a, Vec2 b, double thickness);
  void Ring(Vec2 c, double r0, double r1);
  /// An axis-aligned partition wall with ragged 1-2 cell edges.
  void Wall(const Rect& r, bool horizontal);
  void OuterWall();
  void Corridors();
  void Lobby();
  void RoomRow(const Row& row);
  void Room(const Row& row, double x0, double x1, bool wall_left);
  void Furnish(const Rect& inner, const std::vector<Vec2>& doors);
  bool Free(const OrientedBox& b, const std::vector<Vec2>& doors) const;

  OccupancyGrid& g_;
  Rng rng_;
  std::vector<Rect> doors_;         // cleared after every wall is drawn
  std::vector<OrientedBox> taken_;  // furniture and kept-free zones of the current room
};

void PlanPainter::Fill(const Rect& r, bool occupied) {
  const int x0 = std::max(0, int(std::floor(r.x0 / kRes_m)));
  const int x1 = std::min(kWidthCells, int(std::ceil(r.x1 / kRes_m)));
  const int y0 = std::max(0, int(std::floor(r.y0 / kRes_m)));
  const int y1 = std::min(kHeightCells, int(std::ceil(r.y1 / kRes_m)));
  for (int iy = y0; iy < y1; ++iy) {
    for (int ix = x0; ix < x1; ++ix) g_.Set(ix, iy, occupied);
  }
}

void PlanPainter::FillBox(Vec2 c, double half_l, double half_w, double angle) {
  const double r = std::hypot(half_l, half_w);
  const double cs = std::cos(angle), sn = std::sin(angle);
  const int x0 = std::max(0, int((c.x - r) / kRes_m)),
            x1 = std::min(kWidthCells - 1, int((c.x + r) / kRes_m));
  const int y0 = std::max(0, int((c.y - r) / kRes_m)),
            y1 = std::min(kHeightCells - 1, int((c.y + r) / kRes_m));
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      const Vec2 d = Vec2{(ix + 0.5) * kRes_m, (iy + 0.5) * kRes_m} - c;
      if (std::abs(cs * d.x + sn * d.y) <= half_l && std::abs(-sn * d.x + cs * d.y) <= half_w)
        g_.Set(ix, iy, true);
    }
  }
}

void PlanPainter::ThickSegment(Vec2 a, Vec2 b, double thickness) {
  const Vec2 d = b - a;
  FillBox((a + b) * 0.5, d.Norm() / 2 + thickness / 2, thickness / 2, std::atan2(d.y, d.x));
}

void PlanPainter::Ring(Vec2 c, double r0, double r1) {
  for (int iy = int((c.y - r1) / kRes_m); iy <= int((c.y + r1) / kRes_m); ++iy) {
    for (int ix = int((c.x - r1) / kRes_m); ix <= int((c.x + r1) / kRes_m); ++ix) {
      const double r = std::hypot((ix + 0.5) * kRes_m - c.x, (iy + 0.5) * kRes_m - c.y);
      if (r >= r0 && r <= r1) g_.Set(ix, iy, true);
    }
  }
}

void PlanPainter::Wall(const Rect& r, bool horizontal) {
  Fill(r);
  // Ragged edges: bumps of 1-2 cells, 1-6 cells long, every 0.1-0.8 m on either face.
  const double len = horizontal ? r.x1 - r.x0 : r.y1 - r.y0;
  for (double s = rng_.Uniform(0.0, 0.4); s < len; s += rng_.Uniform(0.1, 0.8)) {
    const double depth = kRes_m * double(1 + rng_.UniformInt(2));
    const double run = kRes_m * double(1 + rng_.UniformInt(6));
    const bool low = rng_.Bernoulli(0.5);
    if (horizontal) {
      const double x = r.x0 + s;
      Fill(low ? Rect{x, r.y0 - depth, x + run, r.y0} : Rect{x, r.y1, x + run, r.y1 + depth});
    } else {
      const double y = r.y0 + s;
      Fill(low ? Rect{r.x0 - depth, y, r.x0, y + run} : Rect{r.x1, y, r.x1 + depth, y + run});
    }
  }
}

void PlanPainter::OuterWall() {
  // Notched corners (x < 18 above y 52, x > 121 below y 8) and an entrance court (x 60-76).
  const Vec2 v[] = {{1, 1},   {60, 1},  {60, 8},   {76, 8},  {76, 1},  {121, 1},
                    {121, 8}, {139, 8}, {139, 59}, {18, 59}, {18, 52}, {1, 52}};
  const int n = int(std::size(v));
  for (int i = 0; i < n; ++i) ThickSegment(v[i], v[(i + 1) % n], 0.3);
}

void PlanPainter::Corridors() {
  // Long corridors y 15-17.4, 29-31.8 (the main one) and 43-45.4; cross corridors 2.4 m wide at
  // x 34, 70 and 104 join them. Their walls are the rooms' walls; columns stand along the main
  // corridor's centre line every 9 m.
  stats.corridors = 6;
  for (double x = 6; x < 136; x += 9.0) {
    if (std::abs(x - 35.2) < 2 || std::abs(x - 71.2) < 2 || std::abs(x - 105.2) < 2) continue;
    Fill({x, 30.25, x + 0.3, 30.55});
    ++stats.furniture;
  }
}

void PlanPainter::Lobby() {
  // x 83-93 between the main corridor and the third: a hall open to both through 2 m openings,
  // with four columns and a round stair core (2.6 m radius, 25 cm wall, a 1.1 m door).
  Wall({82.94, 31.74, 93.06, 31.86}, true);
  Wall({82.94, 42.94, 93.06, 43.06}, true);
  doors_.push_back({86.0, 31.6, 88.0, 32.0});
  doors_.push_back({88.0, 42.8, 90.0, 43.2});
  stats.doors += 2;
  Ring({88, 37.4}, 2.6, 2.85);
  doors_.push_back({87.45, 34.4, 88.55, 35.0});
  ++stats.doors;
  for (Vec2 c : {Vec2{84.5, 33.3}, Vec2{91.5, 33.3}, Vec2{84.5, 41.5}, Vec2{91.5, 41.5}}) {
    FillBox(c, 0.2, 0.2, 0.0);
    ++stats.furniture;
  }
  stats.rooms += 2;
}

void PlanPainter::RoomRow(const Row& row) {
  // The x-ranges of rooms: the building's, less what is outside it, the cross corridors and the
  // lobby.
  std::vector<std::pair<double, double>> cut = row.excluded;
  if (row.crossed) {
    for (double x : {34.0, 70.0, 104.0}) cut.push_back({x, x + 2.4});
    cut.push_back({83.0, 93.0});
  }
  std::sort(cut.begin(), cut.end());
  double a = 1.0;
  cut.push_back({139.0, 139.0});
  for (const auto& [c0, c1] : cut) {
    if (c0 - a > 2.0) {
      double x = a;
      bool left = true;
      while (x < c0 - 0.01) {
        double w = rng_.Uniform(2.8, 7.5);
        if (c0 - (x + w) < 2.8) w = c0 - x;
        Room(row, x, x + w, left);
        // Some partitions are left out: a ward of two rooms.
        left = !rng_.Bernoulli(0.12);
        x += w;
      }
      // The far end of the range (a cross corridor's or the building's wall).
      Wall({c0 - 0.06, row.y0 - 0.06, c0 + 0.06, row.y1 + 0.06}, false);
    }
    a = std::max(a, c1);
  }
}

void PlanPainter::Room(const Row& row, double x0, double x1, bool wall_left) {
  const double t = 0.06 + 0.02 * double(rng_.UniformInt(2));  // half thickness 6-8 cm
  if (wall_left) Wall({x0 - t, row.y0 - t, x0 + t, row.y1 + t}, false);
  Wall({x0 - t, row.y0 - t, x1 + t, row.y0 + t}, true);
  Wall({x0 - t, row.y1 - t, x1 + t, row.y1 + t}, true);
  ++stats.rooms;
  std::vector<Vec2> doors;
  const double door_y = row.door_side == 0 ? row.y0 : row.y1;
  const int n_doors = (x1 - x0 > 6.0 && rng_.Bernoulli(0.3)) ? 2 : 1;
  for (int k = 0; k < n_doors; ++k) {
    const double dw = rng_.Uniform(0.9, 1.2);
    const double lo = x0 + (x1 - x0) * k / n_doors, hi = x0 + (x1 - x0) * (k + 1) / n_doors;
    const double cx = rng_.Uniform(lo + 0.4 + dw / 2, hi - 0.4 - dw / 2);
    doors_.push_back({cx - dw / 2, door_y - 0.14, cx + dw / 2, door_y + 0.14});
    doors.push_back({cx, door_y});
    ++stats.doors;
  }
  if (wall_left && rng_.Bernoulli(0.25)) {
    // A connecting door to the room on the left.
    const double cy = rng_.Uniform(row.y0 + 0.9, row.y1 - 0.9);
    doors_.push_back({x0 - 0.14, cy - 0.45, x0 + 0.14, cy + 0.45});
    doors.push_back({x0, cy});
    ++stats.doors;
  }
  taken_.clear();
  const double far_y = row.door_side == 0 ? row.y1 : row.y0;
  if (rng_.Bernoulli(0.15)) {
    // A chamfered corner away from the door (a duct), its triangle kept free of furniture.
    const double L = 1.0, sgn = row.door_side == 0 ? -1.0 : 1.0;
    ThickSegment({x1 - L, far_y}, {x1, far_y + sgn * L}, 0.12);
    taken_.push_back({{x1 - 0.5, far_y + sgn * 0.5, 0}, 0.6, 0.6});
  }
  Furnish({x0 + t + 0.02, row.y0 + t + 0.02, x1 - t - 0.02, row.y1 - t - 0.02}, doors);
}

bool PlanPainter::Free(const OrientedBox& b, const std::vector<Vec2>& doors) const {
  for (Vec2 d : doors) {
    if ((b.pose.position() - d).Norm() < 1.3 + b.BoundingRadius()) return false;
  }
  // 0.25 m between pieces, as furniture stands.
  OrientedBox padded = b;
  padded.half_length_m += 0.25;
  padded.half_width_m += 0.25;
  for (const OrientedBox& o : taken_) {
    if (padded.Intersects(o)) return false;
  }
  return true;
}

void PlanPainter::Furnish(const Rect& in, const std::vector<Vec2>& doors) {
  // About one piece per 5 m^2: against a wall (beds, desks, cabinets; long side on the wall)
  // or free-standing (tables, chairs), a third of these turned at a random angle.
  const double area = (in.x1 - in.x0) * (in.y1 - in.y0);
  const int want = std::max(1, int(area / 5.0 + rng_.Uniform()));
  static constexpr double kSizes[][2] = {{1.05, 0.48},
                                         {0.7, 0.35},
                                         {0.5, 0.23},
                                         {0.6, 0.4},
                                         {0.23, 0.23}};  // bed, desk, cabinet, table, chair
  for (int placed = 0, tries = 0; placed < want && tries < 40 * want; ++tries) {
    const int kind = int(rng_.UniformInt(5));
    const double hl = kSizes[kind][0], hw = kSizes[kind][1];
    OrientedBox b;
    if (kind <= 2) {
      const int side = int(rng_.UniformInt(4));  // bottom, top, left, right wall
      const bool along_x = side < 2;
      const double angle = along_x ? 0.0 : kPi / 2;
      const double x =
          along_x ? rng_.Uniform(in.x0 + hl, in.x1 - hl) : (side == 2 ? in.x0 + hw : in.x1 - hw);
      const double y =
          along_x ? (side == 0 ? in.y0 + hw : in.y1 - hw) : rng_.Uniform(in.y0 + hl, in.y1 - hl);
      b = {{x, y, angle}, hl, hw};
    } else {
      const double angle = rng_.Bernoulli(1.0 / 3) ? rng_.Uniform(0, kPi) : 0.0;
      const double r = std::hypot(hl, hw);
      if (in.x1 - in.x0 < 2 * r || in.y1 - in.y0 < 2 * r) continue;
      b = {{rng_.Uniform(in.x0 + r, in.x1 - r), rng_.Uniform(in.y0 + r, in.y1 - r), angle}, hl, hw};
    }
    if (!Free(b, doors)) continue;
    FillBox(b.pose.position(), hl, hw, b.pose.heading_rad);
    taken_.push_back(b);
    ++placed;
    ++stats.furniture;
  }
}

void PlanPainter::Plan() {
  OuterWall();
  Corridors();
  const std::vector<Row> rows = {
      {1, 8, 1, false, {{60, 76}, {121, 139}}},  // outer: connecting doors onto the inner row
      {8, 15, 1, false, {}},
      {17.4, 23.2, 0, true, {}},
      {23.2, 29, 1, true, {}},
      {31.8, 37.4, 0, true, {}},
      {37.4, 43, 1, true, {}},
      {45.4, 52, 0, false, {}},
      {52, 59, 0, false, {{1, 18}}},  // outer: connecting doors onto the inner row
  };
  for (const Row& row : rows) RoomRow(row);
  Lobby();
  for (const Rect& d : doors_) Fill(d, false);
}

}  // namespace

std::shared_ptr<OccupancyGrid> BuildingGrid(std::uint64_t seed, FloorPlanStats* stats) {
  auto g = std::make_shared<OccupancyGrid>(kWidthCells, kHeightCells, kRes_m, Vec2{0, 0});
  PlanPainter p(*g, seed);
  p.Plan();
  p.stats.occupied_fraction = double(g->OccupiedCount()) / (double(kWidthCells) * kHeightCells);
  if (stats) *stats = p.stats;
  return g;
}

std::filesystem::path WriteRosMapWorld(const OccupancyGrid& g, const std::string& name,
                                       const std::filesystem::path& dir) {
  cv::Mat img(g.height(), g.width(), CV_8UC1, cv::Scalar(254));
  for (int iy = 0; iy < g.height(); ++iy) {
    unsigned char* row = img.ptr<unsigned char>(g.height() - 1 - iy);
    for (int ix = 0; ix < g.width(); ++ix) {
      if (g.Occupied(ix, iy)) row[ix] = 0;
    }
  }
  std::filesystem::create_directories(dir);
  cv::imwrite((dir / (name + ".png")).string(), img);
  char res[64];
  std::snprintf(res, sizeof res, "%g", g.resolution_m());
  std::ofstream(dir / (name + ".yaml"))
      << "image: " << name << ".png\nresolution: " << res << "\norigin: [" << g.origin_m().x << ", "
      << g.origin_m().y << ", 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  std::ofstream(dir / "world.yaml") << "name: " << name << "\nsize: [" << g.extent_m().x << ", "
                                    << g.extent_m().y << "]\nmap: " << name << ".yaml\n";
  return dir / "world.yaml";
}

}  // namespace sv::bench
