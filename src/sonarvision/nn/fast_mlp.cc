#include "sonarvision/nn/fast_mlp.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include "sonarvision/nn/fast_mlp_kernel.h"

#include "sonarvision/core/error.h"
#include "sonarvision/core/rng.h"

namespace sv {
namespace fast_mlp {
namespace {

/// FastSigmoid on all lanes at once: the same float operations, four lanes per SSE2 register.
inline void SigmoidLanes(const float* in, float* out) {
#if defined(__SSE2__)
  const __m128 lo = _mm_set1_ps(-45.0f), hi = _mm_set1_ps(45.0f), one = _mm_set1_ps(1.0f);
  const __m128 nlog2e = _mm_set1_ps(-1.44269504f);
  const __m128 c1 = _mm_set1_ps(0.693147182f), c2 = _mm_set1_ps(0.240226507f),
               c3 = _mm_set1_ps(0.0555041087f), c4 = _mm_set1_ps(0.00961812911f),
               c5 = _mm_set1_ps(0.00133335581f);
  const __m128i bias = _mm_set1_epi32(127);
  for (std::size_t s = 0; s < kLanes; s += 4) {
    __m128 x = _mm_min_ps(hi, _mm_max_ps(lo, _mm_loadu_ps(in + s)));
    const __m128 t = _mm_mul_ps(x, nlog2e);
    __m128i ki = _mm_cvttps_epi32(t);
    const __m128 below = _mm_cmplt_ps(t, _mm_cvtepi32_ps(ki));  // truncation rounded up
    ki = _mm_add_epi32(ki, _mm_castps_si128(below));            // all-ones = -1
    const __m128 f = _mm_sub_ps(t, _mm_cvtepi32_ps(ki));
    __m128 p = _mm_add_ps(c4, _mm_mul_ps(f, c5));
    p = _mm_add_ps(c3, _mm_mul_ps(f, p));
    p = _mm_add_ps(c2, _mm_mul_ps(f, p));
    p = _mm_add_ps(c1, _mm_mul_ps(f, p));
    p = _mm_add_ps(one, _mm_mul_ps(f, p));
    const __m128 two_k = _mm_castsi128_ps(_mm_slli_epi32(_mm_add_epi32(ki, bias), 23));
    _mm_storeu_ps(out + s, _mm_div_ps(one, _mm_add_ps(one, _mm_mul_ps(two_k, p))));
  }
#else
  for (std::size_t s = 0; s < kLanes; ++s) out[s] = FastSigmoid(in[s]);
#endif
}

}  // namespace

void EpochSse2(Lanes& st) { EpochBody(st, SigmoidLanes); }

}  // namespace fast_mlp

using fast_mlp::kLanes;
using fast_mlp::Lanes;

FastMlpIsa FastMlpBestIsa() {
#if SV_FAST_MLP_WIDE
  if (__builtin_cpu_supports("avx512f")) return FastMlpIsa::kAvx512;
  if (__builtin_cpu_supports("avx2")) return FastMlpIsa::kAvx2;
#endif
  return FastMlpIsa::kSse2;
}

const char* ToString(FastMlpIsa isa) {
  switch (isa) {
    case FastMlpIsa::kAvx512:
      return "avx512";
    case FastMlpIsa::kAvx2:
      return "avx2";
    case FastMlpIsa::kSse2:
      return "sse2";
    case FastMlpIsa::kBest:
      break;
  }
  return "best";
}

std::vector<Mlp> MlpBatchTrainer::Train(
    const std::vector<const Dataset*>& sets, const MlpConfig& config,
    const std::set<int>& snapshots,
    const std::function<void(int, const std::vector<Mlp>&)>& on_epoch, FastMlpIsa config_isa,
    const std::vector<std::uint64_t>& lane_seeds, const std::vector<double>& lane_rates) {
  config.Validate();
  if (!lane_seeds.empty() && lane_seeds.size() != sets.size())
    throw InputError("mlp (fast): one seed per training set, or none");
  if (!lane_rates.empty() && lane_rates.size() != sets.size())
    throw InputError("mlp (fast): one learning rate per training set, or none");
  for (double r : lane_rates)
    if (!(r > 0 && r <= 1e3)) throw InputError("mlp (fast): learning rates must be in (0, 1000]");
  const std::size_t real = sets.size();
  if (real == 0 || real > kLanes) {
    throw InputError("mlp (fast): between 1 and " + std::to_string(kLanes) +
                     " training sets at once");
  }
  // Fixed-width lanes (padded lanes have weight 0 and never move) so every inner loop is a
  // whole number of SIMD registers.
  constexpr std::size_t S = kLanes;
  std::vector<Mlp> nets;
  std::vector<std::vector<std::vector<double>>> Xs(real);
  std::vector<std::vector<double>> Ys(real), Ws(real);
  for (std::size_t s = 0; s < real; ++s) {
    const Dataset& d = *sets[s];
    if (d.class_index < 0 || !d.class_attribute().nominal) {
      throw InputError("mlp (fast): needs a nominal class");
    }
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (!Dataset::IsMissing(d.ClassValue(i))) idx.push_back(i);
    }
    if (idx.empty()) throw InputError("mlp (fast): a training set has no class values");
    Rng rng = Rng(lane_seeds.empty() ? static_cast<std::uint64_t>(config.seed) + s : lane_seeds[s]);
    for (std::size_t j = idx.size() - 1; j > 0; --j) std::swap(idx[j], idx[rng.UniformInt(j + 1)]);
    nets.push_back(Mlp::Prepare(d, config, idx, &Xs[s], &Ys[s], &Ws[s]));
    if (nets.back().layers_ != nets.front().layers_) {
      throw InputError("mlp (fast): the training sets give different network shapes");
    }
    for (auto& l : nets.back().weights_) {
      for (auto& u : l) {
        for (double& w : u) w = rng.Uniform(-0.05, 0.05);
      }
    }
  }
  const std::vector<int>& layers = nets.front().layers_;
  const std::size_t L = layers.size() - 1;
  const int K = layers.back();
  std::size_t N = 0;
  for (const auto& x : Xs) N = std::max(N, x.size());
  // Lane-innermost (structure of arrays) float copies: X[n][i][s], weights W[l][j][i][s].
  std::vector<float> X(N * static_cast<std::size_t>(layers[0]) * S, 0.0f), mask(N * S, 0.0f);
  std::vector<int> Y(N * S, 0);
  for (std::size_t s = 0; s < real; ++s) {
    for (std::size_t n = 0; n < Xs[s].size(); ++n) {
      for (int i = 0; i < layers[0]; ++i) {
        X[(n * static_cast<std::size_t>(layers[0]) + static_cast<std::size_t>(i)) * S + s] =
            static_cast<float>(Xs[s][n][static_cast<std::size_t>(i)]);
      }
      Y[n * S + s] = static_cast<int>(Ys[s][n]);
      mask[n * S + s] = static_cast<float>(Ws[s][n]);  // instance weight; 0 past the lane's end
    }
  }
  // Targets (0/1 per class) and the active flag per instance and lane.
  std::vector<float> T(N * static_cast<std::size_t>(K) * S, 0.0f), active(N * S, 0.0f);
  for (std::size_t s = 0; s < real; ++s) {
    for (std::size_t n = 0; n < Xs[s].size(); ++n) {
      T[(n * static_cast<std::size_t>(K) + static_cast<std::size_t>(Y[n * S + s])) * S + s] = 1.0f;
      active[n * S + s] = mask[n * S + s] > 0.0f ? 1.0f : 0.0f;
    }
  }
  std::vector<std::vector<float>> W(L), dW(L), act(L + 1), delta(L + 1);
  std::vector<std::size_t> fan(L);
  for (std::size_t l = 0; l < L; ++l) {
    fan[l] = static_cast<std::size_t>(layers[l]) + 1;
    W[l].assign(static_cast<std::size_t>(layers[l + 1]) * fan[l] * S, 0.0f);
    dW[l].assign(W[l].size(), 0.0f);
    for (std::size_t s = 0; s < real; ++s) {
      for (std::size_t j = 0; j < static_cast<std::size_t>(layers[l + 1]); ++j) {
        for (std::size_t i = 0; i < fan[l]; ++i) {
          W[l][(j * fan[l] + i) * S + s] = static_cast<float>(nets[s].weights_[l][j][i]);
        }
      }
    }
  }
  for (std::size_t l = 0; l <= L; ++l) {
    act[l].assign(static_cast<std::size_t>(layers[l]) * S, 0.0f);
    delta[l].assign(static_cast<std::size_t>(layers[l]) * S, 0.0f);
  }
  Lanes st;
  st.layers = layers;
  st.L = L;
  st.N = N;
  st.K = K;
  st.mom = static_cast<float>(config.momentum);
  st.X = std::move(X);
  st.mask = std::move(mask);
  st.T = std::move(T);
  st.active = std::move(active);
  st.W = std::move(W);
  st.dW = std::move(dW);
  st.act = std::move(act);
  st.delta = std::move(delta);
  st.fan = fan;
  auto sync = [&] {
    for (std::size_t s = 0; s < real; ++s) {
      for (std::size_t l = 0; l < L; ++l) {
        for (std::size_t j = 0; j < static_cast<std::size_t>(layers[l + 1]); ++j) {
          for (std::size_t i = 0; i < fan[l]; ++i) {
            nets[s].weights_[l][j][i] = st.W[l][(j * fan[l] + i) * S + s];
          }
        }
      }
    }
  };
  const FastMlpIsa isa = config_isa == FastMlpIsa::kBest ? FastMlpBestIsa() : config_isa;
  if ((isa == FastMlpIsa::kAvx512 && FastMlpBestIsa() != FastMlpIsa::kAvx512) ||
      (isa == FastMlpIsa::kAvx2 && FastMlpBestIsa() == FastMlpIsa::kSse2))
    throw InputError(std::string("mlp (fast): this CPU has no ") + ToString(isa));
  for (int epoch = 1; epoch <= config.epochs; ++epoch) {
    for (std::size_t k = 0; k < S; ++k) {  // padded lanes: any rate (their mask is 0)
      const double rate = lane_rates.empty() || k >= real ? config.learning_rate : lane_rates[k];
      st.lr[k] = static_cast<float>(rate);
      if (config.decay) st.lr[k] /= static_cast<float>(epoch);
    }
    switch (isa) {
#if SV_FAST_MLP_WIDE
      case FastMlpIsa::kAvx512:
        fast_mlp::EpochAvx512(st);
        break;
      case FastMlpIsa::kAvx2:
        fast_mlp::EpochAvx2(st);
        break;
#endif
      default:
        fast_mlp::EpochSse2(st);
    }
    if (on_epoch && (snapshots.empty() || snapshots.count(epoch))) {
      sync();
      for (auto& net : nets) net.epochs_trained_ = epoch;
      on_epoch(epoch, nets);
    }
  }
  sync();
  for (std::size_t k = 0; k < nets.size(); ++k) {
    nets[k].epochs_trained_ = config.epochs;
    nets[k].learning_rate_used_ = lane_rates.empty() ? config.learning_rate : lane_rates[k];
  }
  return nets;
}

}  // namespace sv
