#pragma once
// A Pioneer-class ultrasonic range sensor model: a cone sampled by several rays, a specular
// (incidence-angle) no-echo rule, random dropouts, Gaussian range noise and rare false short
// echoes. Defaults and their sources are listed in docs/sonar-model.md.

#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "sonarvision/core/geometry.h"
#include "sonarvision/core/rng.h"
#include "sonarvision/core/time.h"
#include "sonarvision/sim/occupancy_grid.h"

namespace sv {

struct SonarModelConfig {
  double min_range_m = 0.1;         ///< MobileSim / Stage
  double max_range_m = 5.0;         ///< ArSonarDevice max range; also the no-echo value
  Angle cone = Angle::Degrees(30);  ///< full beam width (Stage, ARNL SonarAperture)
  int rays = 5;                     ///< rays sampling the cone
  /// Beyond this incidence angle the reflection is specular and no echo returns
  /// (ARNL SonarIncidenceLimit 15 deg, Webots 22.5 deg).
  Angle critical_incidence = Angle::Degrees(20);
  /// Width of the transition around the critical angle (logistic scale); 0 = a hard step.
  Angle incidence_softness = Angle::Degrees(1);
  bool incidence_model = true;  ///< off: every hit echoes (as Stage)
  double dropout_prob = 0.02;   ///< random missed echo per reading (reads max range)
  double noise_sigma_m = 0.03;  ///< Gaussian range noise (ARNL SonarSigma 30 mm)
  /// False short echoes: probability 1 - exp(-rate * r) of a spurious reading uniform in
  /// [min, r] before the true range r (ARNL SonarLambdaF 2e-5 /mm = 0.02 /m).
  double false_echo_rate_per_m = 0.02;
  Duration firing_interval = std::chrono::milliseconds(40);  ///< one transducer after another
  /// Edge and corner echoes: a wall end or corner inside the cone and in line of sight acts as
  /// a point reflector that echoes whatever the incidence on the walls meeting there (the
  /// diffraction "edges" and retro-reflecting corners of Kuc & Siegel and Leonard &
  /// Durrant-Whyte). Weaker than a plane's echo, so heard only up to `edge_range_m`, and with
  /// probability `edge_echo_prob` per firing.
  bool edge_echoes = true;
  double edge_range_m = 3.0;
  double edge_echo_prob = 0.8;

  void Validate() const;
};

/// The geometric part: what a ray meets. Implemented by the simulator's scene.
using RayCaster = std::function<std::optional<SurfaceHit>(Vec2 origin, Vec2 dir, double max_m)>;

/// Result of one firing, with the ground truth for tests and metrics.
struct SonarMeasurement {
  double range_m = 0.0;
  bool echo = false;
  double true_range_m = 0.0;  ///< nearest echoing surface in the cone (max if none)
  enum class Cause { kEcho, kNoSurface, kSpecular, kDropout, kFalseEcho } cause = Cause::kEcho;
};

class SonarModel {
 public:
  explicit SonarModel(SonarModelConfig config);
  const SonarModelConfig& config() const { return config_; }

  /// Fires one transducer at `pose` (world frame) through `cast`, using `rng` for every random
  /// choice.
  template <typename Cast>
  SonarMeasurement Fire(const Pose2& pose, Cast&& cast, Rng& rng) const {
    return Fire(pose, cast, std::span<const Vec2>{}, rng);
  }
  /// As above, with the world's edge and corner points (wall ends) as point reflectors.
  template <typename Cast>
  SonarMeasurement Fire(const Pose2& pose, Cast&& cast, std::span<const Vec2> edges,
                        Rng& rng) const;

  /// Probability that a surface seen at `incidence_rad` returns an echo.
  double EchoProbability(double incidence_rad) const;

 private:
  /// What one firing's rays and edges returned: the nearest echo (max range if none), and
  /// whether anything was met and whether anything echoed.
  struct Echoes {
    double best;
    bool any_surface = false, any_echo = false;
  };
  /// The cone's rays from `origin` around `axis`, each hit echoing by the incidence model.
  template <typename Cast>
  void FireRays(Vec2 origin, Vec2 axis, Cast& cast, Rng& rng, Echoes* echoes) const;
  /// The edges inside the beam, nearer than the best echo and in line of sight.
  template <typename Cast>
  void EdgeEchoes(Vec2 origin, Vec2 axis, Cast& cast, std::span<const Vec2> edges, Rng& rng,
                  Echoes* echoes) const;
  /// The reading of a firing: its true range, then dropout, range noise and false echoes.
  SonarMeasurement Measure(const Echoes& echoes, Rng& rng) const;

  SonarModelConfig config_;
  std::vector<Vec2> ray_offsets_;  // unit vectors of the rays relative to the beam axis
  double cos_always_ = 1.0;        // cos of the incidence below which an echo is certain
  double cos_never_ = 0.0;         // cos of the incidence beyond which it is impossible
  double cos_half_cone_ = 1.0;     // an edge is inside the beam when cos(angle) >= this
};

template <typename Cast>
void SonarModel::FireRays(Vec2 origin, Vec2 axis, Cast& cast, Rng& rng, Echoes* echoes) const {
  const SonarModelConfig& c = config_;
  for (const Vec2& off : ray_offsets_) {
    const Vec2 dir{axis.x * off.x - axis.y * off.y, axis.y * off.x + axis.x * off.y};
    const std::optional<SurfaceHit> hit = cast(origin, dir, c.max_range_m);
    if (!hit) continue;
    echoes->any_surface = true;
    if (c.incidence_model) {
      const double cosang = std::min(1.0, std::abs(Dot(dir, hit->normal)));
      // Outside the transition band the answer is certain: no acos, no random draw.
      if (cosang < cos_never_) continue;
      if (cosang < cos_always_) {
        const double p = EchoProbability(std::acos(cosang));
        if (p < 1.0 && !(p > 0.0 && rng.Uniform() < p)) continue;
      }
    }
    echoes->any_echo = true;
    echoes->best = std::min(echoes->best, hit->distance_m);
  }
}

template <typename Cast>
void SonarModel::EdgeEchoes(Vec2 origin, Vec2 axis, Cast& cast, std::span<const Vec2> edges,
                            Rng& rng, Echoes* echoes) const {
  const SonarModelConfig& c = config_;
  const double reach2 = c.edge_range_m * c.edge_range_m;
  for (const Vec2& e : edges) {
    const Vec2 d = e - origin;
    const double r2 = Dot(d, d);
    if (r2 > reach2 || r2 < 1e-12) continue;
    const double r = std::sqrt(r2);
    if (r >= echoes->best || Dot(d, axis) < cos_half_cone_ * r) continue;  // farther, off beam
    const Vec2 dir = d * (1.0 / r);
    // In line of sight: nothing nearer than the edge itself along the way (the walls that
    // meet at it end there, so they stop the ray at about r).
    const std::optional<SurfaceHit> hit = cast(origin, dir, r);
    if (hit && hit->distance_m < r - 0.02) continue;
    echoes->any_surface = true;
    if (!rng.Bernoulli(c.edge_echo_prob)) continue;
    echoes->any_echo = true;
    echoes->best = r;
  }
}

inline SonarMeasurement SonarModel::Measure(const Echoes& echoes, Rng& rng) const {
  const SonarModelConfig& c = config_;
  SonarMeasurement m;
  m.true_range_m = echoes.any_echo ? std::max(echoes.best, c.min_range_m) : c.max_range_m;
  m.echo = echoes.any_echo;
  m.cause = echoes.any_echo ? SonarMeasurement::Cause::kEcho
                            : (echoes.any_surface ? SonarMeasurement::Cause::kSpecular
                                                  : SonarMeasurement::Cause::kNoSurface);
  m.range_m = m.true_range_m;
  if (m.echo && rng.Bernoulli(c.dropout_prob)) {
    m.echo = false;
    m.range_m = c.max_range_m;
    m.cause = SonarMeasurement::Cause::kDropout;
  }
  if (m.echo)
    m.range_m =
        std::clamp(m.range_m + rng.Normal(0.0, c.noise_sigma_m), c.min_range_m, c.max_range_m);
  // A false short echo can arrive before the true one (or instead of none).
  const double span = m.echo ? m.range_m : c.max_range_m;
  if (c.false_echo_rate_per_m > 0.0 &&
      rng.Uniform() < 1.0 - std::exp(-c.false_echo_rate_per_m * span)) {
    m.range_m = rng.Uniform(c.min_range_m, span);
    m.echo = true;
    m.cause = SonarMeasurement::Cause::kFalseEcho;
  }
  return m;
}

template <typename Cast>
SonarMeasurement SonarModel::Fire(const Pose2& pose, Cast&& cast, std::span<const Vec2> edges,
                                  Rng& rng) const {
  const Vec2 origin = pose.position();
  const Vec2 axis = UnitFromAngle(pose.heading_rad);
  Echoes echoes{config_.max_range_m};
  FireRays(origin, axis, cast, rng, &echoes);
  if (config_.edge_echoes) EdgeEchoes(origin, axis, cast, edges, rng, &echoes);
  return Measure(echoes, rng);
}

}  // namespace sv
