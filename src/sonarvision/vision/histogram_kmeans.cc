#include "sonarvision/vision/histogram_kmeans.h"

#include <algorithm>
#include <cfloat>
#include <utility>

#include "sonarvision/core/error.h"

namespace sv {
namespace {

constexpr double kTwo24 = 16777216.0;

// Each grey level's label: the nearer centre by cv::kmeans's float distances, 0 on ties.
void AssignLabels(const std::array<float, 2>& centres, std::array<unsigned char, 256>* label) {
  for (int v = 0; v < 256; ++v) {
    float d0 = float(v) - centres[0], d1 = float(v) - centres[1];
    d0 *= d0;
    d1 *= d1;
    (*label)[static_cast<std::size_t>(v)] = double(d1) < double(d0) ? 1 : 0;
  }
}

// Cluster k's float sum of pixel values as cv::kmeans adds them in raster order, when its
// integer sum `isum` is beyond 2^24. Partial sums are exact integers up to 2^24: find, from the
// bottom, the first row whose prefix is still exact and add in raster order only from there.
float OrderedClusterSum(const cv::Mat& gray, const std::array<unsigned char, 256>& label, int k,
                        std::uint64_t isum) {
  std::array<std::uint32_t, 256> val{};
  for (int v = 0; v < 256; ++v)
    val[static_cast<std::size_t>(v)] = label[static_cast<std::size_t>(v)] == k ? v : 0;
  std::uint64_t prefix = isum;
  int row = gray.rows;
  while (row > 0 && double(prefix) > kTwo24) {
    --row;
    const unsigned char* q = gray.ptr<unsigned char>(row);
    std::uint64_t rs = 0;
    for (int x = 0; x < gray.cols; ++x) rs += val[q[x]];
    prefix -= rs;
  }
  const unsigned char* g = gray.ptr<unsigned char>();
  float s = float(prefix);  // exact
  for (std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(gray.cols);
       i < gray.total(); ++i) {
    if (label[g[i]] == k) s += float(g[i]);
  }
  return s;
}

// cv::kmeans's repair of the empty cluster k: the farthest pixel (the last in raster order
// among equals) of the biggest cluster starts it.
void RepairEmptyCluster(const cv::Mat& gray, const std::array<std::uint64_t, 256>& hist, int k,
                        std::array<std::uint64_t, 2>* cnt, std::array<float, 2>* sum,
                        KMeansResult* r) {
  const int big = (*cnt)[0] < (*cnt)[1] ? 1 : 0;
  const auto b = static_cast<std::size_t>(big);
  const float base = (*sum)[b] * (1.f / float((*cnt)[b]));
  double max_dist = 0;
  std::array<bool, 256> far{};
  for (int v = 0; v < 256; ++v) {
    if (hist[static_cast<std::size_t>(v)] == 0 || r->label[static_cast<std::size_t>(v)] != big)
      continue;
    float d = float(v) - base;
    d *= d;
    if (double(d) > max_dist) {
      max_dist = d;
      far.fill(false);
    }
    if (double(d) == max_dist) far[static_cast<std::size_t>(v)] = true;
  }
  const unsigned char* g = gray.ptr<unsigned char>();
  long idx = -1;
  for (std::size_t i = gray.total(); i-- > 0;) {
    if (far[g[i]]) {
      idx = static_cast<long>(i);
      break;
    }
  }
  if (idx < 0) throw InternalError("kmeans: no pixel to move into an empty cluster");
  ++r->repairs;
  --(*cnt)[b];
  ++(*cnt)[static_cast<std::size_t>(k)];
  r->override_index = idx;
  r->override_label = k;
  const float moved = float(g[idx]);
  (*sum)[b] -= moved;
  (*sum)[static_cast<std::size_t>(k)] += moved;
}

// One update of the centres from the current labels (counts, float sums, repairs); returns
// the largest squared centre shift.
double UpdateCentres(const cv::Mat& gray, const std::array<std::uint64_t, 256>& hist,
                     const std::array<float, 2>& old, std::array<float, 2>* centres,
                     KMeansResult* r) {
  std::array<std::uint64_t, 2> cnt{}, isum{};
  for (int v = 0; v < 256; ++v) {
    const auto k = static_cast<std::size_t>(r->label[static_cast<std::size_t>(v)]);
    cnt[k] += hist[static_cast<std::size_t>(v)];
    isum[k] += hist[static_cast<std::size_t>(v)] * static_cast<std::uint64_t>(v);
  }
  std::array<float, 2> sum{};
  for (int k = 0; k < 2; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    if (double(isum[kk]) <= kTwo24) {
      sum[kk] = float(isum[kk]);  // exact
    } else {
      ++r->ordered_sums;
      sum[kk] = OrderedClusterSum(gray, r->label, k, isum[kk]);
    }
  }
  for (int k = 0; k < 2; ++k) {
    if (cnt[static_cast<std::size_t>(k)] == 0) RepairEmptyCluster(gray, hist, k, &cnt, &sum, r);
  }
  double max_shift = 0.0;
  for (std::size_t k = 0; k < 2; ++k) {
    (*centres)[k] = sum[k] * (1.f / float(cnt[k]));
    const double t = double((*centres)[k]) - double(old[k]);
    max_shift = std::max(max_shift, t * t);
  }
  r->count = cnt;
  return max_shift;
}

}  // namespace

KMeansResult KMeansHistogram(const cv::Mat& gray, const std::array<std::uint64_t, 256>& hist,
                             const ShapePipelineConfig& cfg) {
  KMeansResult r;
  int vmin = 0, vmax = 255;
  while (hist[static_cast<std::size_t>(vmin)] == 0) ++vmin;
  while (hist[static_cast<std::size_t>(vmax)] == 0) --vmax;
  const float box0 = float(vmin), box1 = float(vmax);
  const double eps2 = cfg.kmeans_epsilon * cfg.kmeans_epsilon;
  const int max_count = std::min(std::max(cfg.kmeans_max_iterations, 2), 100);
  CvRng rng(cfg.kmeans_seed);
  std::array<float, 2> centres{}, old{};
  for (int iter = 0;;) {
    double max_shift = DBL_MAX;
    std::swap(centres, old);
    r.override_index = -1;
    if (iter == 0) {
      for (float& c : centres) c = (rng.Float() * (1.f + 1.f * 2.f) - 1.f) * (box1 - box0) + box0;
    } else {
      max_shift = UpdateCentres(gray, hist, old, &centres, &r);
    }
    if (++iter == std::max(max_count, 2) || max_shift <= eps2) {
      r.iterations = iter;
      break;  // the last iteration keeps the labels
    }
    AssignLabels(centres, &r.label);
  }
  r.centres = centres;
  return r;
}

}  // namespace sv
