// The fast trainer's epoch with AVX2 (eight lanes per register): compiled with -mavx2 and
// called only when the CPU has it (FastMlpBestIsa).

#include <immintrin.h>

#include "sonarvision/nn/fast_mlp_kernel.h"

namespace sv::fast_mlp {
namespace {

// The same operations as SigmoidLanes, eight lanes per AVX2 register.
inline void SigmoidLanesAvx2(const float* in, float* out) {
  const __m256 lo = _mm256_set1_ps(-45.0f), hi = _mm256_set1_ps(45.0f), one = _mm256_set1_ps(1.0f);
  const __m256 nlog2e = _mm256_set1_ps(-1.44269504f);
  const __m256 c1 = _mm256_set1_ps(0.693147182f), c2 = _mm256_set1_ps(0.240226507f),
               c3 = _mm256_set1_ps(0.0555041087f), c4 = _mm256_set1_ps(0.00961812911f),
               c5 = _mm256_set1_ps(0.00133335581f);
  const __m256i bias = _mm256_set1_epi32(127);
  for (std::size_t s = 0; s < kLanes; s += 8) {
    const __m256 x = _mm256_min_ps(hi, _mm256_max_ps(lo, _mm256_loadu_ps(in + s)));
    const __m256 t = _mm256_mul_ps(x, nlog2e);
    __m256i ki = _mm256_cvttps_epi32(t);
    const __m256 below = _mm256_cmp_ps(t, _mm256_cvtepi32_ps(ki), _CMP_LT_OQ);
    ki = _mm256_add_epi32(ki, _mm256_castps_si256(below));
    const __m256 f = _mm256_sub_ps(t, _mm256_cvtepi32_ps(ki));
    __m256 p = _mm256_add_ps(c4, _mm256_mul_ps(f, c5));
    p = _mm256_add_ps(c3, _mm256_mul_ps(f, p));
    p = _mm256_add_ps(c2, _mm256_mul_ps(f, p));
    p = _mm256_add_ps(c1, _mm256_mul_ps(f, p));
    p = _mm256_add_ps(one, _mm256_mul_ps(f, p));
    const __m256 two_k = _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_add_epi32(ki, bias), 23));
    _mm256_storeu_ps(out + s, _mm256_div_ps(one, _mm256_add_ps(one, _mm256_mul_ps(two_k, p))));
  }
}

}  // namespace

void EpochAvx2(Lanes& st) { EpochBody(st, SigmoidLanesAvx2); }

}  // namespace sv::fast_mlp
