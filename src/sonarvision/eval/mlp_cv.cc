#include "sonarvision/eval/mlp_cv.h"

#include <algorithm>

#include "sonarvision/core/error.h"
#include "sonarvision/eval/cv.h"

namespace sv {

std::map<int, CvResult> CrossValidateMlp(const Dataset& data, const MlpConfig& config,
                                         const std::vector<int>& epoch_counts, int folds,
                                         std::int64_t seed) {
  if (!data.class_attribute().nominal) throw InputError("mlp cv: the class must be nominal");
  if (epoch_counts.empty()) throw InputError("mlp cv: no epoch count");
  const int K = data.NumClasses();
  std::map<int, CvResult> out;
  for (int e : epoch_counts) {
    out[e].pooled = Evaluation(K);
  }
  const int longest = *std::max_element(epoch_counts.begin(), epoch_counts.end());
  for (const CvFold& fold : WekaCvFolds(data, folds, seed)) {
    const Dataset train = Subset(data, fold.train), test = Subset(data, fold.test);
    auto score = [&](int epochs, const Mlp& net) {
      auto it = out.find(epochs);
      if (it == out.end()) return;
      Evaluation e(K);
      e.SetPriors(train);
      for (std::size_t i = 0; i < test.size(); ++i) {
        if (Dataset::IsMissing(test.ClassValue(i))) continue;
        e.Add(net.Distribution(test.rows[i]), static_cast<int>(test.ClassValue(i)),
              test.weights[i]);
      }
      it->second.pooled.Merge(e);
      it->second.per_fold.push_back(std::move(e));
    };
    MlpConfig c = config;
    c.epochs = longest;
    const Mlp net = Mlp::Train(train, c, score);
    if (out.count(0)) score(0, net);  // 0 epochs: the initial weights
  }
  return out;
}

}  // namespace sv
