#include "sonarvision/shapes/shape_worlds.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "sonarvision/core/rng.h"
#include "sonarvision/sim/world_specs.h"

namespace sv {
namespace {

std::string F(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

std::string Hex(unsigned char r, unsigned char g, unsigned char b) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "\"#%02x%02x%02x\"", r, g, b);
  return buf;
}

// HSV (h in [0, 360), s and v in [0, 1]) to 8-bit RGB.
void HsvToRgb(double h, double s, double v, unsigned char* r, unsigned char* g, unsigned char* b) {
  const double c = v * s, x = c * (1 - std::abs(std::fmod(h / 60.0, 2.0) - 1)), m = v - c;
  double rr = 0, gg = 0, bb = 0;
  const int sector = static_cast<int>(h / 60.0) % 6;
  switch (sector) {
    case 0:
      rr = c, gg = x;
      break;
    case 1:
      rr = x, gg = c;
      break;
    case 2:
      gg = c, bb = x;
      break;
    case 3:
      gg = x, bb = c;
      break;
    case 4:
      rr = x, bb = c;
      break;
    default:
      rr = c, bb = x;
      break;
  }
  *r = static_cast<unsigned char>(std::lround(255 * (rr + m)));
  *g = static_cast<unsigned char>(std::lround(255 * (gg + m)));
  *b = static_cast<unsigned char>(std::lround(255 * (bb + m)));
}

}  // namespace

const char* ToString(ShapeClass c) { return c == ShapeClass::kTriangle ? "triangle" : "rectangle"; }

ShapeArena MakeShapeArena(std::uint64_t seed) {
  ShapeArena a;
  a.seed = seed;
  Rng rng(seed * 0x9E3779B97F4A7C15ull + 11);
  a.floor_grey = static_cast<unsigned char>(rng.Uniform(205, 236));
  a.wall_grey = static_cast<unsigned char>(rng.Uniform(220, 246));
  a.illumination = rng.Uniform(0.75, 1.15);
  const int n = 3 + static_cast<int>(rng.UniformInt(3));
  const double lo = 0.45, hi = a.size_m - 0.45;
  for (int tries = 0; tries < 500 && static_cast<int>(a.objects.size()) < n; ++tries) {
    ShapeObject o;
    // Alternate the classes so every arena has both; which comes first is random.
    const bool first_tri = (seed & 1) == 0;
    o.shape =
        ((a.objects.size() % 2 == 0) == first_tri) ? ShapeClass::kTriangle : ShapeClass::kRectangle;
    o.length_m = rng.Uniform(0.10, 0.20);
    o.width_m = rng.Uniform(0.10, 0.20);
    o.height_m = rng.Uniform(0.10, 0.22);
    o.pose = {rng.Uniform(lo, hi), rng.Uniform(lo, hi), rng.Uniform(-kPi, kPi)};
    bool ok = true;
    for (const ShapeObject& p : a.objects) {
      if ((p.pose.position() - o.pose.position()).Norm() < 0.6) ok = false;
    }
    if (!ok) continue;
    HsvToRgb(rng.Uniform(0, 360), rng.Uniform(0.4, 1.0), rng.Uniform(0.2, 0.6), &o.r, &o.g, &o.b);
    a.objects.push_back(o);
  }
  for (int tries = 0; tries < 1000; ++tries) {
    const Pose2 s{rng.Uniform(0.3, a.size_m - 0.3), rng.Uniform(0.3, a.size_m - 0.3),
                  rng.Uniform(-kPi, kPi)};
    bool ok = true;
    for (const ShapeObject& o : a.objects) {
      if ((o.pose.position() - s.position()).Norm() < 0.5) ok = false;
    }
    if (ok) {
      a.start = s;
      break;
    }
  }
  return a;
}

std::string ShapeArenaYaml(const ShapeArena& a) {
  std::ostringstream y;
  const double S = a.size_m;
  y << "# recognition arena, seed " << a.seed << "\n";
  y << "name: shapes-" << a.seed << "\n";
  y << "size: [" << F(S) << ", " << F(S) << "]\n";
  y << "floor_color: "
    << Hex(a.floor_grey, a.floor_grey, static_cast<unsigned char>(a.floor_grey - 8)) << "\n";
  const std::string wc = Hex(a.wall_grey, a.wall_grey, a.wall_grey);
  y << "walls:\n";
  const double c[5][2] = {{0, 0}, {S, 0}, {S, S}, {0, S}, {0, 0}};
  for (int i = 0; i < 4; ++i) {
    y << "  - {from: [" << F(c[i][0]) << ", " << F(c[i][1]) << "], to: [" << F(c[i + 1][0]) << ", "
      << F(c[i + 1][1]) << "], height: " << F(a.wall_height_m) << ", color: " << wc << "}\n";
  }
  if (!a.objects.empty()) y << "boxes:\n";
  for (const ShapeObject& o : a.objects) {
    y << "  - {center: [" << F(o.pose.x_m) << ", " << F(o.pose.y_m) << "], size: [" << F(o.length_m)
      << ", " << F(o.width_m) << "], heading_deg: " << F(o.pose.heading_rad * 180.0 / kPi)
      << ", height: " << F(o.height_m)
      << ", shape: " << (o.shape == ShapeClass::kTriangle ? "pyramid" : "box")
      << ", color: " << Hex(o.r, o.g, o.b) << "}\n";
  }
  return y.str();
}

std::string OneObjectArenaYaml(const std::string& shape, double heading_deg) {
  std::string y =
      "size: [3, 3]\nfloor_color: \"#e0e0d8\"\nwalls:\n"
      "  - {from: [0, 0], to: [3, 0], height: 0.35, color: white}\n"
      "  - {from: [3, 0], to: [3, 3], height: 0.35, color: white}\n"
      "  - {from: [3, 3], to: [0, 3], height: 0.35, color: white}\n"
      "  - {from: [0, 3], to: [0, 0], height: 0.35, color: white}\n";
  if (!shape.empty()) {
    y += "boxes:\n  - {center: [1.5, 1.5], size: [0.16, 0.16], height: 0.18, shape: " + shape +
         ", heading_deg: " + F(heading_deg) + ", color: \"#303070\"}\n";
  }
  return y;
}

std::optional<ShapeArena> ShapeArenaForSpec(const std::string& spec) {
  if (spec.rfind("shapes:", 0) != 0) return std::nullopt;
  return MakeShapeArena(WorldSpecSeed(spec, "shapes:"));
}

void RegisterShapeWorlds() {
  [[maybe_unused]] static const bool once = RegisterWorldFamily(
      {"shapes:", "a seeded 3 m arena of the recognition paper with boxes and pyramids",
       [](std::uint64_t seed) { return ShapeArenaYaml(MakeShapeArena(seed)); }});
}

}  // namespace sv
