#include "sonarvision/sim/aria_map.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

#include "sonarvision/core/error.h"

namespace sv {
namespace {

constexpr double kMarginM = 1.0;
constexpr double kMaxAbsMm = 1e7;  // 10 km from the map's origin

/// Reads lines one by one, with their number, and throws located errors.
class MapReader {
 public:
  MapReader(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}

  bool Next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++line_;
    return true;
  }
  int line() const { return line_; }
  [[noreturn]] void Fail(const std::string& where, const std::string& msg) const {
    throw InputError(file_ + ":" + std::to_string(line_) + ": " + where + ": " + msg);
  }

 private:
  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0;
  int line_ = 0;
};

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

/// Splits on blanks; "..." is one token (quotes removed). An unclosed quote is an error.
std::vector<std::string> Tokens(const MapReader& R, std::string_view s, const std::string& where) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] == ' ' || s[i] == '\t') {
      ++i;
    } else if (s[i] == '"') {
      const std::size_t end = s.find('"', i + 1);
      if (end == std::string_view::npos) R.Fail(where, "unclosed quote");
      out.emplace_back(s.substr(i + 1, end - i - 1));
      i = end + 1;
    } else {
      std::size_t end = i;
      while (end < s.size() && s[end] != ' ' && s[end] != '\t') ++end;
      out.emplace_back(s.substr(i, end - i));
      i = end;
    }
  }
  return out;
}

/// A coordinate in mm, finite and within 10 km; false if `tok` is not one.
bool ParseMm(std::string_view tok, double& v) {
  const char* end = tok.data() + tok.size();
  const auto r = std::from_chars(tok.data(), end, v);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(v) && std::abs(v) <= kMaxAbsMm;
}

/// Exactly `n` numbers (mm) on a data line of `section`.
void Numbers(const MapReader& R, std::string_view line, const std::string& section, int n,
             double* out) {
  int k = 0;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size()) break;
    std::size_t end = i;
    while (end < line.size() && line[end] != ' ' && line[end] != '\t') ++end;
    if (k >= n || !ParseMm(line.substr(i, end - i), out[k])) {
      R.Fail(section, "expected " + std::to_string(n) + " numbers (mm), got '" +
                          std::string(line.substr(0, 60)) + "'");
    }
    ++k;
    i = end;
  }
  if (k != n) {
    R.Fail(section, "expected " + std::to_string(n) + " numbers (mm), got " + std::to_string(k));
  }
}

double Mm(const MapReader& R, const std::string& tok, const std::string& where) {
  double v;
  if (!ParseMm(tok, v)) R.Fail(where, "expected a number (mm), got '" + tok.substr(0, 40) + "'");
  return v;
}

/// `Cairn: Type x y th "desc" icon "label" [x1 y1 x2 y2]`.
AriaCairn ParseCairn(const MapReader& R, std::string_view rest) {
  const std::vector<std::string> t = Tokens(R, rest, "Cairn");
  if (t.size() != 7 && t.size() != 11) {
    R.Fail("Cairn",
           "expected 'Type x y heading \"description\" icon \"label\"' and optionally "
           "'x1 y1 x2 y2', got " +
               std::to_string(t.size()) + " fields");
  }
  AriaCairn c;
  c.type = t[0];
  c.line = R.line();
  const std::string where = "Cairn " + c.type.substr(0, 40);
  c.pose = {Mm(R, t[1], where + " x") / 1000, Mm(R, t[2], where + " y") / 1000,
            Mm(R, t[3], where + " heading") * M_PI / 180};
  c.label = t[6];
  if (t.size() == 11) {
    c.has_extent = true;
    c.from_m = {Mm(R, t[7], where + " x1") / 1000, Mm(R, t[8], where + " y1") / 1000};
    c.to_m = {Mm(R, t[9], where + " x2") / 1000, Mm(R, t[10], where + " y2") / 1000};
  }
  const bool needs_extent = c.type == "ForbiddenLine" || c.type == "Sim.BoxObstacle";
  if (needs_extent && !c.has_extent) R.Fail(where, "expected the 4 numbers x1 y1 x2 y2 (mm)");
  return c;
}

enum class Section { kHeader, kLines, kData };

/// One header line (`Key: value`) of the map.
void ParseHeaderLine(const MapReader& R, std::string_view line, AriaMap& m) {
  const std::size_t colon = line.find(':');
  if (colon == std::string_view::npos) {
    R.Fail("header",
           "expected 'Key: value' or LINES/DATA, got '" + std::string(line.substr(0, 60)) + "'");
  }
  const std::string key(Trim(line.substr(0, colon)));
  const std::string_view rest = Trim(line.substr(colon + 1));
  if (key == "Cairn") {
    m.cairns.push_back(ParseCairn(R, rest));
  } else if (key == "MapInfo") {
    m.map_infos.emplace_back(rest);
  } else if (key == "Resolution") {
    double r;
    if (!ParseMm(rest, r) || !(r > 0)) R.Fail("Resolution", "expected a number of mm > 0");
    m.resolution_m = std::clamp(r, 20.0, 1000.0) / 1000;
  } else if (key == "NumPoints" || key == "NumLines") {
    double n;
    if (!ParseMm(rest, n) || n < 0) R.Fail(key, "expected a count >= 0");
  }
  // MinPos, MaxPos, LineMinPos, LineMaxPos, Sources, ...: the bounds are recomputed from the
  // content, the rest is not used.
}

void CheckHeader(MapReader& R, std::string_view first) {
  if (!Trim(first).starts_with("2D-Map")) {
    R.Fail("header", "not an ARIA map (the first line must be '2D-Map')");
  }
}

void NoteUnusedCairns(AriaMap& m) {
  static const char* kUsed[] = {
      "Dock", "Home", "RobotHome", "Goal", "GoalWithHeading", "ForbiddenLine", "Sim.BoxObstacle"};
  for (const AriaCairn& c : m.cairns) {
    if (std::find(std::begin(kUsed), std::end(kUsed), c.type) == std::end(kUsed)) {
      m.notes.push_back("line " + std::to_string(c.line) + ": Cairn " + c.type +
                        " kept but not used by the simulator");
    }
  }
}

}  // namespace

AriaMap ParseAriaMap(std::string_view text, const std::string& filename) {
  MapReader R(text, filename);
  AriaMap m;
  std::string_view line;
  if (!R.Next(line)) throw InputError(filename + ": empty map file");
  CheckHeader(R, line);
  Section section = Section::kHeader;
  double v[4];
  while (R.Next(line)) {
    const std::string_view t = Trim(line);
    if (t.empty()) continue;
    if (t == "LINES") {
      section = Section::kLines;
    } else if (t == "DATA") {
      section = Section::kData;
    } else if (section == Section::kLines) {
      Numbers(R, t, "LINES", 4, v);
      m.lines_m.push_back({{v[0] / 1000, v[1] / 1000}, {v[2] / 1000, v[3] / 1000}});
    } else if (section == Section::kData) {
      Numbers(R, t, "DATA", 2, v);
      m.points_m.push_back({v[0] / 1000, v[1] / 1000});
    } else {
      ParseHeaderLine(R, t, m);
    }
  }
  NoteUnusedCairns(m);
  return m;
}

AriaPlacement PlaceAriaMap(const AriaMap& map) {
  Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
  auto grow = [&](Vec2 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  };
  for (const Segment& s : map.lines_m) {
    grow(s.a);
    grow(s.b);
  }
  for (const Vec2& p : map.points_m) grow(p);
  for (const AriaCairn& c : map.cairns) {
    grow(c.pose.position());
    if (c.has_extent) {
      grow(c.from_m);
      grow(c.to_m);
    }
  }
  if (lo.x > hi.x) lo = hi = {0, 0};  // an empty map
  const Vec2 offset{kMarginM - lo.x, kMarginM - lo.y};
  return {offset, {hi.x - lo.x + 2 * kMarginM, hi.y - lo.y + 2 * kMarginM}};
}

namespace {

/// A Sim.BoxObstacle cairn as a box: centred between its corners, turned by its heading.
Box BoxOf(const AriaCairn& c, Vec2 offset) {
  Box b;
  const Vec2 mid = (c.from_m + c.to_m) * 0.5 + offset;
  b.pose = {mid.x, mid.y, c.pose.heading_rad};
  b.length_m = std::max(std::abs(c.to_m.x - c.from_m.x), 0.01);
  b.width_m = std::max(std::abs(c.to_m.y - c.from_m.y), 0.01);
  return b;
}

const AriaCairn* StartCairn(const AriaMap& map) {
  for (const char* type : {"Dock", "Home", "RobotHome"}) {
    for (const AriaCairn& c : map.cairns) {
      if (c.type == type) return &c;
    }
  }
  return nullptr;
}

/// The DATA points as occupied cells of a grid covering the world at the map's resolution.
std::shared_ptr<OccupancyGrid> PointGrid(const AriaMap& map, const AriaPlacement& at) {
  const double res = map.resolution_m;
  const double cells = std::ceil(at.size_m.x / res) * std::ceil(at.size_m.y / res);
  if (cells > 256e6) {
    throw InputError("DATA: a " + std::to_string(at.size_m.x) + " x " +
                     std::to_string(at.size_m.y) + " m map at " + std::to_string(res) +
                     " m cells is more than 256 M cells (raise Resolution)");
  }
  auto grid = std::make_shared<OccupancyGrid>(static_cast<int>(std::ceil(at.size_m.x / res)),
                                              static_cast<int>(std::ceil(at.size_m.y / res)), res,
                                              Vec2{0, 0});
  for (const Vec2& p : map.points_m) {
    const Vec2 q = p + at.offset_m;
    grid->Set(static_cast<int>(std::floor(q.x / res)), static_cast<int>(std::floor(q.y / res)),
              true);
  }
  return grid;
}

}  // namespace

World AriaMapToWorld(const AriaMap& map, const std::string& name) {
  const AriaPlacement at = PlaceAriaMap(map);
  World w;
  w.name = name;
  w.size_m = at.size_m;
  for (const Segment& s : map.lines_m) {
    if (s.Length() < 1e-6) continue;  // a point drawn as a line: nothing to stand on
    Wall wall;
    wall.segment = {s.a + at.offset_m, s.b + at.offset_m};
    w.walls.push_back(wall);
  }
  for (const AriaCairn& c : map.cairns) {
    if (c.type != "Sim.BoxObstacle") continue;
    w.boxes.push_back(BoxOf(c, at.offset_m));
    const Box& b = w.boxes.back();
    Vec2 corners[4];
    b.Footprint().Corners(corners);
    for (int k = 0; k < 4; ++k) {
      Wall wall;
      wall.segment = {corners[k], corners[(k + 1) % 4]};
      wall.height_m = b.height_m;
      wall.color = b.color;
      wall.box = static_cast<int>(w.boxes.size() - 1);
      w.walls.push_back(wall);
    }
  }
  if (!map.points_m.empty()) w.grid = PointGrid(map, at);
  if (const AriaCairn* start = StartCairn(map)) {
    RobotSpec r;
    r.name = "r0";
    r.start = {start->pose.x_m + at.offset_m.x, start->pose.y_m + at.offset_m.y,
               start->pose.heading_rad};
    w.robots.push_back(r);
  }
  return w;
}

std::vector<NamedPose> AriaGoals(const AriaMap& map) {
  const AriaPlacement at = PlaceAriaMap(map);
  std::vector<NamedPose> out;
  for (const AriaCairn& c : map.cairns) {
    if (c.type != "Goal" && c.type != "GoalWithHeading") continue;
    out.push_back(
        {c.label, {c.pose.x_m + at.offset_m.x, c.pose.y_m + at.offset_m.y, c.pose.heading_rad}});
  }
  return out;
}

std::vector<Segment> AriaForbiddenLines(const AriaMap& map) {
  const AriaPlacement at = PlaceAriaMap(map);
  std::vector<Segment> out;
  for (const AriaCairn& c : map.cairns) {
    if (c.type == "ForbiddenLine") out.push_back({c.from_m + at.offset_m, c.to_m + at.offset_m});
  }
  return out;
}

std::string AriaMapToYaml(const AriaMap& map, const std::string& name) {
  const World w = AriaMapToWorld(map, name);
  std::ostringstream y;
  y.precision(10);
  y << "# from an ARIA map; " << map.points_m.size()
    << " DATA points are not expressible here (LoadWorld rasterises them)\n";
  for (const std::string& note : map.notes) y << "# " << note << "\n";
  y << "name: \"" << name << "\"\nsize: [" << w.size_m.x << ", " << w.size_m.y << "]\nwalls:\n";
  for (const Wall& wall : w.walls) {
    if (wall.box >= 0) continue;
    y << "  - {from: [" << wall.segment.a.x << ", " << wall.segment.a.y << "], to: ["
      << wall.segment.b.x << ", " << wall.segment.b.y << "]}\n";
  }
  y << "boxes:\n";
  for (const Box& b : w.boxes) {
    y << "  - {center: [" << b.pose.x_m << ", " << b.pose.y_m
      << "], heading_deg: " << b.pose.heading_rad * 180 / M_PI << ", size: [" << b.length_m << ", "
      << b.width_m << "], height: " << b.height_m << "}\n";
  }
  y << "robots:\n";
  for (const RobotSpec& r : w.robots) {
    y << "  - {name: " << r.name << ", pose: [" << r.start.x_m << ", " << r.start.y_m << ", "
      << r.start.heading_rad * 180 / M_PI << "]}\n";
  }
  return y.str();
}

namespace {

std::string ReadMapFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open map file");
  std::stringstream ss;
  ss << in.rdbuf();
  if (ss.str().size() > (16u << 20)) throw InputError(path + ": map file larger than 16 MiB");
  return ss.str();
}

std::string StemOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  if (base.size() > 4 && base.ends_with(".map")) base.resize(base.size() - 4);
  return base;
}

}  // namespace

World LoadAriaMapWorld(const std::string& path) {
  World w;
  try {
    w = AriaMapToWorld(ParseAriaMap(ReadMapFile(path), path), StemOf(path));
  } catch (const InputError& e) {
    const std::string msg = e.what();
    if (msg.starts_with(path)) throw;
    throw InputError(path + ": " + msg);
  }
  w.source = path;
  return w;
}

std::string AriaMapYamlFor(const std::string& path) {
  return AriaMapToYaml(ParseAriaMap(ReadMapFile(path), path), StemOf(path));
}

}  // namespace sv
