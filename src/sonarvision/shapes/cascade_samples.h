#pragma once
// Training and evaluation data for the object detector (recognition paper section 5.1.1),
// rendered by the NXT's webcam in random arenas: positives are crops of the objects around
// their ground-truth boxes (projected from their 3D corners), grey, histogram-equalised, scaled
// to the window and mirrored; negatives are whole frames of arenas with the objects taken out.
//
// @code
//   CascadeSampleConfig c;  // 340 views per class, 300 backgrounds
//   CascadeSamples s = MakeCascadeSamples(c, progress);  // 1360 positives, 300 negatives
//   std::vector<LabelledView> test = RenderLabelledViews(100, /*seed=*/5000);
// @endcode

#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "sonarvision/shapes/shape_worlds.h"

namespace sv {

struct CascadeSampleConfig {
  int per_class = 340;     ///< object views per class (each also mirrored)
  int negatives = 300;     ///< background frames
  std::uint64_t seed = 1;  ///< arenas shapes:(seed * 1000 + k): disjoint from the scenarios'
  int width = 32, height = 24;
  double min_distance_m = 0.3, max_distance_m = 1.6;  ///< camera to object
  void Validate() const;
};

/// One rendered frame with the ground truth of every object fully in view.
struct LabelledView {
  cv::Mat bgr;
  std::vector<cv::Rect> boxes;
  std::vector<ShapeClass> classes;
};

/// A view of the arena of `arena_seed` from a pose aimed near one of its objects, `rng` for
/// the pose and the noise.
LabelledView RenderLabelledView(std::uint64_t arena_seed, bool with_objects,
                                const CascadeSampleConfig& config, std::uint64_t view_seed);

struct CascadeSamples {
  std::vector<cv::Mat> positives;  ///< width x height grey, equalised
  std::vector<ShapeClass> positive_classes;
  std::vector<cv::Mat> negatives;  ///< 320 x 240 grey, equalised
};
CascadeSamples MakeCascadeSamples(const CascadeSampleConfig& config,
                                  const std::function<void(int done, int total)>& progress);

/// `count` labelled views for evaluating a detector, from arenas starting at `seed`.
std::vector<LabelledView> RenderLabelledViews(int count, std::uint64_t seed,
                                              const CascadeSampleConfig& config);

}  // namespace sv
