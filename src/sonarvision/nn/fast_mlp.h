#pragma once
// The fast mode: several networks trained side by side, one per SIMD lane (float arithmetic,
// a fast sigmoid, each lane shuffled and initialised from its own sv::Rng stream). Same
// architecture, preprocessing, online update rule and momentum as Mlp, so its accuracy is the
// same statistically (tested), not bit for bit. Built for cross-validation: the folds of a run
// train together.
//
// @code
//   std::vector<const Dataset*> folds = {&train0, &train1, ...};
//   MlpBatchTrainer::Train(folds, config, {25, 100}, [&](int epoch, const std::vector<Mlp>& nets) {
//     // nets[k] is fold k's network after `epoch` epochs
//   });
// @endcode

#include <cstdint>
#include <functional>
#include <set>
#include <vector>

#include "sonarvision/nn/mlp.h"

namespace sv {

namespace fast_mlp {
struct Lanes;
}

/// The instruction set the lanes run on. Every one gives the same floats bit for bit (tested);
/// wider registers only do more lanes per instruction.
enum class FastMlpIsa { kBest, kSse2, kAvx2, kAvx512 };
/// The widest this CPU runs.
FastMlpIsa FastMlpBestIsa();
const char* ToString(FastMlpIsa isa);

class MlpBatchTrainer {
 public:
  /// Trains one network per data set (at most 16) for config.epochs epochs; `on_epoch(epoch, nets)`
  /// is called after each epoch in `snapshots` (every epoch when empty) with double-precision
  /// copies of the networks. config.seed seeds the lanes' streams (lane k: seed + k). `isa`
  /// other than kBest forces an instruction set (an unsupported one is an InputError).
  /// `lane_seeds` (one per set) replaces seed + k: a network's result then depends only on its
  /// data and its seed, never on which lane or batch it trained in (lanes never interact).
  /// `lane_rates` (one per set) replaces config.learning_rate lane by lane.
  static std::vector<Mlp> Train(const std::vector<const Dataset*>& sets, const MlpConfig& config,
                                const std::set<int>& snapshots,
                                const std::function<void(int, const std::vector<Mlp>&)>& on_epoch,
                                FastMlpIsa isa = FastMlpIsa::kBest,
                                const std::vector<std::uint64_t>& lane_seeds = {},
                                const std::vector<double>& lane_rates = {});

 private:
  /// One lane's network before training: Mlp's preprocessing of `data` shuffled by `seed`'s
  /// stream, which then draws the initial weights; its encoded training rows into X, Y, W.
  static Mlp PrepareLane(const Dataset& data, const MlpConfig& config, std::uint64_t seed,
                         std::vector<std::vector<double>>* X, std::vector<double>* Y,
                         std::vector<double>* W);
  /// The networks' weights into the lanes (zero momentum), and the activation buffers.
  static void LoadWeights(const std::vector<Mlp>& nets, fast_mlp::Lanes* st);
  /// The lanes' weights back into the networks, in double precision.
  static void StoreWeights(const fast_mlp::Lanes& st, std::vector<Mlp>* nets);
};

}  // namespace sv
