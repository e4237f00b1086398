#pragma once
// The boosting of one cascade stage (CascadeTrainer's step 3, vision/cascade.h): decision
// stumps on Haar-like features chosen by Gentle, Real or Discrete AdaBoost over the stage's
// positives and negatives, with weight trimming and a stage threshold that keeps min_hit_rate
// of the positives. Stumps are chosen on feature values binned to 256 levels per feature; the
// chosen threshold is then applied to the exact values. Results do not depend on the thread
// count.
//
// @code
//   std::vector<const HaarSample*> samples = ...;  // the positives first, then the negatives
//   BoostedStage b = BoostStage(config, features, samples, positives);
//   stages.push_back(b.stage);
// @endcode

#include <vector>

#include "sonarvision/vision/cascade.h"
#include "sonarvision/vision/haar_features.h"

namespace sv {

/// The detector's stage test: a window passes when its stump sum >= threshold - kStageEps.
constexpr double kStageEps = 1e-5;

/// A one-split tree: `left` below the threshold, `right` from it.
struct CascadeStump {
  int feature = 0;  ///< index into the trainer's feature list
  float threshold = 0.f;
  float left = 0.f, right = 0.f;
};
struct CascadeStage {
  std::vector<CascadeStump> stumps;
  float threshold = 0.f;
};

/// Whether every stage accepts the window (the detector's early-out evaluation).
bool StagesAccept(const std::vector<CascadeStage>& stages, const std::vector<HaarFeature>& features,
                  const IntegralView& window, float inv_nf);

struct BoostedStage {
  CascadeStage stage;
  /// Of the stage's samples after its last stump: positives and negatives it passes (0 when
  /// no stump was found).
  double hit_rate = 0.0, false_alarm = 0.0;
};

/// Boosts one stage on `samples`, whose first `positives` are the positives and the rest the
/// negatives (both at least one).
BoostedStage BoostStage(const CascadeTrainConfig& config, const std::vector<HaarFeature>& features,
                        const std::vector<const HaarSample*>& samples, int positives);

}  // namespace sv
