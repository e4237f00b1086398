#include "sonarvision/sonar/filter.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "sonarvision/core/error.h"

namespace sv {

void MinFilterConfig::Validate() const {
  if (window < 1 || window > 1000) {
    throw InputError("sonar filter: window must be in [1, 1000], got " + std::to_string(window));
  }
}

MinOfNFilter::MinOfNFilter(int transducers, MinFilterConfig config) : config_(config) {
  config_.Validate();
  if (transducers < 1) throw InputError("sonar filter: need at least one transducer");
  history_.resize(static_cast<std::size_t>(transducers));
}

void MinOfNFilter::Add(const RangeReading& r) {
  if (r.transducer < 0 || r.transducer >= transducers() || !std::isfinite(r.range_m)) {
    ++rejected_;
    return;
  }
  auto& h = history_[static_cast<std::size_t>(r.transducer)];
  h.push_back(r.range_m);
  if (static_cast<int>(h.size()) > config_.window) h.pop_front();
}

std::optional<double> MinOfNFilter::Filtered(int i) const {
  if (i < 0 || i >= transducers()) return std::nullopt;
  const auto& h = history_[static_cast<std::size_t>(i)];
  if (h.empty()) return std::nullopt;
  return *std::min_element(h.begin(), h.end());
}

bool MinOfNFilter::Full(int i) const {
  return i >= 0 && i < transducers() &&
         static_cast<int>(history_[static_cast<std::size_t>(i)].size()) == config_.window;
}

}  // namespace sv
