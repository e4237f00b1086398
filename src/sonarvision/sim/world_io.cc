#include "sonarvision/sim/world_io.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "sonarvision/core/error.h"
#include "sonarvision/sim/aria_map.h"
#include "sonarvision/sim/world_specs.h"
#include "sonarvision/sonar/ring.h"

namespace sv {

const char* ToString(BoxShape s) {
  switch (s) {
    case BoxShape::kBox:
      return "box";
    case BoxShape::kPyramid:
      return "pyramid";
    case BoxShape::kPrism:
      return "prism";
  }
  return "?";
}

double Box::HeightAt(Vec2 local) const {
  const double fx = std::abs(local.x) / (length_m / 2), fy = std::abs(local.y) / (width_m / 2);
  if (fx > 1.0 || fy > 1.0) return 0.0;
  switch (shape) {
    case BoxShape::kBox:
      return height_m;
    case BoxShape::kPyramid:
      return height_m * (1.0 - std::max(fx, fy));
    case BoxShape::kPrism:
      return height_m * (1.0 - fy);
  }
  return 0.0;
}

Vec2 Landmark::LeftCircle() const {
  // A viewer facing the landmark looks along -facing; its left is facing rotated by -90 deg.
  const Vec2 left = Rotate(facing, -kPi / 2);
  return center + left * (spacing_m / 2);
}
Vec2 Landmark::RightCircle() const {
  const Vec2 left = Rotate(facing, -kPi / 2);
  return center - left * (spacing_m / 2);
}

namespace {

/// Parser state: the file name for messages and helpers that throw "file:line:col: msg".
class Parser {
 public:
  Parser(std::string file, std::filesystem::path base) : file_(std::move(file)), base_(base) {}

  [[noreturn]] void Fail(const YAML::Node& n, const std::string& msg) const { Fail(n.Mark(), msg); }
  [[noreturn]] void Fail(const YAML::Mark& m, const std::string& msg) const {
    if (m.is_null()) throw InputError(file_ + ": " + msg);
    throw InputError(file_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) +
                     ": " + msg);
  }

  void CheckKeys(const YAML::Node& n, const std::string& where,
                 const std::set<std::string>& allowed) const {
    if (!n.IsMap()) Fail(n, where + ": expected a mapping");
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) Fail(kv.first, where + ": keys must be plain names");
      const auto key = kv.first.Scalar();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(kv.first, where + ": unknown key '" + key + "' (expected one of: " + list + ")");
      }
    }
  }

  YAML::Node Require(const YAML::Node& n, const std::string& where, const char* key) const {
    const YAML::Node v = n[key];
    if (!v) Fail(n, where + ": missing key '" + key + "'");
    return v;
  }

  double Number(const YAML::Node& n, const std::string& where) const {
    if (!n.IsScalar()) Fail(n, where + ": expected a number");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(n, where + ": expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) Fail(n, where + ": must be finite");
    return v;
  }
  double Positive(const YAML::Node& n, const std::string& where) const {
    const double v = Number(n, where);
    if (!(v > 0.0)) Fail(n, where + ": must be > 0, got " + n.Scalar());
    return v;
  }
  double NumberOr(const YAML::Node& parent, const char* key, const std::string& where,
                  double def) const {
    const YAML::Node n = parent[key];
    return n ? Number(n, where + "." + key) : def;
  }
  double PositiveOr(const YAML::Node& parent, const char* key, const std::string& where,
                    double def) const {
    const YAML::Node n = parent[key];
    return n ? Positive(n, where + "." + key) : def;
  }
  Vec2 Point(const YAML::Node& n, const std::string& where) const {
    if (!n.IsSequence() || n.size() != 2) Fail(n, where + ": expected [x, y]");
    return {Number(n[0], where), Number(n[1], where)};
  }
  std::string String(const YAML::Node& n, const std::string& where) const {
    if (!n.IsScalar()) Fail(n, where + ": expected a string");
    return n.Scalar();
  }
  Rgb Color(const YAML::Node& n, const std::string& where) const {
    static const std::map<std::string, Rgb> kNamed = {
        {"blue", {0, 0, 255}},      {"red", {220, 30, 30}},     {"green", {30, 160, 60}},
        {"white", {245, 245, 245}}, {"gray", {160, 160, 160}},  {"grey", {160, 160, 160}},
        {"black", {20, 20, 20}},    {"brown", {139, 90, 43}},   {"yellow", {230, 200, 40}},
        {"beige", {222, 206, 170}}, {"orange", {240, 140, 30}}, {"cream", {240, 230, 200}}};
    const std::string s = String(n, where);
    if (auto it = kNamed.find(s); it != kNamed.end()) return it->second;
    if (s.size() == 7 && s[0] == '#') {
      auto hex = [&](int i) -> int {
        const char c = s[static_cast<std::size_t>(i)];
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        Fail(n, where + ": bad colour '" + s + "' (expected #rrggbb or a colour name)");
      };
      return {static_cast<unsigned char>(hex(1) * 16 + hex(2)),
              static_cast<unsigned char>(hex(3) * 16 + hex(4)),
              static_cast<unsigned char>(hex(5) * 16 + hex(6))};
    }
    Fail(n, where + ": bad colour '" + s + "' (expected #rrggbb or a colour name)");
  }
  YAML::Node Sequence(const YAML::Node& root, const char* key) const {
    const YAML::Node n = root[key];
    if (n && !n.IsSequence() && !n.IsNull()) Fail(n, std::string(key) + ": expected a list");
    return n;
  }

  const std::string& file() const { return file_; }
  const std::filesystem::path& base() const { return base_; }

 private:
  std::string file_;
  std::filesystem::path base_;
};

/// Finds the wall that passes through p (within 2 cm); -1 if none.
int WallThrough(const std::vector<Wall>& walls, Vec2 p) {
  int best = -1;
  double best_d = 0.02;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    if (walls[i].box >= 0) continue;
    const double d = DistancePointSegment(p, walls[i].segment);
    if (d <= best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

/// The unit normal of a wall on the side that `facing` points to.
Vec2 FaceNormal(const Segment& seg, Vec2 facing) {
  const Vec2 e = seg.b - seg.a;
  const Vec2 n = Vec2{-e.y, e.x} * (1.0 / e.Norm());
  return Dot(n, facing) < 0 ? -n : n;
}

void ParseWall(const Parser& P, const YAML::Node& n, const std::string& where, Wall& w) {
  w.height_m = P.PositiveOr(n, "height", where, 2.0);
  if (n["color"]) w.color = P.Color(n["color"], where + ".color");
  if (n["texture"]) w.texture = P.String(n["texture"], where + ".texture");
}

/// Rejects inputs that would make the recursive YAML parser overflow its stack: deep flow
/// nesting ([[[[...) and very deep block indentation.
void Preflight(const Parser& P, std::string_view yaml) {
  int depth = 0, line = 1, col = 0, indent = 0;
  bool in_single = false, in_double = false, in_comment = false, at_line_start = true;
  for (std::size_t i = 0; i < yaml.size(); ++i) {
    const char c = yaml[i];
    ++col;
    if (c == '\n') {
      ++line;
      col = 0;
      indent = 0;
      at_line_start = true;
      in_comment = false;
      continue;
    }
    if (at_line_start) {
      if (c == ' ') {
        if (++indent > 256) {
          throw InputError(P.file() + ":" + std::to_string(line) + ":" + std::to_string(col) +
                           ": indentation deeper than 256 columns");
        }
        continue;
      }
      at_line_start = false;
    }
    if (in_comment) continue;
    if (in_double) {
      if (c == '\\') {
        ++i;
        ++col;
      } else if (c == '"') {
        in_double = false;
      }
      continue;
    }
    if (in_single) {
      if (c == '\'') in_single = false;
      continue;
    }
    if (c == '#') in_comment = true;
    if (c == '"') in_double = true;
    if (c == '\'') in_single = true;
    if (c == '[' || c == '{') {
      if (++depth > 64) {
        throw InputError(P.file() + ":" + std::to_string(line) + ":" + std::to_string(col) +
                         ": nesting deeper than 64 levels");
      }
    }
    if ((c == ']' || c == '}') && depth > 0) --depth;
  }
}

void ParseWalls(const Parser& P, const YAML::Node& root, World& w) {
  const auto walls = P.Sequence(root, "walls");
  if (!walls) return;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const std::string where = "walls[" + std::to_string(i) + "]";
    const YAML::Node n = walls[i];
    P.CheckKeys(n, where, {"from", "to", "height", "color", "texture"});
    Wall wall;
    wall.segment = {P.Point(P.Require(n, where, "from"), where + ".from"),
                    P.Point(P.Require(n, where, "to"), where + ".to")};
    if (wall.segment.Length() < 1e-6) P.Fail(n, where + ": zero-length wall");
    ParseWall(P, n, where, wall);
    w.walls.push_back(wall);
  }
}

/// One polygon: its edges become walls that share the polygon's height, colour and texture.
void ParsePolygon(const Parser& P, const YAML::Node& n, const std::string& where, World& w) {
  P.CheckKeys(n, where, {"points", "height", "color", "texture", "closed"});
  const YAML::Node pts = P.Require(n, where, "points");
  if (!pts.IsSequence() || pts.size() < 2) P.Fail(pts, where + ".points: need >= 2 points");
  bool closed = true;
  if (n["closed"]) {
    try {
      closed = n["closed"].as<bool>();
    } catch (const YAML::Exception&) {
      P.Fail(n["closed"], where + ".closed: expected true or false");
    }
  }
  Wall proto;
  ParseWall(P, n, where, proto);
  std::vector<Vec2> v;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    v.push_back(P.Point(pts[k], where + ".points[" + std::to_string(k) + "]"));
  }
  const std::size_t edges = closed && v.size() > 2 ? v.size() : v.size() - 1;
  for (std::size_t k = 0; k < edges; ++k) {
    Wall e = proto;
    e.segment = {v[k], v[(k + 1) % v.size()]};
    if (e.segment.Length() < 1e-6) P.Fail(pts[k], where + ": repeated point");
    w.walls.push_back(e);
  }
}

void ParsePolygons(const Parser& P, const YAML::Node& root, World& w) {
  const auto polys = P.Sequence(root, "polygons");
  if (!polys) return;
  for (std::size_t i = 0; i < polys.size(); ++i) {
    ParsePolygon(P, polys[i], "polygons[" + std::to_string(i) + "]", w);
  }
}

/// One door: cuts a gap in the wall it lies on (the wall is replaced by the pieces either side).
void ParseDoor(const Parser& P, const YAML::Node& n, const std::string& where, World& w) {
  P.CheckKeys(n, where, {"at", "width"});
  const Vec2 at = P.Point(P.Require(n, where, "at"), where + ".at");
  const double width = P.Positive(P.Require(n, where, "width"), where + ".width");
  const int wi = WallThrough(w.walls, at);
  if (wi < 0) P.Fail(n["at"], where + ".at: no wall passes through this point");
  const Wall wall = w.walls[static_cast<std::size_t>(wi)];
  const Vec2 e = wall.segment.b - wall.segment.a;
  const double len = e.Norm();
  const Vec2 u = e * (1.0 / len);
  const double s = Dot(at - wall.segment.a, u);
  if (s - width / 2 < -1e-9 || s + width / 2 > len + 1e-9) {
    P.Fail(n["width"], where + ".width: the door does not fit in its wall");
  }
  w.walls.erase(w.walls.begin() + wi);
  if (s - width / 2 > 1e-6) {
    Wall left = wall;
    left.segment = {wall.segment.a, wall.segment.a + u * (s - width / 2)};
    w.walls.push_back(left);
  }
  if (len - (s + width / 2) > 1e-6) {
    Wall right = wall;
    right.segment = {wall.segment.a + u * (s + width / 2), wall.segment.b};
    w.walls.push_back(right);
  }
  w.doors.push_back({wall.segment.a + u * s, width, u});
}

void ParseDoors(const Parser& P, const YAML::Node& root, World& w) {
  const auto doors = P.Sequence(root, "doors");
  if (!doors) return;
  for (std::size_t i = 0; i < doors.size(); ++i) {
    ParseDoor(P, doors[i], "doors[" + std::to_string(i) + "]", w);
  }
}

BoxShape ParseBoxShape(const Parser& P, const YAML::Node& n, const std::string& where) {
  const std::string sh = P.String(n, where);
  if (sh == "box") return BoxShape::kBox;
  if (sh == "pyramid") return BoxShape::kPyramid;
  if (sh == "prism") return BoxShape::kPrism;
  P.Fail(n, where + ": must be box, pyramid or prism, not '" + sh + "'");
}

/// One box: its four faces become walls that appear at appear_at_s.
void ParseBox(const Parser& P, const YAML::Node& n, const std::string& where, World& w) {
  P.CheckKeys(n, where,
              {"center", "size", "heading_deg", "height", "color", "appear_at_s", "shape"});
  Box b;
  if (n["shape"]) b.shape = ParseBoxShape(P, n["shape"], where + ".shape");
  const Vec2 c = P.Point(P.Require(n, where, "center"), where + ".center");
  const YAML::Node sz = P.Require(n, where, "size");
  const Vec2 size = P.Point(sz, where + ".size");
  if (size.x <= 0 || size.y <= 0) P.Fail(sz, where + ".size: both extents must be > 0");
  b.pose = {c.x, c.y, Angle::Degrees(P.NumberOr(n, "heading_deg", where, 0.0)).radians()};
  b.length_m = size.x;
  b.width_m = size.y;
  b.height_m = P.PositiveOr(n, "height", where, 0.5);
  if (n["color"]) b.color = P.Color(n["color"], where + ".color");
  if (n["appear_at_s"]) {
    b.appear_s = P.Number(n["appear_at_s"], where + ".appear_at_s");
    if (b.appear_s < 0) P.Fail(n["appear_at_s"], where + ".appear_at_s: must be >= 0");
  }
  Vec2 corners[4];
  b.Footprint().Corners(corners);
  for (int k = 0; k < 4; ++k) {
    Wall e;
    e.segment = {corners[k], corners[(k + 1) % 4]};
    e.height_m = b.height_m;
    e.color = b.color;
    e.appear_s = b.appear_s;
    e.box = static_cast<int>(w.boxes.size());
    w.walls.push_back(e);
  }
  w.boxes.push_back(b);
}

void ParseBoxes(const Parser& P, const YAML::Node& root, World& w) {
  const auto boxes = P.Sequence(root, "boxes");
  if (!boxes) return;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    ParseBox(P, boxes[i], "boxes[" + std::to_string(i) + "]", w);
  }
}

/// The wall a landmark is painted on: the one through its centre, or, for a landmark flanking
/// a door, the wall piece under its first circle.
int LandmarkWall(const Parser& P, const YAML::Node& n, const std::string& where, const World& w,
                 const Landmark& lm, Vec2 f) {
  const int wi = WallThrough(w.walls, lm.center);
  if (wi >= 0) return wi;
  // A landmark may flank a door: then each circle lies on a wall piece beside the gap.
  const Vec2 side{-f.y * lm.spacing_m / 2, f.x * lm.spacing_m / 2};
  const int a = WallThrough(w.walls, lm.center + side);
  const int b = WallThrough(w.walls, lm.center - side);
  if (a < 0 || b < 0) {
    P.Fail(n["at"], where + ".at: no wall passes through this point (nor through both " +
                        "circles, as for a landmark flanking a door)");
  }
  return a;
}

/// One landmark: painted on a wall face.
void ParseLandmark(const Parser& P, const YAML::Node& n, const std::string& where, World& w) {
  P.CheckKeys(n, where, {"at", "facing_deg", "radius", "spacing", "height", "color"});
  Landmark lm;
  lm.center = P.Point(P.Require(n, where, "at"), where + ".at");
  const double facing =
      Angle::Degrees(P.Number(P.Require(n, where, "facing_deg"), where + ".facing_deg")).radians();
  lm.radius_m = P.PositiveOr(n, "radius", where, 0.1);
  lm.spacing_m = P.PositiveOr(n, "spacing", where, 0.3);
  lm.height_m = P.PositiveOr(n, "height", where, 1.0);
  if (n["color"]) lm.color = P.Color(n["color"], where + ".color");
  if (lm.spacing_m < 2 * lm.radius_m) {
    P.Fail(n, where + ": spacing must be at least twice the radius (circles overlap)");
  }
  const Vec2 f = UnitFromAngle(facing);
  const int wi = LandmarkWall(P, n, where, w, lm, f);
  const Vec2 normal = FaceNormal(w.walls[static_cast<std::size_t>(wi)].segment, f);
  if (Dot(normal, f) < std::cos(Angle::Degrees(30).radians())) {
    P.Fail(n["facing_deg"], where + ".facing_deg: must point away from its wall (within 30 deg)");
  }
  lm.facing = normal;
  const double wall_h = w.walls[static_cast<std::size_t>(wi)].height_m;
  if (lm.height_m + lm.radius_m > wall_h || lm.height_m - lm.radius_m < 0) {
    P.Fail(n, where + ": the circles do not fit on the wall's height");
  }
  w.landmarks.push_back(lm);
}

void ParseLandmarks(const Parser& P, const YAML::Node& root, World& w) {
  const auto lms = P.Sequence(root, "landmarks");
  if (!lms) return;
  for (std::size_t i = 0; i < lms.size(); ++i) {
    ParseLandmark(P, lms[i], "landmarks[" + std::to_string(i) + "]", w);
  }
}

/// A floor distractor: a coloured patch on the floor.
void ParseFloorPatch(const Parser& P, const YAML::Node& n, const std::string& where, World& w) {
  P.CheckKeys(n, where, {"shape", "center", "size", "heading_deg", "color"});
  FloorPatch f;
  const Vec2 c = P.Point(P.Require(n, where, "center"), where + ".center");
  const Vec2 size = P.Point(P.Require(n, where, "size"), where + ".size");
  if (size.x <= 0 || size.y <= 0) P.Fail(n["size"], where + ".size: both extents must be > 0");
  f.pose = {c.x, c.y, Angle::Degrees(P.NumberOr(n, "heading_deg", where, 0.0)).radians()};
  f.length_m = size.x;
  f.width_m = size.y;
  if (n["color"]) f.color = P.Color(n["color"], where + ".color");
  w.floor_patches.push_back(f);
}

/// A wall distractor (decal): a circle or a rectangle painted on a wall face.
void ParseDecal(const Parser& P, const YAML::Node& n, const std::string& where,
                const std::string& shape, World& w) {
  P.CheckKeys(n, where, {"shape", "at", "facing_deg", "radius", "size", "height", "color"});
  WallDecal d;
  d.shape = shape == "circle" ? WallDecal::Shape::kCircle : WallDecal::Shape::kRectangle;
  d.center = P.Point(P.Require(n, where, "at"), where + ".at");
  const double facing =
      Angle::Degrees(P.Number(P.Require(n, where, "facing_deg"), where + ".facing_deg")).radians();
  d.height_m = P.PositiveOr(n, "height", where, 1.0);
  if (d.shape == WallDecal::Shape::kCircle) {
    d.radius_m = P.PositiveOr(n, "radius", where, 0.1);
  } else {
    const Vec2 size = P.Point(P.Require(n, where, "size"), where + ".size");
    if (size.x <= 0 || size.y <= 0) P.Fail(n["size"], where + ".size: both extents must be > 0");
    d.width_m = size.x;
    d.tall_m = size.y;
  }
  if (n["color"]) d.color = P.Color(n["color"], where + ".color");
  const int wi = WallThrough(w.walls, d.center);
  if (wi < 0) P.Fail(n["at"], where + ".at: no wall passes through this point");
  d.facing = FaceNormal(w.walls[static_cast<std::size_t>(wi)].segment, UnitFromAngle(facing));
  w.decals.push_back(d);
}

/// Distractors: blue shapes that are not the landmark (on walls, or patches on the floor).
void ParseDistractors(const Parser& P, const YAML::Node& root, World& w) {
  const auto ds = P.Sequence(root, "distractors");
  if (!ds) return;
  for (std::size_t i = 0; i < ds.size(); ++i) {
    const std::string where = "distractors[" + std::to_string(i) + "]";
    const YAML::Node n = ds[i];
    const std::string shape = P.String(P.Require(n, where, "shape"), where + ".shape");
    if (shape == "floor") {
      ParseFloorPatch(P, n, where, w);
      continue;
    }
    if (shape != "circle" && shape != "rectangle") {
      P.Fail(n["shape"], where + ".shape: expected circle, rectangle or floor");
    }
    ParseDecal(P, n, where, shape, w);
  }
}

void ParseMap(const Parser& P, const YAML::Node& root, World& w) {
  const auto m = root["map"];
  if (!m) return;
  std::filesystem::path p = P.String(m, "map");
  if (p.is_relative()) p = P.base() / p;
  if (!std::filesystem::exists(p)) P.Fail(m, "map: file '" + p.string() + "' is missing");
  w.grid = std::make_shared<OccupancyGrid>(LoadRosMap(p));
}

/// Rejects a robot start that overlaps a wall or box present at t = 0, the map, or a robot
/// already placed.
void CheckRobotStart(const Parser& P, const YAML::Node& pose, const std::string& where,
                     const World& w, const RobotSpec& r) {
  const OrientedBox fp{r.start, kP3atLength_m / 2, kP3atWidth_m / 2};
  for (const Wall& wall : w.walls) {
    if (wall.appear_s <= 0.0 && fp.IntersectsSegment(wall.segment)) {
      P.Fail(pose, where + ".pose: the robot's start overlaps a wall or box");
    }
  }
  if (w.grid && w.grid->Collides(fp))
    P.Fail(pose, where + ".pose: the robot's start overlaps the map");
  for (std::size_t k = 0; k < w.robots.size(); ++k) {
    const OrientedBox other{w.robots[k].start, kP3atLength_m / 2, kP3atWidth_m / 2};
    if (fp.Intersects(other)) {
      P.Fail(pose, where + ".pose: the robot's start overlaps robot '" + w.robots[k].name + "'");
    }
  }
}

RobotSpec ParseRobot(const Parser& P, const YAML::Node& n, std::size_t i,
                     std::set<std::string>& names, const World& w) {
  const std::string where = "robots[" + std::to_string(i) + "]";
  P.CheckKeys(n, where, {"name", "model", "pose"});
  RobotSpec r;
  r.name = n["name"] ? P.String(n["name"], where + ".name") : "r" + std::to_string(i);
  if (!names.insert(r.name).second) P.Fail(n, where + ": duplicate robot name '" + r.name + "'");
  r.model = n["model"] ? P.String(n["model"], where + ".model") : "p3at";
  if (r.model != "p3at")
    P.Fail(n["model"], where + ".model: unknown model '" + r.model + "' (known: p3at)");
  const YAML::Node pose = P.Require(n, where, "pose");
  if (!pose.IsSequence() || pose.size() != 3)
    P.Fail(pose, where + ".pose: expected [x, y, heading_deg]");
  r.start = {P.Number(pose[0], where + ".pose"), P.Number(pose[1], where + ".pose"),
             Angle::Degrees(P.Number(pose[2], where + ".pose")).radians()};
  CheckRobotStart(P, pose, where, w, r);
  return r;
}

/// Robots, parsed last, so that their start can be checked against everything else.
void ParseRobots(const Parser& P, const YAML::Node& root, World& w) {
  const auto robots = P.Sequence(root, "robots");
  if (!robots) return;
  std::set<std::string> names;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    w.robots.push_back(ParseRobot(P, robots[i], i, names, w));
  }
}

YAML::Node LoadRoot(const Parser& P, std::string_view yaml) {
  Preflight(P, yaml);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::ParserException& e) {
    P.Fail(e.mark, "YAML syntax: " + e.msg);
  } catch (const YAML::Exception& e) {
    P.Fail(e.mark, std::string("YAML: ") + e.what());
  }
  if (!root || root.IsNull()) throw InputError(P.file() + ": empty world file");
  return root;
}

/// The world's name, size and floor colour.
void ParseHeader(const Parser& P, const YAML::Node& root, World& w) {
  if (root["floor_color"]) w.floor_color = P.Color(root["floor_color"], "floor_color");
  w.name = root["name"] ? P.String(root["name"], "name")
                        : std::filesystem::path(P.file()).stem().string();
  w.size_m = P.Point(P.Require(root, "world", "size"), "size");
  if (w.size_m.x <= 0 || w.size_m.y <= 0) P.Fail(root["size"], "size: both extents must be > 0");
  if (w.size_m.x * w.size_m.y > 1e8) P.Fail(root["size"], "size: larger than 10 km x 10 km");
}

}  // namespace

World ParseWorldYaml(std::string_view yaml, const std::string& filename,
                     const std::filesystem::path& base_dir) {
  const Parser P(filename, base_dir);
  const YAML::Node root = LoadRoot(P, yaml);
  P.CheckKeys(root, "world",
              {"name", "size", "walls", "polygons", "doors", "boxes", "landmarks", "distractors",
               "robots", "map", "floor_color"});
  World w;
  w.source = filename;
  ParseHeader(P, root, w);
  ParseWalls(P, root, w);
  ParsePolygons(P, root, w);
  ParseDoors(P, root, w);  // doors cut gaps in the walls and polygons above
  ParseBoxes(P, root, w);
  ParseLandmarks(P, root, w);
  ParseDistractors(P, root, w);
  ParseMap(P, root, w);
  ParseRobots(P, root, w);
  return w;
}

namespace {

std::string ReadWorldFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open world file");
  std::stringstream ss;
  ss << in.rdbuf();
  if (ss.str().size() > (16u << 20)) throw InputError(path + ": world file larger than 16 MiB");
  return ss.str();
}

}  // namespace

std::string WorldYamlFor(const std::string& spec) {
  if (spec.ends_with(".map")) return AriaMapYamlFor(spec);
  if (std::optional<std::string> yaml = GeneratedWorldYaml(spec)) return *yaml;
  return ReadWorldFile(spec);
}

World LoadWorld(const std::string& spec) {
  if (spec.ends_with(".map")) return LoadAriaMapWorld(spec);
  const std::optional<std::string> generated = GeneratedWorldYaml(spec);
  const std::string yaml = generated ? *generated : ReadWorldFile(spec);
  const std::filesystem::path base =
      generated ? std::filesystem::current_path() : std::filesystem::path(spec).parent_path();
  World w = ParseWorldYaml(yaml, spec, base.empty() ? "." : base);
  w.source = spec;
  return w;
}

}  // namespace sv
