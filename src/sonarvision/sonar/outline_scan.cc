#include "sonarvision/sonar/outline_scan.h"

#include <optional>

#include "sonarvision/core/error.h"
#include "sonarvision/core/row_features.h"

namespace sv {

void OutlineScanConfig::Validate() const {
  if (rows < 2 || rows > 64) throw InputError("outline scan: rows must be in [2, 64]");
  if (half_columns < 1 || half_columns > 64)
    throw InputError("outline scan: half_columns must be in [1, 64]");
  if (!(pan_step.radians() > 0) || !(tilt_step.radians() > 0))
    throw InputError("outline scan: steps must be > 0");
  if (!(background_ratio > 1.0)) throw InputError("outline scan: background_ratio must be > 1");
}

OutlineScan ScanOutline(const OutlineScanConfig& c,
                        const std::function<int(int col, int row)>& probe) {
  c.Validate();
  const int R = c.rows, K = c.half_columns, C = c.columns();
  OutlineScan s;
  s.range_cm.assign(static_cast<std::size_t>(R), std::vector<int>(static_cast<std::size_t>(C), -1));
  s.binary.assign(static_cast<std::size_t>(R), std::vector<int>(static_cast<std::size_t>(C), 0));
  auto read = [&](int col, int row) {
    const int v = probe(col, row);
    ++s.readings;
    s.range_cm[static_cast<std::size_t>(R - 1 - row)][static_cast<std::size_t>(K - col)] = v;
    return v;
  };
  const int centre = read(0, 0);
  if (centre >= 255) {
    s.empty = true;
    s.features = RowDifferenceFeatures(s.binary);
    return s;
  }
  // One side: sign +1 is the left (positive pan), -1 the right. Returns the outline column of
  // each row (nullopt above the top).
  auto side = [&](int sign) {
    std::vector<std::optional<int>> edge(static_cast<std::size_t>(R));
    const double limit0 = c.background_ratio * centre;
    int col = 0;
    int first = centre;
    for (int k = 1; k <= K; ++k) {
      const int v = read(sign * k, 0);
      if (v > limit0) break;
      col = k;
      first = v;
    }
    if (col == K) s.wide = true;
    const double limit = c.background_ratio * first;
    edge[0] = col;
    for (int row = 1; row < R; ++row) {
      bool found = false;
      for (int k = col; k >= 0; --k) {
        if (read(sign * k, row) <= limit) {
          col = k;
          found = true;
          break;
        }
      }
      if (!found) break;  // the top: nothing in this row up to the centre
      edge[static_cast<std::size_t>(row)] = col;
    }
    return edge;
  };
  const auto left = side(+1), right = side(-1);
  for (int row = 0; row < R; ++row) {
    const auto& l = left[static_cast<std::size_t>(row)];
    const auto& r = right[static_cast<std::size_t>(row)];
    if (!l && !r) continue;
    const int hi = l ? *l : 0, lo = r ? -*r : 0;
    for (int col = lo; col <= hi; ++col) {
      s.binary[static_cast<std::size_t>(R - 1 - row)][static_cast<std::size_t>(K - col)] = 1;
    }
  }
  s.features = RowDifferenceFeatures(s.binary);
  return s;
}

}  // namespace sv
