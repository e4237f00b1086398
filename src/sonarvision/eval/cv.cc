#include "sonarvision/eval/cv.h"

#include <string>

#include "sonarvision/core/error.h"
#include "sonarvision/nn/java_random.h"

namespace sv {
namespace {
void Randomize(std::vector<std::size_t>& v, JavaRandom& rnd) {
  for (std::size_t j = v.size(); j-- > 1;) {
    std::swap(v[j], v[static_cast<std::size_t>(rnd.NextInt(static_cast<std::int32_t>(j + 1)))]);
  }
}
}  // namespace

std::vector<CvFold> WekaCvFolds(const Dataset& data, int folds, std::int64_t seed) {
  const std::size_t n = data.size();
  if (folds < 2) throw InputError("--folds: need at least 2");
  if (n < static_cast<std::size_t>(folds)) {
    throw InputError("--folds: " + std::to_string(folds) + " folds but only " + std::to_string(n) +
                     " instances");
  }
  if (data.class_index < 0) throw InputError("cross-validation: no class attribute");
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  JavaRandom rnd(seed);
  Randomize(order, rnd);
  if (data.class_attribute().nominal) {
    // Weka's stratify: group by class with its swap pass, then deal out every k-th.
    auto same = [&](std::size_t a, std::size_t b) {
      const double ca = data.ClassValue(a), cb = data.ClassValue(b);
      return ca == cb || (Dataset::IsMissing(ca) && Dataset::IsMissing(cb));
    };
    std::size_t index = 1;
    while (index < n) {
      const std::size_t first = order[index - 1];
      for (std::size_t j = index; j < n; ++j) {
        if (same(first, order[j])) {
          std::swap(order[index], order[j]);
          ++index;
        }
      }
      ++index;
    }
    std::vector<std::size_t> dealt;
    dealt.reserve(n);
    for (std::size_t start = 0; dealt.size() < n; ++start) {
      for (std::size_t j = start; j < n; j += static_cast<std::size_t>(folds))
        dealt.push_back(order[j]);
    }
    order = dealt;
  }
  std::vector<CvFold> out(static_cast<std::size_t>(folds));
  const std::size_t k = static_cast<std::size_t>(folds);
  for (std::size_t f = 0; f < k; ++f) {
    std::size_t count = n / k, offset;
    if (f < n % k) {
      ++count;
      offset = f;
    } else {
      offset = n % k;
    }
    const std::size_t first = f * (n / k) + offset;
    CvFold& fold = out[f];
    fold.test.assign(order.begin() + static_cast<long>(first),
                     order.begin() + static_cast<long>(first + count));
    fold.train.assign(order.begin(), order.begin() + static_cast<long>(first));
    fold.train.insert(fold.train.end(), order.begin() + static_cast<long>(first + count),
                      order.end());
    Randomize(fold.train, rnd);
  }
  return out;
}

Dataset Subset(const Dataset& data, const std::vector<std::size_t>& idx) {
  Dataset d = data.EmptyCopy();
  d.rows.reserve(idx.size());
  for (std::size_t i : idx) d.Add(data.rows[i], data.weights[i]);
  return d;
}

}  // namespace sv
