#pragma once
// Weka's cross-validation: Instances.randomize with java.util.Random(seed), stratify (for a
// nominal class), then fold i is the i-th contiguous block and its training set is the rest,
// re-shuffled with the same generator. The Experimenter repeats this for runs r = 1..R with
// Random(r); the same folds serve every model compared.

#include <cstdint>
#include <vector>

#include "sonarvision/core/dataset.h"

namespace sv {

struct CvFold {
  std::vector<std::size_t> train;  ///< indices into the dataset, in Weka's order
  std::vector<std::size_t> test;
};

/// The folds of one k-fold cross-validation with Weka's seed semantics (-x k -s seed).
std::vector<CvFold> WekaCvFolds(const Dataset& data, int folds, std::int64_t seed);

/// The rows of `data` at `indices`, with the same header.
Dataset Subset(const Dataset& data, const std::vector<std::size_t>& indices);

}  // namespace sv
