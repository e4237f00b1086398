#include "sonarvision/nn/fast_mlp.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "sonarvision/core/error.h"
#include "sonarvision/core/rng.h"

namespace sv {
namespace {

// 1 / (1 + e^-x) in float: e^-x = 2^(-x log2 e) split into 2^k (built in the exponent bits)
// and 2^f, f in [0, 1), by a degree-5 polynomial (relative error about 2e-7). Clamped at +-45
// like the exact unit. Written lane-wise so that the compiler vectorises it.
inline float FastSigmoid(float x) {
  x = std::clamp(x, -45.0f, 45.0f);
  const float t = -x * 1.44269504f;
  const float fl = std::floor(t);
  const float f = t - fl;
  const float p =
      1.0f +
      f * (0.693147182f +
           f * (0.240226507f + f * (0.0555041087f + f * (0.00961812911f + f * 0.00133335581f))));
  const std::int32_t k = static_cast<std::int32_t>(fl);
  const float two_k = std::bit_cast<float>((k + 127) << 23);
  return 1.0f / (1.0f + two_k * p);
}

}  // namespace

std::vector<Mlp> MlpBatchTrainer::Train(
    const std::vector<const Dataset*>& sets, const MlpConfig& config,
    const std::set<int>& snapshots,
    const std::function<void(int, const std::vector<Mlp>&)>& on_epoch) {
  config.Validate();
  const std::size_t S = sets.size();
  if (S == 0 || S > 64) throw InputError("mlp (fast): between 1 and 64 training sets at once");
  std::vector<Mlp> nets;
  std::vector<std::vector<std::vector<double>>> Xs(S);
  std::vector<std::vector<double>> Ys(S), Ws(S);
  for (std::size_t s = 0; s < S; ++s) {
    const Dataset& d = *sets[s];
    if (d.class_index < 0 || !d.class_attribute().nominal) {
      throw InputError("mlp (fast): needs a nominal class");
    }
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (!Dataset::IsMissing(d.ClassValue(i))) idx.push_back(i);
    }
    if (idx.empty()) throw InputError("mlp (fast): a training set has no class values");
    Rng rng = Rng(static_cast<std::uint64_t>(config.seed) + s);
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
  for (std::size_t s = 0; s < S; ++s) {
    for (std::size_t n = 0; n < Xs[s].size(); ++n) {
      for (int i = 0; i < layers[0]; ++i) {
        X[(n * static_cast<std::size_t>(layers[0]) + static_cast<std::size_t>(i)) * S + s] =
            static_cast<float>(Xs[s][n][static_cast<std::size_t>(i)]);
      }
      Y[n * S + s] = static_cast<int>(Ys[s][n]);
      mask[n * S + s] = static_cast<float>(Ws[s][n]);  // instance weight; 0 past the lane's end
    }
  }
  std::vector<std::vector<float>> W(L), dW(L), act(L + 1), delta(L + 1);
  std::vector<std::size_t> fan(L);
  for (std::size_t l = 0; l < L; ++l) {
    fan[l] = static_cast<std::size_t>(layers[l]) + 1;
    W[l].assign(static_cast<std::size_t>(layers[l + 1]) * fan[l] * S, 0.0f);
    dW[l].assign(W[l].size(), 0.0f);
    for (std::size_t s = 0; s < S; ++s) {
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
  auto sync = [&] {
    for (std::size_t s = 0; s < S; ++s) {
      for (std::size_t l = 0; l < L; ++l) {
        for (std::size_t j = 0; j < static_cast<std::size_t>(layers[l + 1]); ++j) {
          for (std::size_t i = 0; i < fan[l]; ++i) {
            nets[s].weights_[l][j][i] = W[l][(j * fan[l] + i) * S + s];
          }
        }
      }
    }
  };
  const float mom = static_cast<float>(config.momentum);
  for (int epoch = 1; epoch <= config.epochs; ++epoch) {
    float lr = static_cast<float>(config.learning_rate);
    if (config.decay) lr /= static_cast<float>(epoch);
    for (std::size_t n = 0; n < N; ++n) {
      const float* x0 = &X[n * static_cast<std::size_t>(layers[0]) * S];
      for (std::size_t l = 0; l < L; ++l) {
        const float* a = l == 0 ? x0 : act[l].data();
        const std::size_t units = static_cast<std::size_t>(layers[l + 1]), f = fan[l];
        float* out = act[l + 1].data();
        const float* w = W[l].data();
        for (std::size_t j = 0; j < units; ++j) {
          float* o = out + j * S;
          const float* wj = w + j * f * S;
          for (std::size_t s = 0; s < S; ++s) o[s] = wj[s];
          for (std::size_t i = 0; i + 1 < f; ++i) {
            const float* ai = a + i * S;
            const float* wi = wj + (i + 1) * S;
            for (std::size_t s = 0; s < S; ++s) o[s] += ai[s] * wi[s];
          }
          for (std::size_t s = 0; s < S; ++s) o[s] = FastSigmoid(o[s]);
        }
      }
      // Output deltas (targets 0/1).
      const int* y = &Y[n * S];
      for (int k = 0; k < K; ++k) {
        const float* o = &act[L][static_cast<std::size_t>(k) * S];
        float* dk = &delta[L][static_cast<std::size_t>(k) * S];
        for (std::size_t s = 0; s < S; ++s) {
          const float t = y[s] == k ? 1.0f : 0.0f;
          dk[s] = (t - o[s]) * o[s] * (1.0f - o[s]);
        }
      }
      for (std::size_t l = L - 1; l >= 1; --l) {
        const std::size_t units = static_cast<std::size_t>(layers[l + 1]), f = fan[l];
        for (std::size_t j = 0; j < static_cast<std::size_t>(layers[l]); ++j) {
          float* dj = &delta[l][j * S];
          const float* aj = &act[l][j * S];
          for (std::size_t s = 0; s < S; ++s) dj[s] = 0.0f;
          for (std::size_t k = 0; k < units; ++k) {
            const float* dk = &delta[l + 1][k * S];
            const float* wk = &W[l][(k * f + j + 1) * S];
            for (std::size_t s = 0; s < S; ++s) dj[s] += dk[s] * wk[s];
          }
          for (std::size_t s = 0; s < S; ++s) dj[s] *= aj[s] * (1.0f - aj[s]);
        }
      }
      const float* m = &mask[n * S];
      for (std::size_t l = 0; l < L; ++l) {
        const float* a = l == 0 ? x0 : act[l].data();
        const std::size_t units = static_cast<std::size_t>(layers[l + 1]), f = fan[l];
        for (std::size_t j = 0; j < units; ++j) {
          const float* dj = &delta[l + 1][j * S];
          float lt[64];
          for (std::size_t s = 0; s < S; ++s) lt[s] = lr * m[s] * dj[s];
          for (std::size_t i = 0; i < f; ++i) {
            float* w = &W[l][(j * f + i) * S];
            float* dw = &dW[l][(j * f + i) * S];
            const float* ai = i == 0 ? nullptr : a + (i - 1) * S;
            for (std::size_t s = 0; s < S; ++s) {
              const float in = ai ? ai[s] : 1.0f;
              // Past a lane's last instance (mask 0) its weights and momentum stand still.
              const float c = lt[s] * in + mom * dw[s];
              const float on = m[s] > 0.0f ? 1.0f : 0.0f;
              w[s] += on * c;
              dw[s] = on * c + (1.0f - on) * dw[s];
            }
          }
        }
      }
    }
    if (on_epoch && (snapshots.empty() || snapshots.count(epoch))) {
      sync();
      for (auto& net : nets) net.epochs_trained_ = epoch;
      on_epoch(epoch, nets);
    }
  }
  sync();
  for (auto& net : nets) {
    net.epochs_trained_ = config.epochs;
    net.learning_rate_used_ = config.learning_rate;
  }
  return nets;
}

}  // namespace sv
