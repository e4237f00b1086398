#include "sonarvision/robot/robot.h"

#include <cmath>

namespace sv {

void LatestRanges::Add(const RangeReading& r) {
  if (r.transducer < 0 || r.transducer >= static_cast<int>(latest_.size()) ||
      !std::isfinite(r.range_m)) {
    ++rejected_;
    return;
  }
  latest_[static_cast<std::size_t>(r.transducer)] = r;
}

}  // namespace sv
