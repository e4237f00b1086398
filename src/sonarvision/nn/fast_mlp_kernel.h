#pragma once
// The fast trainer's kernel, shared by its instruction-set variants (fast_mlp.cc: SSE2, the
// x86-64 baseline; fast_mlp_avx2.cc and fast_mlp_avx512.cc, compiled with -mavx2 / -mavx512f and
// chosen at run time). Internal to the nn module.

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sv::fast_mlp {

inline constexpr std::size_t kLanes = 16;

// The lanes' float state: lane-innermost (structure of arrays) copies of the inputs X[n][i][s],
// targets, instance weights and weights W[l][j][i][s], with momentum dW and the activations.
struct Lanes {
  std::vector<int> layers;
  std::size_t L = 0, N = 0;
  int K = 0;
  float mom = 0;
  std::vector<float> X, mask, T, active;
  std::vector<std::vector<float>> W, dW, act, delta;
  std::vector<std::size_t> fan;
  float lr[kLanes] = {};  ///< this epoch's learning rate per lane
};

void EpochSse2(Lanes& st);
void EpochAvx2(Lanes& st);    // only where the CPU has AVX2
void EpochAvx512(Lanes& st);  // only where the CPU has AVX-512F

namespace {

// 1 / (1 + e^-x) in float: e^-x = 2^(-x log2 e) split into 2^k (built in the exponent bits)
// and 2^f, f in [0, 1), by a degree-5 polynomial (relative error about 2e-7). Clamped at +-45
// like the exact unit. Written lane-wise so that the compiler vectorises it.
inline float FastSigmoid(float x) {
  x = std::min(45.0f, std::max(-45.0f, x));
  const float t = -x * 1.44269504f;
  // floor without a library call (SSE2 has no rounding instruction): truncate, then fix.
  std::int32_t ki = static_cast<std::int32_t>(t);
  ki -= t < static_cast<float>(ki) ? 1 : 0;
  const float fl = static_cast<float>(ki);
  const float f = t - fl;
  const float p =
      1.0f +
      f * (0.693147182f +
           f * (0.240226507f + f * (0.0555041087f + f * (0.00961812911f + f * 0.00133335581f))));
  const float two_k = std::bit_cast<float>((ki + 127) << 23);
  return 1.0f / (1.0f + two_k * p);
}

// One epoch on every lane. Every loop over the lanes is element-wise (no sum across lanes, no
// reassociation, no fused multiply-add: these files are compiled with -ffp-contract=off), so
// each instruction set gives the same floats bit for bit; only the register width differs.
// In an unnamed namespace: each kernel file compiles its own copy with its own flags.
template <typename Sigmoid>
inline void EpochBody(Lanes& st, Sigmoid sigmoid) {
  constexpr std::size_t S = kLanes;
  const float mom = st.mom;
  for (std::size_t n = 0; n < st.N; ++n) {
    const float* x0 = &st.X[n * static_cast<std::size_t>(st.layers[0]) * S];
    for (std::size_t l = 0; l < st.L; ++l) {
      const float* a = l == 0 ? x0 : st.act[l].data();
      const std::size_t units = static_cast<std::size_t>(st.layers[l + 1]), f = st.fan[l];
      float* __restrict out = st.act[l + 1].data();
      const float* __restrict w = st.W[l].data();
      for (std::size_t j = 0; j < units; ++j) {
        const float* __restrict wj = w + j * f * S;
        float acc[S];
        for (std::size_t s = 0; s < S; ++s) acc[s] = wj[s];
        for (std::size_t i = 0; i + 1 < f; ++i) {
          const float* __restrict ai = a + i * S;
          const float* __restrict wi = wj + (i + 1) * S;
          for (std::size_t s = 0; s < S; ++s) acc[s] += ai[s] * wi[s];
        }
        sigmoid(acc, out + j * S);
      }
    }
    // Output deltas against 0/1 targets.
    const float* __restrict tn = &st.T[n * static_cast<std::size_t>(st.K) * S];
    for (int k = 0; k < st.K; ++k) {
      const float* __restrict o = &st.act[st.L][static_cast<std::size_t>(k) * S];
      const float* __restrict t = tn + static_cast<std::size_t>(k) * S;
      float* __restrict dk = &st.delta[st.L][static_cast<std::size_t>(k) * S];
      for (std::size_t s = 0; s < S; ++s) dk[s] = (t[s] - o[s]) * o[s] * (1.0f - o[s]);
    }
    for (std::size_t l = st.L - 1; l >= 1; --l) {
      const std::size_t units = static_cast<std::size_t>(st.layers[l + 1]), f = st.fan[l];
      for (std::size_t j = 0; j < static_cast<std::size_t>(st.layers[l]); ++j) {
        float acc[S] = {};
        for (std::size_t k = 0; k < units; ++k) {
          const float* __restrict dk = &st.delta[l + 1][k * S];
          const float* __restrict wk = &st.W[l][(k * f + j + 1) * S];
          for (std::size_t s = 0; s < S; ++s) acc[s] += dk[s] * wk[s];
        }
        const float* __restrict aj = &st.act[l][j * S];
        float* __restrict dj = &st.delta[l][j * S];
        for (std::size_t s = 0; s < S; ++s) dj[s] = acc[s] * aj[s] * (1.0f - aj[s]);
      }
    }
    const float* __restrict m = &st.mask[n * S];
    const float* __restrict on = &st.active[n * S];
    for (std::size_t l = 0; l < st.L; ++l) {
      const float* a = l == 0 ? x0 : st.act[l].data();
      const std::size_t units = static_cast<std::size_t>(st.layers[l + 1]), f = st.fan[l];
      for (std::size_t j = 0; j < units; ++j) {
        const float* __restrict dj = &st.delta[l + 1][j * S];
        float lt[S];
        for (std::size_t s = 0; s < S; ++s) lt[s] = st.lr[s] * m[s] * dj[s];
        // Past a lane's last instance (on = 0) its weights and momentum stand still.
        for (std::size_t i = 0; i < f; ++i) {
          float* __restrict w = &st.W[l][(j * f + i) * S];
          float* __restrict dw = &st.dW[l][(j * f + i) * S];
          if (i == 0) {
            for (std::size_t s = 0; s < S; ++s) {
              const float c = lt[s] + mom * dw[s];
              w[s] += on[s] * c;
              dw[s] = on[s] * c + (1.0f - on[s]) * dw[s];
            }
          } else {
            const float* __restrict ai = a + (i - 1) * S;
            for (std::size_t s = 0; s < S; ++s) {
              const float c = lt[s] * ai[s] + mom * dw[s];
              w[s] += on[s] * c;
              dw[s] = on[s] * c + (1.0f - on[s]) * dw[s];
            }
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace sv::fast_mlp
