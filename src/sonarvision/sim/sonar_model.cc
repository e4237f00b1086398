#include "sonarvision/sim/sonar_model.h"

#include <cmath>
#include <string>

#include "sonarvision/core/error.h"

namespace sv {

void SonarModelConfig::Validate() const {
  auto bad = [](const std::string& field, const std::string& rule) {
    throw InputError("sonar model: " + field + ": " + rule);
  };
  if (!(min_range_m >= 0.0)) bad("min_range_m", "must be >= 0");
  if (!(max_range_m > min_range_m)) bad("max_range_m", "must be > min_range_m");
  if (!(cone.radians() >= 0.0 && cone.radians() < kPi)) bad("cone", "must be in [0, 180) deg");
  if (rays < 1 || rays > 64) bad("rays", "must be in [1, 64]");
  if (!(critical_incidence.radians() > 0.0 && critical_incidence.radians() <= kPi / 2)) {
    bad("critical_incidence", "must be in (0, 90] deg");
  }
  if (!(incidence_softness.radians() >= 0.0)) bad("incidence_softness", "must be >= 0");
  if (!(dropout_prob >= 0.0 && dropout_prob <= 1.0)) bad("dropout_prob", "must be in [0, 1]");
  if (!(noise_sigma_m >= 0.0)) bad("noise_sigma_m", "must be >= 0");
  if (!(false_echo_rate_per_m >= 0.0)) bad("false_echo_rate_per_m", "must be >= 0");
  if (firing_interval <= Duration::zero()) bad("firing_interval", "must be > 0");
  if (!(edge_range_m >= 0.0)) bad("edge_range_m", "must be >= 0");
  if (!(edge_echo_prob >= 0.0 && edge_echo_prob <= 1.0)) bad("edge_echo_prob", "must be in [0, 1]");
}

SonarModel::SonarModel(SonarModelConfig config) : config_(config) {
  config_.Validate();
  const int n = config_.rays;
  for (int i = 0; i < n; ++i) {
    const double off = n == 1 ? 0.0 : config_.cone.radians() * (double(i) / (n - 1) - 0.5);
    ray_offsets_.push_back(UnitFromAngle(off));
  }
  // EchoProbability is exactly 1 below crit - 14 soft and exactly 0 above crit + 14 soft.
  const double crit = config_.critical_incidence.radians();
  const double band = 14.0 * config_.incidence_softness.radians();
  cos_always_ = std::cos(std::max(0.0, crit - band));
  cos_never_ = crit + band >= kPi / 2 ? -1.0 : std::cos(crit + band);
  cos_half_cone_ = std::cos(config_.cone.radians() / 2);
}

double SonarModel::EchoProbability(double incidence_rad) const {
  const double crit = config_.critical_incidence.radians();
  const double soft = config_.incidence_softness.radians();
  if (soft <= 0.0) return incidence_rad <= crit ? 1.0 : 0.0;
  const double z = (incidence_rad - crit) / soft;
  if (z < -14) return 1.0;  // within 1e-6 of certain: skip the random draw
  if (z > 14) return 0.0;
  return 1.0 / (1.0 + std::exp(z));
}

}  // namespace sv
