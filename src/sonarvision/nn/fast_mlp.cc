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

namespace {

// One lane's training rows as Mlp::Prepare encodes them, in double precision.
struct LaneRows {
  std::vector<std::vector<double>> X;
  std::vector<double> Y, W;
};

void CheckLaneArguments(std::size_t sets, const std::vector<std::uint64_t>& lane_seeds,
                        const std::vector<double>& lane_rates) {
  if (!lane_seeds.empty() && lane_seeds.size() != sets)
    throw InputError("mlp (fast): one seed per training set, or none");
  if (!lane_rates.empty() && lane_rates.size() != sets)
    throw InputError("mlp (fast): one learning rate per training set, or none");
  for (double r : lane_rates)
    if (!(r > 0 && r <= 1e3)) throw InputError("mlp (fast): learning rates must be in (0, 1000]");
  if (sets == 0 || sets > kLanes) {
    throw InputError("mlp (fast): between 1 and " + std::to_string(kLanes) +
                     " training sets at once");
  }
}

// The rows lane-innermost (structure of arrays) in float: inputs X[n][i][s], 0/1 targets
// T[n][k][s], the instance weight as mask[n][s] (0 past the lane's end) and active[n][s], 1
// while the lane has an instance of weight > 0. Lanes without a set stay 0.
void LoadRows(const std::vector<LaneRows>& rows, Lanes* st) {
  constexpr std::size_t S = kLanes;
  const auto inputs = static_cast<std::size_t>(st->layers[0]);
  const auto K = static_cast<std::size_t>(st->K);
  st->N = 0;
  for (const LaneRows& r : rows) st->N = std::max(st->N, r.X.size());
  const std::size_t N = st->N;
  st->X.assign(N * inputs * S, 0.0f);
  st->mask.assign(N * S, 0.0f);
  st->T.assign(N * K * S, 0.0f);
  st->active.assign(N * S, 0.0f);
  for (std::size_t s = 0; s < rows.size(); ++s) {
    for (std::size_t n = 0; n < rows[s].X.size(); ++n) {
      for (std::size_t i = 0; i < inputs; ++i) {
        st->X[(n * inputs + i) * S + s] = static_cast<float>(rows[s].X[n][i]);
      }
      const auto y = static_cast<std::size_t>(static_cast<int>(rows[s].Y[n]));
      st->mask[n * S + s] = static_cast<float>(rows[s].W[n]);
      st->T[(n * K + y) * S + s] = 1.0f;
      st->active[n * S + s] = st->mask[n * S + s] > 0.0f ? 1.0f : 0.0f;
    }
  }
}

// The instruction set to run: the widest the CPU has for kBest, else the one asked for, which
// the CPU must have.
FastMlpIsa ResolveIsa(FastMlpIsa requested) {
  const FastMlpIsa isa = requested == FastMlpIsa::kBest ? FastMlpBestIsa() : requested;
  if ((isa == FastMlpIsa::kAvx512 && FastMlpBestIsa() != FastMlpIsa::kAvx512) ||
      (isa == FastMlpIsa::kAvx2 && FastMlpBestIsa() == FastMlpIsa::kSse2))
    throw InputError(std::string("mlp (fast): this CPU has no ") + ToString(isa));
  return isa;
}

// This epoch's learning rate per lane (divided by the epoch with decay); padded lanes take
// config's rate, which never matters (their mask is 0).
void SetLaneRates(const MlpConfig& config, const std::vector<double>& lane_rates, std::size_t real,
                  int epoch, Lanes* st) {
  for (std::size_t k = 0; k < kLanes; ++k) {
    const double rate = lane_rates.empty() || k >= real ? config.learning_rate : lane_rates[k];
    st->lr[k] = static_cast<float>(rate);
    if (config.decay) st->lr[k] /= static_cast<float>(epoch);
  }
}

void RunEpoch(FastMlpIsa isa, Lanes& st) {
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
}

}  // namespace

Mlp MlpBatchTrainer::PrepareLane(const Dataset& d, const MlpConfig& config, std::uint64_t seed,
                                 std::vector<std::vector<double>>* X, std::vector<double>* Y,
                                 std::vector<double>* W) {
  if (d.class_index < 0 || !d.class_attribute().nominal) {
    throw InputError("mlp (fast): needs a nominal class");
  }
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!Dataset::IsMissing(d.ClassValue(i))) idx.push_back(i);
  }
  if (idx.empty()) throw InputError("mlp (fast): a training set has no class values");
  Rng rng = Rng(seed);
  for (std::size_t j = idx.size() - 1; j > 0; --j) std::swap(idx[j], idx[rng.UniformInt(j + 1)]);
  Mlp net = Mlp::Prepare(d, config, idx, X, Y, W);
  for (auto& l : net.weights_) {
    for (auto& u : l) {
      for (double& w : u) w = rng.Uniform(-0.05, 0.05);
    }
  }
  return net;
}

void MlpBatchTrainer::LoadWeights(const std::vector<Mlp>& nets, Lanes* st) {
  constexpr std::size_t S = kLanes;
  const std::vector<int>& layers = st->layers;
  const std::size_t L = st->L;
  st->W.assign(L, {});
  st->dW.assign(L, {});
  st->fan.assign(L, 0);
  for (std::size_t l = 0; l < L; ++l) {
    const std::size_t fan = static_cast<std::size_t>(layers[l]) + 1;
    st->fan[l] = fan;
    st->W[l].assign(static_cast<std::size_t>(layers[l + 1]) * fan * S, 0.0f);
    st->dW[l].assign(st->W[l].size(), 0.0f);
    for (std::size_t s = 0; s < nets.size(); ++s) {
      for (std::size_t j = 0; j < static_cast<std::size_t>(layers[l + 1]); ++j) {
        for (std::size_t i = 0; i < fan; ++i) {
          st->W[l][(j * fan + i) * S + s] = static_cast<float>(nets[s].weights_[l][j][i]);
        }
      }
    }
  }
  st->act.assign(L + 1, {});
  st->delta.assign(L + 1, {});
  for (std::size_t l = 0; l <= L; ++l) {
    st->act[l].assign(static_cast<std::size_t>(layers[l]) * S, 0.0f);
    st->delta[l].assign(static_cast<std::size_t>(layers[l]) * S, 0.0f);
  }
}

void MlpBatchTrainer::StoreWeights(const Lanes& st, std::vector<Mlp>* nets) {
  constexpr std::size_t S = kLanes;
  for (std::size_t s = 0; s < nets->size(); ++s) {
    for (std::size_t l = 0; l < st.L; ++l) {
      for (std::size_t j = 0; j < static_cast<std::size_t>(st.layers[l + 1]); ++j) {
        for (std::size_t i = 0; i < st.fan[l]; ++i) {
          (*nets)[s].weights_[l][j][i] = st.W[l][(j * st.fan[l] + i) * S + s];
        }
      }
    }
  }
}

std::vector<Mlp> MlpBatchTrainer::Train(
    const std::vector<const Dataset*>& sets, const MlpConfig& config,
    const std::set<int>& snapshots,
    const std::function<void(int, const std::vector<Mlp>&)>& on_epoch, FastMlpIsa config_isa,
    const std::vector<std::uint64_t>& lane_seeds, const std::vector<double>& lane_rates) {
  config.Validate();
  CheckLaneArguments(sets.size(), lane_seeds, lane_rates);
  const std::size_t real = sets.size();
  std::vector<Mlp> nets;
  std::vector<LaneRows> rows(real);
  for (std::size_t s = 0; s < real; ++s) {
    const std::uint64_t seed =
        lane_seeds.empty() ? static_cast<std::uint64_t>(config.seed) + s : lane_seeds[s];
    nets.push_back(PrepareLane(*sets[s], config, seed, &rows[s].X, &rows[s].Y, &rows[s].W));
    if (nets.back().layers_ != nets.front().layers_) {
      throw InputError("mlp (fast): the training sets give different network shapes");
    }
  }
  // Fixed-width lanes (padded lanes have weight 0 and never move) so every inner loop is a
  // whole number of SIMD registers.
  Lanes st;
  st.layers = nets.front().layers_;
  st.L = st.layers.size() - 1;
  st.K = st.layers.back();
  st.mom = static_cast<float>(config.momentum);
  LoadRows(rows, &st);
  LoadWeights(nets, &st);
  const FastMlpIsa isa = ResolveIsa(config_isa);
  for (int epoch = 1; epoch <= config.epochs; ++epoch) {
    SetLaneRates(config, lane_rates, real, epoch, &st);
    RunEpoch(isa, st);
    if (on_epoch && (snapshots.empty() || snapshots.count(epoch))) {
      StoreWeights(st, &nets);
      for (auto& net : nets) net.epochs_trained_ = epoch;
      on_epoch(epoch, nets);
    }
  }
  StoreWeights(st, &nets);
  for (std::size_t k = 0; k < nets.size(); ++k) {
    nets[k].epochs_trained_ = config.epochs;
    nets[k].learning_rate_used_ = lane_rates.empty() ? config.learning_rate : lane_rates[k];
  }
  return nets;
}

}  // namespace sv
