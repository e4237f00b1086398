#pragma once
// A portable, seedable random number generator. Every random choice in sonarvision takes one
// of these explicitly; distributions are our own so that results are identical across standard
// libraries (std::normal_distribution is not).

#include <cstdint>

namespace sv {

/// xoshiro256** seeded through SplitMix64. Copyable; Fork() derives independent streams.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1);

  std::uint64_t NextU64();
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Uniform integer in [0, n) without modulo bias; n must be > 0.
  std::uint64_t UniformInt(std::uint64_t n);
  /// Standard normal by the Marsaglia polar method (portable, deterministic).
  double Normal();
  double Normal(double mean, double sigma) { return mean + sigma * Normal(); }
  bool Bernoulli(double p) { return Uniform() < p; }
  /// A new generator whose stream depends on this one's seed and `stream`, not on its state.
  Rng Fork(std::uint64_t stream) const;

 private:
  std::uint64_t seed_;
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace sv
