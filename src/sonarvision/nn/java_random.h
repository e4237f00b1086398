#pragma once
// java.util.Random, bit for bit (a 48-bit linear congruential generator), so that shuffles and
// weight initialisations match Weka's.

#include <cstdint>

namespace sv {

class JavaRandom {
 public:
  explicit JavaRandom(std::int64_t seed) { SetSeed(seed); }
  void SetSeed(std::int64_t seed) {
    seed_ = (static_cast<std::uint64_t>(seed) ^ kMultiplier) & kMask;
  }
  std::int32_t Next(int bits) {
    seed_ = (seed_ * kMultiplier + kAddend) & kMask;
    return static_cast<std::int32_t>(static_cast<std::int64_t>(seed_) >> (48 - bits));
  }
  /// Uniform in [0, bound), bound > 0 (Java's algorithm, including its rejection loop).
  std::int32_t NextInt(std::int32_t bound) {
    if ((bound & -bound) == bound) {
      return static_cast<std::int32_t>((static_cast<std::int64_t>(bound) * Next(31)) >> 31);
    }
    std::int32_t bits, val;
    do {
      bits = Next(31);
      val = bits % bound;
    } while (static_cast<std::int32_t>(
                 static_cast<std::uint32_t>(bits) - static_cast<std::uint32_t>(val) +
                 static_cast<std::uint32_t>(bound - 1)) < 0);  // Java's int overflow
    return val;
  }
  double NextDouble() {
    return static_cast<double>((static_cast<std::int64_t>(Next(26)) << 27) + Next(27)) * 0x1.0p-53;
  }

 private:
  static constexpr std::uint64_t kMultiplier = 0x5DEECE66DULL;
  static constexpr std::uint64_t kAddend = 0xBULL;
  static constexpr std::uint64_t kMask = (std::uint64_t{1} << 48) - 1;
  std::uint64_t seed_;
};

}  // namespace sv
