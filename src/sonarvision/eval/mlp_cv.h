#pragma once
// Cross-validation of the MLP as Weka's command line does it (-x folds -s seed): the pooled
// evaluation over all folds, each fold's test predictions scored against that fold's training
// priors. Optionally snapshots at several epoch counts from one long run per fold.

#include <map>
#include <vector>

#include "sonarvision/eval/evaluation.h"
#include "sonarvision/nn/mlp.h"

namespace sv {

struct CvResult {
  Evaluation pooled{2};
  std::vector<Evaluation> per_fold;
};

/// One result per requested epoch count (config.epochs is ignored; the longest is trained).
std::map<int, CvResult> CrossValidateMlp(const Dataset& data, const MlpConfig& config,
                                         const std::vector<int>& epoch_counts, int folds,
                                         std::int64_t seed);

}  // namespace sv
