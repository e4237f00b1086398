#include "sonarvision/fusion/profile.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "sonarvision/core/data_dir.h"
#include "sonarvision/core/error.h"

namespace sv {
namespace {

// ---- values as text ----

std::string FormatDouble(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, end);
  // Always a number YAML and JSON read back as one: "1" for 1.0 is fine for both.
  return s;
}

double ParseDouble(const std::string& text) {
  double v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;
  const auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e || b == e)
    throw InputError("expected a number, got '" + text + "'");
  if (!std::isfinite(v)) throw InputError("must be a finite number, got '" + text + "'");
  return v;
}

int ParseInt(const std::string& text) {
  int v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;
  const auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e || b == e)
    throw InputError("expected an integer, got '" + text + "'");
  return v;
}

bool ParseBool(const std::string& text) {
  if (text == "true") return true;
  if (text == "false") return false;
  throw InputError("expected true or false, got '" + text + "'");
}

// "[104, 114, 120]" or "104,114,120".
std::array<int, 3> ParseBgr(std::string text) {
  if (!text.empty() && text.front() == '[' && text.back() == ']')
    text = text.substr(1, text.size() - 2);
  std::array<int, 3> out{};
  std::stringstream ss(text);
  std::string item;
  std::size_t n = 0;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    if (n == 3) throw InputError("expected three channels B, G, R");
    out[n++] = ParseInt(item);
  }
  if (n != 3) throw InputError("expected three channels B, G, R");
  for (int c : out)
    if (c < 0 || c > 255) throw InputError("each channel must be in [0, 255]");
  return out;
}

// ---- ranges ----

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  void Check(double v) const {
    const bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (ok) return;
    if (std::isinf(hi))
      throw InputError(std::string("must be ") + (lo_open ? "> " : ">= ") + FormatDouble(lo));
    throw InputError("must be in " + std::string(lo_open ? "(" : "[") + FormatDouble(lo) + ", " +
                     FormatDouble(hi) + (hi_open ? ")" : "]"));
  }
};
Range AtLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
Range Above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }
Range Within(double lo, double hi) { return {lo, hi, false, false}; }
Range WithinOpen(double lo, double hi) { return {lo, hi, false, true}; }
Range Positive() { return Above(0); }
Range NonNegative() { return AtLeast(0); }

// ---- the field table ----

using P = ControllerProfile;
using Bgr3 = std::array<int, 3>;
template <typename T>
using Access = T& (*)(P&);

ProfileField Num(std::string key, Access<double> at, Range r, std::string doc) {
  ProfileField f{std::move(key), std::move(doc), false, {}, {}};
  f.get = [at](const P& p) { return FormatDouble(at(const_cast<P&>(p))); };
  f.set = [at, r](P& p, const std::string& t) {
    const double v = ParseDouble(t);
    r.Check(v);
    at(p) = v;
  };
  return f;
}

ProfileField Int(std::string key, Access<int> at, Range r, std::string doc) {
  ProfileField f{std::move(key), std::move(doc), false, {}, {}};
  f.get = [at](const P& p) { return std::to_string(at(const_cast<P&>(p))); };
  f.set = [at, r](P& p, const std::string& t) {
    const int v = ParseInt(t);
    r.Check(v);
    at(p) = v;
  };
  return f;
}

ProfileField Bool(std::string key, Access<bool> at, std::string doc) {
  ProfileField f{std::move(key), std::move(doc), false, {}, {}};
  f.get = [at](const P& p) { return std::string(at(const_cast<P&>(p)) ? "true" : "false"); };
  f.set = [at](P& p, const std::string& t) { at(p) = ParseBool(t); };
  return f;
}

// A Duration written in seconds (rounded to the nanosecond).
ProfileField Seconds(std::string key, Access<Duration> at, Range r, std::string doc) {
  ProfileField f{std::move(key), std::move(doc), false, {}, {}};
  f.get = [at](const P& p) { return FormatDouble(ToSeconds(at(const_cast<P&>(p)))); };
  f.set = [at, r](P& p, const std::string& t) {
    const double v = ParseDouble(t);
    r.Check(v);
    at(p) = Duration(std::llround(v * 1e9));
  };
  return f;
}

ProfileField Bgr(std::string key, Access<std::array<int, 3>> at, std::string doc) {
  ProfileField f{std::move(key), std::move(doc), false, {}, {}};
  f.get = [at](const P& p) {
    const auto& c = at(const_cast<P&>(p));
    return "[" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) +
           "]";
  };
  f.set = [at](P& p, const std::string& t) { at(p) = ParseBgr(t); };
  return f;
}

#define SV_AT(type, expr) +[](P& p) -> type& { return p.expr; }

void AddVisionFields(std::vector<ProfileField>* out) {
  auto& o = *out;
  o.push_back(Bool("vision.predict", SV_AT(bool, vision.predict),
                   "A moves the last detection by odometry while the landmark is not seen "
                   "(false: only what each frame shows, as in the paper)"));
  o.push_back(Num("vision.hold_s", SV_AT(double, vision.hold_s), NonNegative(),
                  "longest prediction after the last detection (s)"));
  o.push_back(Num("vision.min_depth_m", SV_AT(double, vision.min_depth_m), Positive(),
                  "a predicted landmark nearer than this is dropped (m)"));
  o.push_back(Num("vision.landmark_spacing_m", SV_AT(double, vision.landmark_spacing_m), Positive(),
                  "the landmark's circles' spacing, centre to centre (m)"));
  o.push_back(Num("vision.landmark_radius_m", SV_AT(double, vision.landmark_radius_m), Positive(),
                  "the circles' radius: a lone circle's depth from its size (m)"));
  const std::string d = "vision.detector.";
  o.push_back(Int(d + "h_min", SV_AT(int, vision.detector.h_min), Within(0, 180),
                  "blue's lowest hue (OpenCV 8-bit HSV, 0..180)"));
  o.push_back(
      Int(d + "h_max", SV_AT(int, vision.detector.h_max), Within(0, 180), "blue's highest hue"));
  o.push_back(
      Int(d + "s_min", SV_AT(int, vision.detector.s_min), Within(0, 255), "lowest saturation"));
  o.push_back(Int(d + "v_min", SV_AT(int, vision.detector.v_min), Within(0, 255), "lowest value"));
  o.push_back(Int(d + "v_max", SV_AT(int, vision.detector.v_max), Within(0, 255), "highest value"));
  o.push_back(Num(d + "vanishing_row", SV_AT(double, vision.detector.vanishing_row), {},
                  "the search band's reference row (px; < 0: the image's middle row)"));
  o.push_back(Num(d + "band_above_px", SV_AT(double, vision.detector.band_above_px), NonNegative(),
                  "rows searched above the vanishing row (px)"));
  o.push_back(Num(d + "band_below_px", SV_AT(double, vision.detector.band_below_px), NonNegative(),
                  "rows searched below it (px)"));
  o.push_back(Num(d + "min_shape_ratio", SV_AT(double, vision.detector.min_shape_ratio),
                  Within(0, 1), "a circle's bounding box ratio, the paper's eq. (1)"));
  o.push_back(Int(d + "min_pixels", SV_AT(int, vision.detector.min_pixels), AtLeast(1),
                  "a circle's fewest pixels (sets the detection distance)"));
  o.push_back(Int(d + "max_pixels", SV_AT(int, vision.detector.max_pixels), AtLeast(1),
                  "a circle's most pixels"));
  o.push_back(Num(d + "min_fill", SV_AT(double, vision.detector.min_fill), Within(0, 1),
                  "lowest share of its box a circle fills"));
  o.push_back(Num(d + "max_fill", SV_AT(double, vision.detector.max_fill), Within(0, 1.0001),
                  "highest share"));
  o.push_back(Num(d + "max_radius_ratio", SV_AT(double, vision.detector.max_radius_ratio),
                  AtLeast(1), "the pair: the larger radius over the smaller, at most"));
  o.push_back(Num(d + "max_dy_over_radius", SV_AT(double, vision.detector.max_dy_over_radius),
                  NonNegative(), "the pair: row difference over the radius, at most"));
  o.push_back(Num(d + "min_spacing_over_radius",
                  SV_AT(double, vision.detector.min_spacing_over_radius), NonNegative(),
                  "the pair: spacing over the radius, at least"));
  o.push_back(Num(d + "max_spacing_over_radius",
                  SV_AT(double, vision.detector.max_spacing_over_radius), NonNegative(),
                  "the pair: spacing over the radius, at most"));
  for (auto& f : o) f.input = true;
  const std::string s = "vision.floor_scan.";
  o.push_back(Bool(s + "enabled", SV_AT(bool, vision.floor_scan.enabled),
                   "A's visual sonar: the feet of walls, jambs and pillars in each frame"));
  o.push_back(Bgr(s + "floor_bgr", SV_AT(Bgr3, vision.floor_scan.floor_bgr),
                  "the floor's colour, [B, G, R] (`landmark floor FRAME` prints a frame's)"));
  o.push_back(Num(s + "min_gain", SV_AT(double, vision.floor_scan.min_gain), Positive(),
                  "the floor's darkest shading, as a gain on floor_bgr"));
  o.push_back(Num(s + "max_gain", SV_AT(double, vision.floor_scan.max_gain), Positive(),
                  "the floor's brightest shading"));
  o.push_back(Int(s + "tolerance", SV_AT(int, vision.floor_scan.tolerance), NonNegative(),
                  "grey levels either side of the shaded colour"));
  o.push_back(Int(s + "column_step_px", SV_AT(int, vision.floor_scan.column_step_px), AtLeast(1),
                  "scan every this many columns (px)"));
  o.push_back(Int(s + "min_run_px", SV_AT(int, vision.floor_scan.min_run_px), AtLeast(1),
                  "consecutive non-floor pixels that make a foot (px)"));
  o.push_back(Num(s + "max_range_m", SV_AT(double, vision.floor_scan.max_range_m), Positive(),
                  "the scan's reach (m)"));
  o.push_back(Bool(s + "learn_floor", SV_AT(bool, vision.floor_scan.learn_floor),
                   "learn the floor from each frame's nearest floor instead of floor_bgr and "
                   "the gains (a webcam: exposure, white balance, shadows)"));
  o.push_back(Int(s + "learn_rows_px", SV_AT(int, vision.floor_scan.learn_rows_px), AtLeast(1),
                  "learn_floor: the bottom rows the floor is learned from (px)"));
  o.push_back(Num(s + "chroma_tolerance", SV_AT(double, vision.floor_scan.chroma_tolerance),
                  NonNegative(),
                  "learn_floor: the blue and red shares' summed difference a floor pixel keeps"));
  o.push_back(Num(s + "min_brightness", SV_AT(double, vision.floor_scan.min_brightness), Positive(),
                  "learn_floor: the darkest floor (a shadow), as a share of the lit floor"));
  o.push_back(Num(s + "max_brightness", SV_AT(double, vision.floor_scan.max_brightness), Positive(),
                  "learn_floor: the brightest floor, as a share of the lit floor"));
}

void AddSonarAndFusionFields(std::vector<ProfileField>* out) {
  auto& o = *out;
  const std::size_t first = o.size();
  o.push_back(Int("sonar.window", SV_AT(int, sonar.filter.window), Within(1, 1000),
                  "B's no-echo filter: the minimum of this many readings (the paper: 5)"));
  o.push_back(Seconds("sonar.max_reading_age_s", SV_AT(Duration, sonar.max_reading_age), Positive(),
                      "a transducer whose newest reading is older is invalid (s)"));
  o.push_back(Seconds("fusion.max_range_age_s", SV_AT(Duration, fusion.max_range_age), Positive(),
                      "C takes B's fix as missing when older than this (s)"));
  o.push_back(Seconds("fusion.max_landmark_age_s", SV_AT(Duration, fusion.max_landmark_age),
                      Positive(), "C takes A's fix as missing when older than this (s)"));
  o.push_back(Num("fusion.range_norm_m", SV_AT(double, fusion.encoding.range_norm_m), Positive(),
                  "input encoding: ranges are divided by this (the sonar's reach, m)"));
  o.push_back(Num("fusion.max_abs_uv", SV_AT(double, fusion.encoding.max_abs_uv), Positive(),
                  "input encoding: the circles' image coordinates are clamped to this"));
  for (std::size_t i = first; i < o.size(); ++i) o[i].input = true;
  o.push_back(Num("fusion.half_length_m", SV_AT(double, fusion.half_length_m), Positive(),
                  "the robot's half length (m)"));
  o.push_back(Num("fusion.half_width_m", SV_AT(double, fusion.half_width_m), Positive(),
                  "the robot's half width (m)"));
}

void AddSpeedFields(std::vector<ProfileField>* out) {
  auto& o = *out;
  o.push_back(Num("speed.max_mps", SV_AT(double, fusion.speed.max_mps), Within(0, 2),
                  "top forward speed (m/s)"));
  o.push_back(Num("speed.min_mps", SV_AT(double, fusion.speed.min_mps), NonNegative(),
                  "slowest forward speed while the path is open (m/s)"));
  o.push_back(Num("speed.stop_m", SV_AT(double, fusion.speed.stop_m), NonNegative(),
                  "stop when the path ahead is this short (m)"));
  o.push_back(Num("speed.slow_m", SV_AT(double, fusion.speed.slow_m), Positive(),
                  "full speed from this much path ahead (m)"));
  o.push_back(Num("speed.turn_slowdown", SV_AT(double, fusion.speed.turn_slowdown),
                  WithinOpen(0, 1), "share of the speed a full-rate turn takes off"));
  o.push_back(Num("speed.max_turn_radps", SV_AT(double, fusion.speed.max_turn_radps), Positive(),
                  "the turn rate's limit (rad/s)"));
  o.push_back(Num("speed.lateral_margin_m", SV_AT(double, fusion.speed.lateral_margin_m),
                  NonNegative(), "an echo counts as in the path this far beside the body (m)"));
  o.push_back(Num("speed.corner_margin_m", SV_AT(double, fusion.speed.corner_margin_m),
                  NonNegative(),
                  "... and this far near the front corners (m; at most lateral_margin_m: off)"));
  o.push_back(Num("speed.corner_zone_m", SV_AT(double, fusion.speed.corner_zone_m), NonNegative(),
                  "the corner margin applies this far ahead of the front (m)"));
  o.push_back(Num("speed.door_slow_m", SV_AT(double, fusion.speed.door_slow_m), Positive(),
                  "slow down for a door seen nearer than this (m)"));
  o.push_back(Num("speed.door_min_mps", SV_AT(double, fusion.speed.door_min_mps), Positive(),
                  "the speed at the door (m/s)"));
}

void AddSafetyFields(std::vector<ProfileField>* out) {
  auto& o = *out;
  const std::string s = "safety.";
  o.push_back(Bool(s + "enabled", SV_AT(bool, fusion.safety.enabled),
                   "the safety layer under the policy (false: the policy and speed rule alone)"));
  o.push_back(Num(s + "stop_path_m", SV_AT(double, fusion.safety.stop_path_m), NonNegative(),
                  "refuse forward motion when the path is shorter (plus braking distance, m)"));
  o.push_back(Num(s + "decel_mps2", SV_AT(double, fusion.safety.decel_mps2), Positive(),
                  "braking deceleration (m/s^2)"));
  o.push_back(Num(s + "turn_margin_m", SV_AT(double, fusion.safety.turn_margin_m), NonNegative(),
                  "clearance a turn must keep (m)"));
  o.push_back(Num(s + "sweep_rad", SV_AT(double, fusion.safety.sweep_rad), WithinOpen(0, 1),
                  "a turn is checked as the body rotated by this much (rad)"));
  o.push_back(Num(s + "door_guard_m", SV_AT(double, fusion.safety.door_guard_half_width_m),
                  NonNegative(),
                  "door guard: the landmark's door is this wide either side of its centre, and "
                  "its jambs are solid (m; 0: off)"));
  o.push_back(Num(s + "camera_forward_m", SV_AT(double, fusion.safety.camera_forward_m), {},
                  "where the landmark fixes are measured from, ahead of the centre (m)"));
  o.push_back(Num(s + "door_memory_s", SV_AT(double, fusion.safety.door_memory_s), NonNegative(),
                  "keep the door guard's jambs this long after the landmark is lost (s; 0: off)"));
  o.push_back(Num(s + "door_memory_range_m", SV_AT(double, fusion.safety.door_memory_range_m),
                  Positive(), "... while they are nearer than this (m)"));
  o.push_back(Num(s + "escape_after_s", SV_AT(double, fusion.safety.escape_after_s), NonNegative(),
                  "held still this long, turn in place away from the nearest echo (s; 0: off)"));
  o.push_back(Num(s + "escape_turn_radps", SV_AT(double, fusion.safety.escape_turn_radps),
                  Positive(), "the escape's turn rate (rad/s)"));
  o.push_back(Num(s + "arc_reaction_s", SV_AT(double, fusion.safety.arc_reaction_s), NonNegative(),
                  "arc check: refuse forward motion while turning when the body, driven this long "
                  "on the arc and braked, would touch an echo or jamb (s; 0: off)"));
  o.push_back(Num(s + "jamb_echo_cone_rad", SV_AT(double, fusion.safety.jamb_echo_half_angle_rad),
                  WithinOpen(0, 1.6),
                  "a reading with a jamb this near its beam's axis, at its range, is that jamb "
                  "(rad, half-angle; 0: off)"));
  o.push_back(Num(s + "jamb_echo_tolerance_m", SV_AT(double, fusion.safety.jamb_echo_tolerance_m),
                  NonNegative(), "... when the range is within this of the jamb's distance (m)"));
  o.push_back(Num(s + "join_echoes_m", SV_AT(double, fusion.safety.join_range_m), NonNegative(),
                  "echo joins: two neighbouring beams' readings shorter than this are one thing "
                  "spanning them (m; 0: off)"));
  o.push_back(Num(s + "join_gap_m", SV_AT(double, fusion.safety.join_gap_m), NonNegative(),
                  "... when their points lie at most this far apart (m)"));
  o.push_back(Num(s + "floor_memory_m", SV_AT(double, fusion.safety.floor_memory_m), NonNegative(),
                  "floor memory: keep A's visual-sonar feet until seen again or this much "
                  "farther driven; solid while no door is known (m; 0: off)"));
  o.push_back(Num(s + "floor_range_m", SV_AT(double, fusion.safety.floor_range_m), Positive(),
                  "... those within this far of the robot's centre (m)"));
}

void AddTeacherFields(std::vector<ProfileField>* out) {
  auto& o = *out;
  const std::string t = "teacher.";
  auto add = [&](const char* name, Access<double> at, Range r, const char* doc) {
    o.push_back(Num(t + name, at, r, doc));
  };
  add("landmark_gain", SV_AT(double, teacher.landmark_gain), NonNegative(),
      "rule 1: turn per radian of heading error to the door's axis");
  add("landmark_repulsion", SV_AT(double, teacher.landmark_repulsion), NonNegative(),
      "rule 1: share of rule 2's repulsion added to the axis steering");
  add("axis_gain", SV_AT(double, teacher.axis_gain), NonNegative(),
      "rule 1: approach angle per metre off the axis (rad/m, atan'd)");
  add("max_approach_rad", SV_AT(double, teacher.max_approach_rad), NonNegative(),
      "rule 1: steepest approach to the axis (rad)");
  add("circle_height_above_camera_m", SV_AT(double, teacher.circle_height_above_camera_m),
      Positive(), "rule 1: the circles' height above the camera (m)");
  add("centre_gain", SV_AT(double, teacher.centre_gain), NonNegative(),
      "rule 2: turn per metre of side-range difference (rad/s/m)");
  add("centre_max_radps", SV_AT(double, teacher.centre_max_radps), NonNegative(),
      "rule 2: the centring turn's limit (rad/s)");
  add("side_cap_m", SV_AT(double, teacher.side_cap_m), Positive(),
      "rule 2: side ranges capped at this (m)");
  add("avoid_m", SV_AT(double, teacher.avoid_m), Positive(),
      "rule 2: echo points nearer than this ahead push the robot away (m)");
  add("block_m", SV_AT(double, teacher.block_m), Positive(),
      "rule 2: a path shorter than this is blocked: go round (m)");
  add("gap_cap_m", SV_AT(double, teacher.gap_cap_m), Positive(),
      "going round: ranges capped at this when scoring directions (m)");
  add("gap_turn_cost", SV_AT(double, teacher.gap_turn_cost), NonNegative(),
      "going round: metres of range one radian of turning is worth");
  add("gap_gain", SV_AT(double, teacher.gap_gain), NonNegative(),
      "going round: turn per radian toward the chosen direction");
  add("gap_room_weight", SV_AT(double, teacher.gap_room_weight), NonNegative(),
      "going round: bonus per metre of room beside, on that side");
  add("avoid_gain", SV_AT(double, teacher.avoid_gain), NonNegative(),
      "rule 2: turn per unit of repulsion (rad/s)");
  add("turn_in_place_m", SV_AT(double, teacher.turn_in_place_m), NonNegative(),
      "below this path, turn at the full rate (m)");
  add("wall_margin_m", SV_AT(double, teacher.wall_margin_m), NonNegative(),
      "rule 1: something this much nearer than the landmark's wall is an obstacle (m)");
  add("side_guard_m", SV_AT(double, teacher.side_guard_m), NonNegative(),
      "no turn toward a +-50/+-90 deg reading shorter than this (m)");
  add("max_turn_radps", SV_AT(double, teacher.max_turn_radps), Positive(),
      "the teacher's turn limit (rad/s)");
  add("door_max_turn_radps", SV_AT(double, teacher.door_max_turn_radps), Positive(),
      "the limit while following the door's axis (rad/s)");
}

#undef SV_AT

std::vector<ProfileField> MakeFields() {
  std::vector<ProfileField> f;
  AddVisionFields(&f);
  AddSonarAndFusionFields(&f);
  AddSpeedFields(&f);
  AddSafetyFields(&f);
  AddTeacherFields(&f);
  return f;
}

const ProfileField* FindField(const std::string& key) {
  for (const ProfileField& f : ProfileFields())
    if (f.key == key) return &f;
  return nullptr;
}

bool IsSection(const std::string& prefix) {
  const std::string p = prefix + ".";
  for (const ProfileField& f : ProfileFields())
    if (f.key.compare(0, p.size(), p) == 0) return true;
  return false;
}

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// The names directly under `section` ("" for the top level).
std::set<std::string> ChildNames(const std::string& section) {
  std::set<std::string> out;
  const std::string p = section.empty() ? "" : section + ".";
  for (const ProfileField& f : ProfileFields()) {
    if (f.key.compare(0, p.size(), p) != 0) continue;
    const std::string rest = f.key.substr(p.size());
    out.insert(rest.substr(0, rest.find('.')));
  }
  return out;
}

// "unknown key" with the nearest name in the same section, when one is near.
std::string UnknownKey(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  const std::string section = dot == std::string::npos ? "" : key.substr(0, dot);
  const std::string name = dot == std::string::npos ? key : key.substr(dot + 1);
  std::string best;
  std::size_t best_d = std::max<std::size_t>(3, name.size() / 3) + 1;
  for (const std::string& c : ChildNames(section)) {
    const std::size_t d = EditDistance(name, c);
    if (d < best_d && d > 0) {
      best_d = d;
      best = c;
    }
  }
  if (section.empty() || !IsSection(section)) {
    // A misspelt section: suggest the closest full key.
    for (const ProfileField& f : ProfileFields()) {
      const std::size_t d = EditDistance(key, f.key);
      if (d < best_d) {
        best_d = d;
        best = f.key;
      }
    }
  }
  return key + ": unknown key" + (best.empty() ? "" : " (did you mean " + best + "?)");
}

// ---- YAML ----

std::string Where(const std::string& source, const YAML::Mark& m) {
  if (m.line < 0) return source;
  return source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

void ApplyYamlMap(const YAML::Node& map, const std::string& prefix, const std::string& source,
                  ControllerProfile* p, std::set<std::string>* seen) {
  for (const auto& kv : map) {
    const YAML::Node& k = kv.first;
    const YAML::Node& v = kv.second;
    if (!k.IsScalar()) throw InputError(Where(source, k.Mark()) + ": a key must be a name");
    const std::string name = k.Scalar();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if (prefix.empty() && name == "base") continue;  // read by LoadProfile
    if (!seen->insert(key).second)
      throw InputError(Where(source, k.Mark()) + ": " + key + ": given twice");
    if (const ProfileField* f = FindField(key)) {
      std::string text;
      if (v.IsScalar()) {
        text = v.Scalar();
      } else if (v.IsSequence()) {
        for (const auto& item : v) {
          if (!item.IsScalar())
            throw InputError(Where(source, item.Mark()) + ": " + key + ": expected a value");
          text += (text.empty() ? "" : ",") + item.Scalar();
        }
      } else {
        throw InputError(Where(source, v.Mark()) + ": " + key + ": expected a value");
      }
      try {
        f->set(*p, text);
      } catch (const InputError& e) {
        throw InputError(Where(source, v.Mark()) + ": " + key + ": " + e.what());
      }
    } else if (IsSection(key)) {
      if (!v.IsMap() && !v.IsNull())
        throw InputError(Where(source, v.Mark()) + ": " + key + ": expected a section of keys");
      if (v.IsMap()) ApplyYamlMap(v, key, source, p, seen);
    } else {
      throw InputError(Where(source, k.Mark()) + ": " + UnknownKey(key));
    }
  }
}

YAML::Node ParseYamlDocument(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(Where(source, e.mark) + ": " + e.msg);
  }
}

std::string ReadText(const std::filesystem::path& path) {
  // A regular file of a sensible size: `base: /dev/zero` or a FIFO must not hang the loader.
  std::error_code ec;
  const bool exists = std::filesystem::exists(path, ec);
  if (exists && !std::filesystem::is_regular_file(path, ec))
    throw InputError(path.string() + ": not a regular file (a profile is a YAML file)");
  if (exists && std::filesystem::file_size(path, ec) > (1u << 20))
    throw InputError(path.string() + ": larger than 1 MiB (a profile is a YAML file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot read the profile");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool IsProfileName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) return false;
  return s.find(".yaml") == std::string::npos;
}

ControllerProfile LoadProfileAt(const std::string& name_or_file, int depth) {
  if (depth > 8) throw InputError(name_or_file + ": base: profiles nest more than 8 deep");
  std::filesystem::path path = name_or_file;
  if (IsProfileName(name_or_file) && !std::filesystem::exists(path)) {
    path = ShippedProfilePath(name_or_file);
    if (!std::filesystem::exists(path))
      throw InputError("--profile: '" + name_or_file + "' is neither a shipped profile (" +
                       path.parent_path().string() + ") nor a file");
  }
  const std::string source = path.string();
  const YAML::Node doc = ParseYamlDocument(ReadText(path), source);
  if (doc.IsNull()) return {};
  if (!doc.IsMap()) throw InputError(Where(source, doc.Mark()) + ": expected a map of sections");
  ControllerProfile base;
  if (const YAML::Node b = doc["base"]) {
    if (!b.IsScalar()) throw InputError(Where(source, b.Mark()) + ": base: expected a name");
    std::string name = b.Scalar();
    if (!IsProfileName(name) && std::filesystem::path(name).is_relative())
      name = (path.parent_path() / name).string();
    base = LoadProfileAt(name, depth + 1);
  }
  std::set<std::string> seen;
  ApplyYamlMap(doc, "", source, &base, &seen);
  return base;
}

// ---- JSON ----

void ApplyJson(const nlohmann::json& j, const std::string& prefix, const std::string& source,
               ControllerProfile* p) {
  for (const auto& [name, v] : j.items()) {
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if (const ProfileField* f = FindField(key)) {
      const std::string text = v.is_string() ? v.get<std::string>() : v.dump();
      try {
        f->set(*p, text);
      } catch (const InputError& e) {
        throw InputError(source + ": " + key + ": " + e.what());
      }
    } else if (IsSection(key) && v.is_object()) {
      ApplyJson(v, key, source, p);
    } else {
      throw InputError(source + ": " + UnknownKey(key));
    }
  }
}

}  // namespace

const std::vector<ProfileField>& ProfileFields() {
  static const std::vector<ProfileField> kFields = MakeFields();
  return kFields;
}

void ControllerProfile::Validate() const {
  ControllerProfile copy = *this;
  for (const ProfileField& f : ProfileFields()) {
    try {
      f.set(copy, f.get(*this));
    } catch (const InputError& e) {
      throw InputError(f.key + ": " + e.what());
    }
  }
  vision.detector.Validate();
  vision.floor_scan.Validate();
  sonar.Validate();
  fusion.Validate();
  teacher.Validate();
}

std::filesystem::path ShippedProfilePath(const std::string& name) {
  return DataDir() / "profiles" / (name + ".yaml");
}

ControllerProfile LoadProfile(const std::string& name_or_file) {
  ControllerProfile p = LoadProfileAt(name_or_file, 0);
  try {
    p.Validate();
  } catch (const InputError& e) {
    throw InputError(name_or_file + ": " + e.what());
  }
  return p;
}

ControllerProfile ParseProfileYaml(const std::string& text, const std::string& source,
                                   ControllerProfile base) {
  const YAML::Node doc = ParseYamlDocument(text, source);
  if (doc.IsNull()) return base;
  if (!doc.IsMap()) throw InputError(Where(source, doc.Mark()) + ": expected a map of sections");
  std::set<std::string> seen;
  ApplyYamlMap(doc, "", source, &base, &seen);
  return base;
}

void ApplyProfileSetting(ControllerProfile* p, const std::string& setting,
                         const std::string& flag) {
  const std::size_t eq = setting.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(flag + " " + setting + ": expected KEY=VALUE (e.g. safety.door_guard_m=0.4)");
  const std::string key = setting.substr(0, eq);
  const ProfileField* f = FindField(key);
  if (f == nullptr && IsSection(key)) {
    for (const ProfileField& g : ProfileFields())
      if (g.key.compare(0, key.size() + 1, key + ".") == 0)
        throw InputError(flag + " " + key + ": a section, not a key (e.g. " + g.key + ")");
  }
  if (f == nullptr) throw InputError(flag + " " + UnknownKey(key));
  try {
    f->set(*p, setting.substr(eq + 1));
  } catch (const InputError& e) {
    throw InputError(flag + " " + key + ": " + e.what());
  }
}

ControllerProfile ResolveProfile(const std::string& name_or_file,
                                 const std::vector<std::string>& settings) {
  ControllerProfile p = name_or_file.empty() ? ControllerProfile{} : LoadProfile(name_or_file);
  for (const std::string& s : settings) ApplyProfileSetting(&p, s);
  try {
    p.Validate();
  } catch (const InputError& e) {
    throw InputError(std::string(settings.empty() ? "--profile" : "--profile/--set") + ": " +
                     e.what());
  }
  return p;
}

std::string ProfileToYaml(const ControllerProfile& p) {
  std::ostringstream out;
  out << "# A sonarvision controller profile: every key, with its doc (docs/profiles.md).\n";
  std::vector<std::string> open;  // the sections of the previous key
  for (const ProfileField& f : ProfileFields()) {
    std::vector<std::string> parts;
    std::stringstream ss(f.key);
    for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
    const std::size_t sections = parts.size() - 1;
    std::size_t common = 0;
    while (common < std::min(sections, open.size()) && open[common] == parts[common]) ++common;
    for (std::size_t i = common; i < sections; ++i)
      out << std::string(2 * i, ' ') << parts[i] << ":\n";
    open.assign(parts.begin(), parts.begin() + static_cast<std::ptrdiff_t>(sections));
    out << std::string(2 * sections, ' ') << parts.back() << ": " << f.get(p) << "  # " << f.doc
        << "\n";
  }
  return out.str();
}

nlohmann::json ProfileToJson(const ControllerProfile& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const ProfileField& f : ProfileFields()) {
    nlohmann::json* at = &j;
    std::stringstream ss(f.key);
    std::vector<std::string> parts;
    for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) at = &(*at)[parts[i]];
    (*at)[parts.back()] = nlohmann::json::parse(f.get(p));
  }
  return j;
}

ControllerProfile ProfileFromJson(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source + ": the profile is not an object");
  ControllerProfile p;
  ApplyJson(j, "", source, &p);
  return p;
}

std::optional<ControllerProfile> TrainingProfile(const MlpPolicy& model,
                                                 const std::string& source) {
  const nlohmann::json prov = nlohmann::json::parse(model.provenance_json());
  if (!prov.contains("profile")) return std::nullopt;
  return ProfileFromJson(prov["profile"], source + ": provenance.profile");
}

std::vector<ProfileDifference> DiffProfiles(const ControllerProfile& a,
                                            const ControllerProfile& b) {
  std::vector<ProfileDifference> out;
  for (const ProfileField& f : ProfileFields()) {
    const std::string va = f.get(a), vb = f.get(b);
    if (va != vb) out.push_back({f.key, va, vb, f.input});
  }
  return out;
}

}  // namespace sv
