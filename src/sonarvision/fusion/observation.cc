#include "sonarvision/fusion/observation.h"

#include <algorithm>
#include <cmath>

#include "sonarvision/core/error.h"

namespace sv {

std::pair<double, double> LandmarkFix::CircleDepthsM() const {
  const double vl = -left_uv.y, vr = -right_uv.y;
  if (!(vl > 1e-6 && vr > 1e-6)) return {depth_m, depth_m};
  return {2 * depth_m * vr / (vl + vr), 2 * depth_m * vl / (vl + vr)};
}

bool FloorView::Covers(Vec2 p, double margin_rad) const {
  if (!scanned) return false;
  const double x = p.x - camera_x_m;
  if (x < near_depth_m || x > far_depth_m) return false;
  return std::abs(std::atan2(p.y, x)) <= half_fov_rad - margin_rad;
}

int RangeFix::valid_count() const {
  return static_cast<int>(std::count(valid.begin(), valid.end(), true));
}

const char* ToString(LandmarkSource s) {
  switch (s) {
    case LandmarkSource::kNone:
      return "none";
    case LandmarkSource::kDetected:
      return "detected";
    case LandmarkSource::kPredicted:
      return "predicted";
  }
  return "?";
}

void EncodingConfig::Validate() const {
  if (!(range_norm_m > 0.0)) throw InputError("encoding.range_norm_m: must be > 0");
  if (!(max_abs_uv > 0.0)) throw InputError("encoding.max_abs_uv: must be > 0");
}

Observation Encode(const RangeFix* ranges, const LandmarkFix* lm, const EncodingConfig& c) {
  Observation o{};
  for (int i = 0; i < kRingTransducers; ++i) {
    double v = 1.0;
    if (ranges != nullptr && ranges->valid[static_cast<std::size_t>(i)]) {
      const double r = ranges->range_m[static_cast<std::size_t>(i)];
      v = std::isfinite(r) ? std::clamp(r / c.range_norm_m, 0.0, 1.0) : 1.0;
    }
    o[static_cast<std::size_t>(i)] = v;
  }
  auto clampuv = [&](double x) {
    return std::isfinite(x) ? std::clamp(x, -c.max_abs_uv, c.max_abs_uv) : 0.0;
  };
  if (lm != nullptr && lm->seen()) {
    o[8] = clampuv(lm->left_uv.x);
    o[9] = clampuv(lm->left_uv.y);
    o[10] = clampuv(lm->right_uv.x);
    o[11] = clampuv(lm->right_uv.y);
  } else {
    o[8] = 0.0;
    o[9] = 1.0;
    o[10] = 0.0;
    o[11] = 1.0;
  }
  return o;
}

bool LandmarkUnseen(const Observation& o) { return o[9] > 0.5 && o[11] > 0.5; }

void InputHistory::Push(const Observation& obs) {
  // Shift t -> t-1 -> t-2; on the first push fill every slot.
  if (count_ == 0) {
    for (int k = 0; k < kHistorySteps; ++k)
      std::copy(obs.begin(), obs.end(), inputs_.begin() + k * kObservationValues);
  } else {
    std::copy_backward(inputs_.begin(), inputs_.begin() + 2 * kObservationValues, inputs_.end());
    std::copy(obs.begin(), obs.end(), inputs_.begin());
  }
  count_ = std::min(count_ + 1, kHistorySteps);
}

std::vector<std::string> FusionInputNames() {
  static const char* kValues[kObservationValues] = {"r0", "r1", "r2", "r3", "r4", "r5",
                                                    "r6", "r7", "ul", "vl", "ur", "vr"};
  static const char* kSuffix[kHistorySteps] = {"_t", "_t1", "_t2"};
  std::vector<std::string> names;
  for (int k = 0; k < kHistorySteps; ++k)
    for (int i = 0; i < kObservationValues; ++i)
      names.push_back(std::string(kValues[i]) + kSuffix[k]);
  return names;
}

std::vector<int> InputSubset(const std::string& variant) {
  std::vector<int> idx;
  for (int k = 0; k < kHistorySteps; ++k) {
    for (int i = 0; i < kObservationValues; ++i) {
      const bool range = i < kRingTransducers;
      if (variant == "fusion" || (variant == "sonar-only" && range) ||
          (variant == "vision-only" && !range))
        idx.push_back(k * kObservationValues + i);
    }
  }
  if (idx.empty()) {
    throw InputError("controller '" + variant +
                     "': not a network variant (fusion, sonar-only, vision-only)");
  }
  return idx;
}

}  // namespace sv
