#include "sonarvision/nav/nav_worlds.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "sonarvision/core/error.h"
#include "sonarvision/core/rng.h"
#include "sonarvision/sim/world_io.h"
#include "sonarvision/sim/world_specs.h"

namespace sv {
namespace {

std::string F(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

std::string P(double x, double y) { return "[" + F(x) + ", " + F(y) + "]"; }

// The trap of a kTrap layout on the line from the start to the door, leaving a way round of at
// least 0.8 m on the side away from the door (the robot is 0.505 m wide).
void AddTrap(NavLayout* l) {
  Rng rng(l->seed * 0xA24BAED4963EE407ull + 11);
  l->trap = static_cast<NavTrap>(1 + rng.UniformInt(3));
  const double off = l->door_y_m - l->CentreLineY();
  const double side = off > 0 ? -1.0 : 1.0;             // toward the way round
  const double room = l->width_m / 2 + std::abs(off);   // door line to the far side wall
  const double span = std::min(2 * (room - 0.8), 1.5);  // widest trap keeping 0.8 m free
  const double yc = l->door_y_m;
  constexpr double kThick = 0.1;
  if (l->trap == NavTrap::kU) {
    const double x = l->length_m - rng.Uniform(3.0, 4.0), w = rng.Uniform(0.9, span);
    const double depth = rng.Uniform(0.9, 1.2);
    l->trap_boxes.push_back({{x, yc}, kThick, w, 0.0});
    for (double s : {-1.0, 1.0})
      l->trap_boxes.push_back({{x - depth / 2, yc + s * (w - kThick) / 2}, depth, kThick, 0.0});
  } else if (l->trap == NavTrap::kCorner) {
    const double a = std::min(rng.Uniform(0.7, 0.9), (span - 0.2) / std::sqrt(2.0));  // +-0.1 m
    l->trap_boxes.push_back(
        {{l->length_m - rng.Uniform(2.2, 3.0), yc + rng.Uniform(-0.1, 0.1)}, a, a, 45.0});
  } else {
    // Across the corridor but for a gap at the far side wall.
    const double gap = rng.Uniform(0.9, 1.1);
    const double y_gap_edge = side < 0 ? l->y0_m + gap : l->y0_m + l->width_m - gap;
    const double y_wall_end = side < 0 ? l->y0_m + l->width_m : l->y0_m;
    l->trap_boxes.push_back({{l->length_m - rng.Uniform(2.0, 3.0), (y_gap_edge + y_wall_end) / 2},
                             kThick,
                             std::abs(y_wall_end - y_gap_edge),
                             0.0});
  }
}

}  // namespace

const char* ToString(NavTrap t) {
  switch (t) {
    case NavTrap::kNone:
      return "none";
    case NavTrap::kU:
      return "u";
    case NavTrap::kCorner:
      return "corner";
    case NavTrap::kClosed:
      return "closed";
  }
  return "?";
}

const char* ToString(NavWorldKind k) {
  switch (k) {
    case NavWorldKind::kDoor:
      return "door";
    case NavWorldKind::kPlain:
      return "plain";
    case NavWorldKind::kObstacle:
      return "obstacle";
    case NavWorldKind::kTrap:
      return "trap";
  }
  return "?";
}

NavLayout MakeNavLayout(NavWorldKind kind, std::uint64_t seed) {
  NavLayout l;
  l.kind = kind;
  l.seed = seed;
  if (seed == 0) {
    // The fixed layout: a 2.4 m x 12 m corridor, a 0.75 m door 0.4 m left of the centre line.
    l.length_m = 12.0;
    l.width_m = 2.4;
    l.door_y_m = l.y0_m + 1.6;
    l.door_width_m = 0.75;
    l.start = {1.0, l.y0_m + 1.2, 0.0};
  } else {
    Rng rng(seed * 0x9E3779B97F4A7C15ull + 17);
    l.length_m = rng.Uniform(10.0, 16.0);
    l.width_m = rng.Uniform(2.3, 3.0);
    l.door_width_m = rng.Uniform(0.70, 0.85);
    // Off the centre line by at least 0.25 m, and the flanking circles on the end wall.
    const double max_off = l.width_m / 2 - 0.8;
    const double off = rng.Uniform(0.25, std::max(0.26, max_off));
    l.door_y_m = l.CentreLineY() + (rng.Bernoulli(0.5) ? off : -off);
    l.start = {1.0, l.CentreLineY() + rng.Uniform(-0.3, 0.3),
               Angle::Degrees(rng.Uniform(-10.0, 10.0)).radians()};
  }
  l.landmark = kind != NavWorldKind::kPlain;
  if (kind == NavWorldKind::kObstacle) {
    Rng rng(seed * 0xD1B54A32D192ED03ull + 5);
    l.obstacle = true;
    const double x = l.length_m - rng.Uniform(4.5, 6.5);
    // On the straight line from the start to the door, give or take 0.15 m.
    const double t = (x - l.start.x_m) / (l.length_m - l.start.x_m);
    const double y = l.start.y_m + t * (l.door_y_m - l.start.y_m) + rng.Uniform(-0.15, 0.15);
    l.obstacle_center = {x, y};
    // It appears when a robot cruising at 0.4 m/s would be 2 m from it.
    l.obstacle_appear_s = std::max(0.5, (x - l.start.x_m - 2.0) / 0.4);
  }
  if (kind == NavWorldKind::kTrap) AddTrap(&l);
  return l;
}

std::string NavWorldYaml(const NavLayout& l) {
  std::ostringstream y;
  const double L = l.length_m, Y0 = l.y0_m, Y1 = l.y0_m + l.width_m;
  const double r0 = l.door_y_m - 1.5, r1 = l.door_y_m + 1.5, rx = L + l.room_depth_m;
  auto Q = [](double x, double yy) { return P(x, yy); };
  y << "# navigation world: " << ToString(l.kind) << ", seed " << l.seed << "\n";
  y << "name: nav-" << ToString(l.kind) << "-" << l.seed << "\n";
  y << "size: [" << F(rx) << ", " << F(std::max(Y1, r1) + 0.5) << "]\n";
  y << "walls:\n";
  y << "  - {from: " << Q(0, Y0) << ", to: " << Q(L, Y0) << ", color: beige}\n";
  y << "  - {from: " << Q(0, Y1) << ", to: " << Q(L, Y1) << ", color: beige}\n";
  y << "  - {from: " << Q(0, Y0) << ", to: " << Q(0, Y1) << ", color: cream}\n";
  // The end wall (the door is cut in it below), then the room behind it.
  y << "  - {from: " << Q(L, std::min(Y0, r0)) << ", to: " << Q(L, std::max(Y1, r1))
    << ", color: cream}\n";
  y << "  - {from: " << Q(L, r0) << ", to: " << Q(rx, r0) << ", color: cream}\n";
  y << "  - {from: " << Q(L, r1) << ", to: " << Q(rx, r1) << ", color: cream}\n";
  y << "  - {from: " << Q(rx, r0) << ", to: " << Q(rx, r1) << ", color: cream}\n";
  y << "doors:\n  - {at: " << Q(L, l.door_y_m) << ", width: " << F(l.door_width_m) << "}\n";
  if (l.landmark) {
    y << "landmarks:\n  - {at: " << Q(L, l.door_y_m)
      << ", facing_deg: 180, radius: " << F(l.landmark_radius_m)
      << ", spacing: " << F(l.landmark_spacing_m) << ", height: " << F(l.landmark_height_m)
      << ", color: blue}\n";
  }
  if (l.figure8) {
    // The second landmark on the upper side wall at x = 4.5, facing into the corridor.
    y << "  - {at: " << Q(4.5, Y1) << ", facing_deg: -90, radius: " << F(l.landmark_radius_m)
      << ", spacing: 0.5, height: " << F(l.landmark_height_m) << ", color: blue}\n";
    y << "boxes:\n";
    for (int k = 0; k < 4; ++k) {
      y << "  - {center: " << Q(6.5, Y0 + 0.8)
        << ", size: [0.45, 0.45], heading_deg: " << F(22.5 * k) << ", height: 0.6, color: brown}\n";
    }
  }
  if (l.obstacle) {
    // A round-ish pillar (a person): four boxes turned by 22.5 deg, so some face meets any
    // sonar beam nearly square (a single flat box would mirror oblique beams away).
    if (!l.figure8) y << "boxes:\n";
    for (int k = 0; k < 4; ++k) {
      y << "  - {center: " << Q(l.obstacle_center.x, l.obstacle_center.y) << ", size: ["
        << F(l.obstacle_size_m) << ", " << F(l.obstacle_size_m) << "], heading_deg: " << F(22.5 * k)
        << ", height: " << F(l.obstacle_height_m)
        << ", color: brown, appear_at_s: " << F(l.obstacle_appear_s) << "}\n";
    }
  }
  if (!l.trap_boxes.empty()) {
    if (!l.figure8 && !l.obstacle) y << "boxes:\n";
    for (const NavBox& b : l.trap_boxes) {
      y << "  - {center: " << Q(b.center.x, b.center.y) << ", size: [" << F(b.size_x_m) << ", "
        << F(b.size_y_m) << "], heading_deg: " << F(b.heading_deg)
        << ", height: " << F(l.trap_height_m) << ", color: brown}\n";
    }
  }
  y << "robots:\n  - {name: r0, model: p3at, pose: [" << F(l.start.x_m) << ", " << F(l.start.y_m)
    << ", " << F(Angle::Radians(l.start.heading_rad).degrees()) << "]}\n";
  return y.str();
}

std::optional<NavLayout> NavLayoutForSpec(const std::string& spec) {
  if (spec == "builtin:door") return MakeNavLayout(NavWorldKind::kDoor, 0);
  if (spec == "builtin:door-plain") return MakeNavLayout(NavWorldKind::kPlain, 0);
  if (spec == "builtin:door-obstacle") return MakeNavLayout(NavWorldKind::kObstacle, 0);
  if (spec == "builtin:door-fig8") {
    NavLayout l = MakeNavLayout(NavWorldKind::kDoor, 0);
    l.figure8 = true;
    return l;
  }
  static const struct {
    const char* prefix;
    NavWorldKind kind;
  } kKinds[] = {{"nav-door:", NavWorldKind::kDoor},
                {"nav-plain:", NavWorldKind::kPlain},
                {"nav-obstacle:", NavWorldKind::kObstacle},
                {"nav-trap:", NavWorldKind::kTrap}};
  for (const auto& k : kKinds) {
    const std::string prefix = k.prefix;
    if (spec.rfind(prefix, 0) != 0) continue;
    return MakeNavLayout(k.kind, WorldSpecSeed(spec, prefix));
  }
  return std::nullopt;
}

World LoadNavWorld(const std::string& spec) {
  RegisterNavWorlds();
  return LoadWorld(spec);
}

void RegisterNavWorlds() {
  [[maybe_unused]] static const bool once = [] {
    const struct {
      const char* name;
      const char* doc;
    } kNamed[] = {
        {"door", "the door corridor of the fusion paper's runs (seed 0), landmark at the door"},
        {"door-plain", "the door corridor without the landmark"},
        {"door-obstacle", "the door corridor with a pillar appearing in the way"},
        {"door-fig8", "the paper's Fig. 8: a second, undetectable landmark and a box"}};
    for (const auto& n : kNamed) {
      const std::string spec = std::string("builtin:") + n.name;
      RegisterBuiltinWorld(
          {n.name, n.doc, [spec] { return NavWorldYaml(*NavLayoutForSpec(spec)); }});
    }
    const struct {
      const char* prefix;
      NavWorldKind kind;
      const char* doc;
    } kFamilies[] = {
        {"nav-door:", NavWorldKind::kDoor, "a seeded door corridor, landmark at the door"},
        {"nav-plain:", NavWorldKind::kPlain, "the same corridor without the landmark"},
        {"nav-obstacle:", NavWorldKind::kObstacle,
         "the same corridor with a pillar appearing in the way"},
        {"nav-trap:", NavWorldKind::kTrap,
         "the same corridor with a local minimum (U, box corner or cross wall) before the door"}};
    for (const auto& f : kFamilies) {
      const NavWorldKind kind = f.kind;
      RegisterWorldFamily({f.prefix, f.doc, [kind](std::uint64_t seed) {
                             return NavWorldYaml(MakeNavLayout(kind, seed));
                           }});
    }
    return true;
  }();
}

}  // namespace sv
