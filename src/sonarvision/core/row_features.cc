#include "sonarvision/core/row_features.h"

#include <algorithm>

namespace sv {

std::vector<int> RowDifferenceFeatures(const std::vector<std::vector<int>>& rows) {
  std::vector<int> f;
  for (std::size_t l = 1; l < rows.size(); ++l) {
    int now = 0, before = 0;
    for (int v : rows[l]) now += v;
    for (int v : rows[l - 1]) before += v;
    f.push_back(now - before);
  }
  const auto zeros = static_cast<int>(std::count(f.begin(), f.end(), 0));
  const auto ones = static_cast<int>(std::count(f.begin(), f.end(), 1));
  f.push_back(zeros);
  f.push_back(ones);
  return f;
}

}  // namespace sv
