// The fast trainer's epoch with AVX-512F (all sixteen lanes in one register): compiled with
// -mavx512f and called only when the CPU has it (FastMlpBestIsa).

#include <immintrin.h>

#include "sonarvision/nn/fast_mlp_kernel.h"

namespace sv::fast_mlp {
namespace {

// And sixteen per AVX-512 register (all the lanes at once).
inline void SigmoidLanesAvx512(const float* in, float* out) {
  static_assert(kLanes == 16);
  const __m512 one = _mm512_set1_ps(1.0f);
  const __m512 x = _mm512_min_ps(_mm512_set1_ps(45.0f),
                                 _mm512_max_ps(_mm512_set1_ps(-45.0f), _mm512_loadu_ps(in)));
  const __m512 t = _mm512_mul_ps(x, _mm512_set1_ps(-1.44269504f));
  __m512i ki = _mm512_cvttps_epi32(t);
  const __mmask16 below = _mm512_cmp_ps_mask(t, _mm512_cvtepi32_ps(ki), _CMP_LT_OQ);
  ki = _mm512_mask_sub_epi32(ki, below, ki, _mm512_set1_epi32(1));
  const __m512 f = _mm512_sub_ps(t, _mm512_cvtepi32_ps(ki));
  __m512 p = _mm512_add_ps(_mm512_set1_ps(0.00961812911f),
                           _mm512_mul_ps(f, _mm512_set1_ps(0.00133335581f)));
  p = _mm512_add_ps(_mm512_set1_ps(0.0555041087f), _mm512_mul_ps(f, p));
  p = _mm512_add_ps(_mm512_set1_ps(0.240226507f), _mm512_mul_ps(f, p));
  p = _mm512_add_ps(_mm512_set1_ps(0.693147182f), _mm512_mul_ps(f, p));
  p = _mm512_add_ps(one, _mm512_mul_ps(f, p));
  const __m512 two_k =
      _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_add_epi32(ki, _mm512_set1_epi32(127)), 23));
  _mm512_storeu_ps(out, _mm512_div_ps(one, _mm512_add_ps(one, _mm512_mul_ps(two_k, p))));
}

}  // namespace

void EpochAvx512(Lanes& st) { EpochBody(st, SigmoidLanesAvx512); }

}  // namespace sv::fast_mlp
