#include "sonarvision/sim/sonar_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sonarvision/core/error.h"
#include "sonarvision/sonar/filter.h"

namespace sv {
namespace {

// An infinite wall through `point` with unit normal `n` (facing the sensor).
auto Plane(Vec2 point, Vec2 n) {
  return [=](Vec2 o, Vec2 d, double max_m) -> std::optional<SurfaceHit> {
    const double denom = Dot(d, n);
    if (denom >= 0.0) return std::nullopt;
    const double t = Dot(point - o, n) / denom;
    if (t < 0.0 || t > max_m) return std::nullopt;
    return SurfaceHit{t, n};
  };
}

SonarModelConfig Ideal() {
  SonarModelConfig c;
  c.dropout_prob = 0.0;
  c.noise_sigma_m = 0.0;
  c.false_echo_rate_per_m = 0.0;
  return c;
}

TEST(SonarModel, PerpendicularWallReadsItsDistance) {
  const SonarModel m(Ideal());
  Rng rng(1);
  const auto r = m.Fire({0, 0, 0}, Plane({2, 0}, {-1, 0}), rng);
  EXPECT_TRUE(r.echo);
  EXPECT_DOUBLE_EQ(r.range_m, 2.0);
  EXPECT_EQ(r.cause, SonarMeasurement::Cause::kEcho);
}

TEST(SonarModel, NothingInRangeReadsMaxWithoutEcho) {
  const SonarModel m(Ideal());
  Rng rng(1);
  const auto r = m.Fire({0, 0, 0}, Plane({7, 0}, {-1, 0}), rng);
  EXPECT_FALSE(r.echo);
  EXPECT_DOUBLE_EQ(r.range_m, 5.0);
  EXPECT_EQ(r.cause, SonarMeasurement::Cause::kNoSurface);
}

TEST(SonarModel, SteepIncidenceIsSpecularAndReadsMax) {
  const SonarModel m(Ideal());
  Rng rng(1);
  // Wall normal 60 deg off the beam: every ray of the 30 deg cone meets it at 45..75 deg.
  const Vec2 n = UnitFromAngle(kPi - Angle::Degrees(60).radians());
  const auto r = m.Fire({0, 0, 0}, Plane({2, 0}, n), rng);
  EXPECT_FALSE(r.echo);
  EXPECT_DOUBLE_EQ(r.range_m, 5.0);
  EXPECT_EQ(r.cause, SonarMeasurement::Cause::kSpecular);
  // 25 deg off the beam: the cone's edge ray (-15 deg) meets it at 10 deg and echoes, at
  // t = 2 cos(155) / cos(170) = 1.8406 m.
  const Vec2 n25 = UnitFromAngle(kPi - Angle::Degrees(25).radians());
  const auto r25 = m.Fire({0, 0, 0}, Plane({2, 0}, n25), rng);
  EXPECT_TRUE(r25.echo);
  EXPECT_NEAR(r25.range_m, 1.8406, 1e-4);
  // With the incidence model off (Stage's behaviour) the same wall echoes.
  SonarModelConfig off = Ideal();
  off.incidence_model = false;
  EXPECT_TRUE(SonarModel(off).Fire({0, 0, 0}, Plane({2, 0}, n), rng).echo);
}

// A half-plane wall ending at `end`: the part of the Plane() on the far side of `end` along
// `along` only.
auto HalfWall(Vec2 end, Vec2 n, Vec2 along) {
  return [=](Vec2 o, Vec2 d, double max_m) -> std::optional<SurfaceHit> {
    auto h = Plane(end, n)(o, d, max_m + 1e-9);
    if (!h || Dot(o + d * h->distance_m - end, along) < -1e-9) return std::nullopt;
    return h;
  };
}

TEST(SonarModel, AWallEndEchoesWhereTheWallFaceIsSpecular) {
  // A door jamb seen obliquely: the wall's face is 60 deg off the beam (specular, silent) but
  // its end at (2, 0) is inside the cone.
  SonarModelConfig c = Ideal();
  c.edge_echo_prob = 1.0;
  const SonarModel m(c);
  Rng rng(1);
  const Vec2 n = UnitFromAngle(kPi - Angle::Degrees(60).radians());
  const Vec2 along{-n.y, n.x};
  const auto cast = HalfWall({2, 0}, n, along);
  const std::vector<Vec2> edges{{2, 0}};
  EXPECT_FALSE(m.Fire({0, 0, 0}, cast, rng).echo);  // no edges given: the face alone is silent
  const auto r = m.Fire({0, 0, 0}, cast, edges, rng);
  EXPECT_TRUE(r.echo);
  EXPECT_NEAR(r.range_m, 2.0, 1e-9);
  // Outside the cone (20 deg off the axis of a 30 deg beam), beyond edge_range_m, or hidden
  // behind a nearer wall: no edge echo.
  EXPECT_FALSE(m.Fire({0, 0, Angle::Degrees(20).radians()}, cast, edges, rng).echo);
  const std::vector<Vec2> far{{4, 0}};
  EXPECT_FALSE(m.Fire({0, 0, 0}, HalfWall({4, 0}, n, along), far, rng).echo);
  const auto blocked = [&](Vec2 o, Vec2 d, double max_m) -> std::optional<SurfaceHit> {
    if (max_m >= 1.0 && Dot(d, {1, 0}) > 0.9) return SurfaceHit{1.0, {-1, 0}};
    return cast(o, d, max_m);
  };
  EXPECT_NEAR(m.Fire({0, 0, 0}, blocked, edges, rng).range_m, 1.0, 1e-9);  // the nearer wall
  // Off, as in Stage: silent again.
  c.edge_echoes = false;
  EXPECT_FALSE(SonarModel(c).Fire({0, 0, 0}, cast, edges, rng).echo);
}

TEST(SonarModel, EdgeEchoesComeAtTheirProbability) {
  SonarModelConfig c = Ideal();
  c.edge_echo_prob = 0.3;
  const SonarModel m(c);
  Rng rng(7);
  const auto none = [](Vec2, Vec2, double) -> std::optional<SurfaceHit> { return std::nullopt; };
  const std::vector<Vec2> edges{{1.5, 0.1}};
  int echoes = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) echoes += m.Fire({0, 0, 0}, none, edges, rng).echo ? 1 : 0;
  EXPECT_NEAR(double(echoes) / n, 0.3, 0.015);
}

TEST(SonarModel, EchoProbabilitySwitchesAtTheCriticalAngle) {
  const SonarModel m({});
  EXPECT_DOUBLE_EQ(m.EchoProbability(Angle::Degrees(5).radians()), 1.0);
  EXPECT_NEAR(m.EchoProbability(Angle::Degrees(20).radians()), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(m.EchoProbability(Angle::Degrees(40).radians()), 0.0);
}

TEST(SonarModel, NoiseIsGaussianWithTheConfiguredSigma) {
  SonarModelConfig c = Ideal();
  c.noise_sigma_m = 0.03;
  const SonarModel m(c);
  Rng rng(2);
  const int n = 20000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double e = m.Fire({0, 0, 0}, Plane({2, 0}, {-1, 0}), rng).range_m - 2.0;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.03 / std::sqrt(double(n)));
  EXPECT_NEAR(sd, 0.03, 0.0015);
}

TEST(SonarModel, DropoutAndFalseEchoRatesMatchTheirParameters) {
  SonarModelConfig c = Ideal();
  c.dropout_prob = 0.05;
  c.false_echo_rate_per_m = 0.02;
  const SonarModel m(c);
  Rng rng(3);
  const int n = 40000;
  int dropouts = 0, falses = 0;
  for (int i = 0; i < n; ++i) {
    const auto r = m.Fire({0, 0, 0}, Plane({2, 0}, {-1, 0}), rng);
    dropouts += r.cause == SonarMeasurement::Cause::kDropout;
    if (r.cause == SonarMeasurement::Cause::kFalseEcho) {
      ++falses;
      EXPECT_LT(r.range_m, 5.0);
    }
  }
  // Binomial 4-sigma bounds. A false echo may also replace a dropout (max range span 5 m).
  const double p_drop = 0.05 * std::exp(-0.02 * 5.0);
  EXPECT_NEAR(dropouts / double(n), p_drop, 4 * std::sqrt(p_drop * (1 - p_drop) / n));
  const double p_false = 0.95 * (1 - std::exp(-0.04)) + 0.05 * (1 - std::exp(-0.1));
  EXPECT_NEAR(falses / double(n), p_false, 4 * std::sqrt(p_false * (1 - p_false) / n));
}

TEST(SonarModel, MinOfFiveRemovesIsolatedDropoutsButPassesFalseEchoes) {
  // Statistical form of the paper's filter claim, on the model's own readings.
  SonarModelConfig c = Ideal();
  c.noise_sigma_m = 0.03;
  c.dropout_prob = 0.2;
  const SonarModel m(c);
  Rng rng(4);
  const int windows = 5000;
  int raw_dropouts = 0, filtered_dropouts = 0;
  for (int w = 0; w < windows; ++w) {
    MinOfNFilter f(1, {});
    for (int k = 0; k < 5; ++k) {
      const auto r = m.Fire({0, 0, 0}, Plane({2, 0}, {-1, 0}), rng);
      raw_dropouts += !r.echo;
      f.Add({0, r.range_m, r.echo, {}});
    }
    filtered_dropouts += *f.Filtered(0) > 4.9;
  }
  EXPECT_NEAR(raw_dropouts / (5.0 * windows), 0.2, 0.01);
  // Only five dropouts in a row survive: 0.2^5 = 3.2e-4, i.e. about 1.6 of 5000 windows.
  EXPECT_LE(filtered_dropouts, 8);

  // False short echoes: the minimum keeps them. P(window has one) = 1 - (1 - q)^5.
  SonarModelConfig fc = Ideal();
  fc.false_echo_rate_per_m = 0.05;  // q = 1 - exp(-0.1) = 0.095 at 2 m
  const SonarModel fm(fc);
  int short_windows = 0;
  for (int w = 0; w < windows; ++w) {
    MinOfNFilter f(1, {});
    for (int k = 0; k < 5; ++k) {
      const auto r = fm.Fire({0, 0, 0}, Plane({2, 0}, {-1, 0}), rng);
      f.Add({0, r.range_m, r.echo, {}});
    }
    short_windows += *f.Filtered(0) < 1.999;
  }
  const double q = 1 - std::exp(-0.1), p = 1 - std::pow(1 - q, 5);
  EXPECT_NEAR(short_windows / double(windows), p, 4 * std::sqrt(p * (1 - p) / windows));
}

TEST(SonarModel, ValidateNamesTheField) {
  SonarModelConfig c;
  c.rays = 0;
  try {
    SonarModel m(c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "sonar model: rays: must be in [1, 64]");
  }
}

}  // namespace
}  // namespace sv
