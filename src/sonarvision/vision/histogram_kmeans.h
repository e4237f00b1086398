#pragma once
// cv::kmeans (k = 2, one dimension, KMEANS_RANDOM_CENTERS, one attempt) of an 8-bit grey
// image, computed from its 256-bin histogram: the fast shape pipeline's step 2
// (vision/shape_pipeline.h). It reproduces cv::kmeans exactly: its RNG (CvRng), its float
// sequential sums, its tie rule and its empty-cluster repair (docs/opencv-arithmetic.md). The
// image itself is only read where cv::kmeans's float arithmetic depends on the pixels' order:
// a cluster sum beyond 2^24, or an empty cluster's repair.
//
// @code
//   const KMeansResult km = KMeansHistogram(gray, histogram, ShapePipelineConfig{});
//   const int label_of_200 = km.label[200];
// @endcode

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>

#include "sonarvision/vision/shape_pipeline.h"

namespace sv {

struct KMeansResult {
  std::array<float, 2> centres{};
  std::array<unsigned char, 256> label{};  ///< label of each grey level
  long override_index = -1;                ///< a pixel moved by the empty-cluster repair
  int override_label = 0;                  ///< that pixel's label
  int iterations = 0;
  std::array<std::uint64_t, 2> count{};  ///< pixels per cluster
  int repairs = 0, ordered_sums = 0;     ///< as ShapeStages::kmeans_repairs / _ordered_sums
};

/// k-means of `gray` (CV_8UC1, continuous) whose histogram is `hist`, with the config's
/// iterations, epsilon and seed.
KMeansResult KMeansHistogram(const cv::Mat& gray, const std::array<std::uint64_t, 256>& hist,
                             const ShapePipelineConfig& config);

}  // namespace sv
