#pragma once
// The recognition paper's image pipeline (sections 4.2 and 5.2, Fig. 4): a 320x240 colour
// frame becomes a 16x12 binary matrix of "object" cells.
//
// Steps, in the paper's order:
//   1. grayscale (OpenCV's BGR2GRAY: (3735 B + 19235 G + 9798 R + 16384) >> 15);
//   2. k-means with k = 2 on the gray levels (max 10,000 iterations, epsilon 0.2, random
//      initial centres from a seeded RNG), giving an image of cluster-centre values;
//   3. the maximum-entropy (Kapur) threshold of that image and binarisation (> t is 1);
//   4. polarity: the object is the class that covers less of the image border (a dark object
//      on a white floor comes out of step 3 as background otherwise);
//   5. 9x9 square dilation of the object;
//   6. area downscale to 16x12 (one cell per 20x20 block), a cell is 1 when at least half of
//      its block is object.
//
// Two implementations, tested to give identical stages and features on every test frame:
//   - ReferenceShapePipeline: the composition a user writes with OpenCV (cv::cvtColor,
//     cv::kmeans with its own theRNG() seeded from the config, cv::threshold, cv::dilate,
//     cv::resize INTER_AREA).
//   - FastShapePipeline: gray conversion followed by a 256-bin histogram, k-means run on the
//     histogram reproducing cv::kmeans exactly (its RNG, its float sequential sums, its tie
//     and empty-cluster rules; vision/histogram_kmeans.h, docs/opencv-arithmetic.md), and the
//     threshold, dilation and downscale done on 64-bit words of packed bits.
//
// The paper's threshold of "4.5" (for its Fig. 4c) cannot be an 8-bit Kapur threshold, which
// is an integer; after k-means the image has two levels c_lo < c_hi and every threshold in
// [c_lo, c_hi) gives the same binary image. docs/recognition.md works through it.
//
// @code
//   FastShapePipeline pipe;
//   ShapeStages s = pipe.Run(bgr);                    // cv::Mat CV_8UC3, 320x240
//   std::vector<int> f = ImageShapeFeatures(s.cells);  // the 13 attributes
// @endcode

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "sonarvision/core/row_features.h"

namespace sv {

struct ShapePipelineConfig {
  int kmeans_max_iterations = 10000;  ///< the paper's; cv::kmeans caps it at 100
  double kmeans_epsilon = 0.2;        ///< centre shift (cv::kmeans compares its square)
  /// State of the RNG that draws the initial centres (cv::RNG semantics). The default is the
  /// state of a fresh thread's cv::theRNG().
  std::uint64_t kmeans_seed = 0xffffffffULL;
  int dilate_size = 9;  ///< square mask side, odd
  int cells_x = 16, cells_y = 12;
  /// Which class is the object: by the image border (auto), or fixed.
  enum class Polarity { kAuto, kDark, kBright } polarity = Polarity::kAuto;
  void Validate() const;
};

/// Every stage of one frame (Fig. 4 a-f). Images are CV_8U, 0/255 when binary.
struct ShapeStages {
  cv::Mat gray;                    ///< b
  cv::Mat clustered;               ///< c: each pixel's cluster centre, rounded to 8 bits
  cv::Mat binary;                  ///< d: clustered > threshold, as 255
  cv::Mat object;                  ///< d after the polarity rule: the object as 255
  cv::Mat dilated;                 ///< e
  cv::Mat cells;                   ///< f: cells_y x cells_x, 0/1
  std::array<float, 2> centres{};  ///< cv::kmeans's centres, label order
  int iterations = 0;              ///< k-means iterations run
  int threshold = -1;              ///< Kapur threshold of `clustered` (8-bit levels)
  bool inverted = false;           ///< the polarity rule took the dark class as the object
  /// Fast pipeline only: how often it replayed cv::kmeans's order-dependent rules (an empty
  /// cluster's repair; a cluster sum beyond 2^24, added in raster order).
  int kmeans_repairs = 0, kmeans_ordered_sums = 0;
};

/// The maximum-entropy threshold of a 256-bin histogram, as ImageJ 1.54 / Fiji computes it:
/// a two-level histogram gives the upper level - 1; one level gives that level - 1 (every
/// pixel foreground, as ImageJ; the polarity rule then leaves no object); otherwise Kapur's
/// criterion with the natural log, the lowest t winning ties, and -1 when no t scores (every pixel
/// foreground).
int MaxEntropyThreshold(const std::array<std::uint64_t, 256>& histogram);

/// cv::RNG's multiply-with-carry generator, reproduced: same state, same numbers.
class CvRng {
 public:
  explicit CvRng(std::uint64_t state) : state_(state == 0 ? ~0ULL : state) {}
  std::uint32_t Next() {
    state_ = static_cast<std::uint64_t>(static_cast<std::uint32_t>(state_)) * 4164903690ULL +
             (state_ >> 32);
    return static_cast<std::uint32_t>(state_);
  }
  float Float() { return static_cast<float>(Next()) * 2.3283064365386962890625e-10f; }
  std::uint64_t state() const { return state_; }

 private:
  std::uint64_t state_;
};

class ShapePipeline {
 public:
  explicit ShapePipeline(ShapePipelineConfig config = {});
  virtual ~ShapePipeline() = default;
  const ShapePipelineConfig& config() const { return config_; }
  /// Runs every stage on a CV_8UC3 BGR frame (any size divisible into cells_x x cells_y
  /// blocks). Throws InputError on an empty or wrongly typed frame.
  virtual ShapeStages Run(const cv::Mat& bgr) const = 0;

 protected:
  void CheckFrame(const cv::Mat& bgr) const;
  ShapePipelineConfig config_;
};

class ReferenceShapePipeline final : public ShapePipeline {
 public:
  using ShapePipeline::ShapePipeline;
  ShapeStages Run(const cv::Mat& bgr) const override;
};

class FastShapePipeline final : public ShapePipeline {
 public:
  using ShapePipeline::ShapePipeline;
  ShapeStages Run(const cv::Mat& bgr) const override;
  /// As Run(), but skips the full-size stage images (gray, clustered, binary, object and
  /// dilated stay empty): only `cells` and the scalars. The per-frame path of the scenarios.
  ShapeStages RunCells(const cv::Mat& bgr) const;

 private:
  ShapeStages RunImpl(const cv::Mat& bgr, bool keep_images) const;
};

/// RowDifferenceFeatures of a CV_8U 0/1 matrix (ShapeStages::cells).
std::vector<int> ImageShapeFeatures(const cv::Mat& cells);

}  // namespace sv
