#pragma once
// A Viola-Jones cascade trainer that writes OpenCV's cascade XML (the traincascade format that
// cv::CascadeClassifier::load reads), since OpenCV 4 ships no trainer. The format:
// docs/cascade-format.md; the detector's arithmetic: docs/opencv-arithmetic.md.
//
// Training, per stage:
//   1. positives: the samples every finished stage still accepts;
//   2. negatives: windows cut from the background images (half-window steps, sqrt(2) scale
//      steps, windows the detector would skip as flat left out) that every finished stage
//      wrongly accepts ("bootstrapping"), as many as there are positives; when the windows
//      accepted become rarer than max_false_alarm^stages the required false-alarm rate is
//      reached and training stops early;
//   3. Gentle (default), Real or Discrete AdaBoost over decision stumps on Haar-like features
//      (the basic upright set; the 45-degree set as an option; vision/haar_features.h), each
//      feature's values normalised by the window's standard deviation as the detector does;
//      weight trimming; after each stump the stage threshold keeps min_hit_rate of the
//      positives; the stage ends when its false-alarm rate is at most max_false_alarm or it
//      has max_weak_count stumps.
// Stumps are chosen on feature values binned to 256 levels per feature (a histogram split
// search); the chosen threshold is then applied to the exact values. Feature evaluation and
// the split search run on `threads` threads; results do not depend on the thread count
// (vision/cascade_boost.h). The file is written by vision/cascade_xml.h.
//
// @code
//   CascadeTrainConfig c;  // 32 x 24 window, 20 stages
//   CascadeTrainer t(c, positives, negative_images);
//   t.Train("cascade.xml", /*resume=*/false, [](const StageReport& r) { print(r); });
//   cv::CascadeClassifier det("cascade.xml");
// @endcode

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sonarvision/vision/haar_features.h"

namespace sv {

/// The boosting of each stage's stumps (traincascade's -bt): Gentle (leaves are the weighted
/// mean label), Real (half the log-ratio of the weights), Discrete (+-alpha).
enum class BoostType { kGentle, kReal, kDiscrete };
const char* ToString(BoostType b);  ///< "GAB", "RAB", "DAB"

struct CascadeTrainConfig {
  int width = 32, height = 24;
  BoostType boost = BoostType::kGentle;
  bool extended = false;  ///< also the 45-degree features
  int stages = 20;
  double min_hit_rate = 0.995;
  double max_false_alarm = 0.5;
  double weight_trim_rate = 0.95;
  int max_weak_count = 100;
  int max_negatives = 0;  ///< negatives per stage; 0 = as many as positives
  /// Negative windows are cut at this fraction of the window apart (traincascade: 0.5), on
  /// image scales this factor apart (sqrt(2)); finer grids give more, more varied negatives.
  double negative_step = 0.5;
  double negative_scale_step = 1.41421356;
  int threads = 2;
  std::uint64_t seed = 1;  ///< the order the background images are visited in
  void Validate() const;
};

struct StageReport {
  int stage = 0;  ///< 0-based
  int weak_count = 0;
  double hit_rate = 0.0, false_alarm = 0.0;
  int positives = 0, negatives = 0;
  double negative_acceptance = 0.0;  ///< windows the cascade so far accepted / windows tried
  double seconds = 0.0;
};

struct TrainSummary {
  int stages = 0;
  bool reached_false_alarm = false;  ///< stopped early: the required rate was reached
  std::vector<StageReport> reports;
};

class CascadeTrainer {
 public:
  /// `positives`: CV_8U samples of exactly width x height (already equalised as the detector's
  /// input will be); `negatives`: CV_8U background images of any size >= the window.
  CascadeTrainer(CascadeTrainConfig config, std::vector<cv::Mat> positives,
                 std::vector<cv::Mat> negatives);
  ~CascadeTrainer();

  /// Trains, writing `out` (atomically) after every stage, with its state beside it
  /// (`out`.state.json); with `resume`, the stages already in `out` are kept and training
  /// goes on from there.
  TrainSummary Train(const std::filesystem::path& out, bool resume,
                     const std::function<void(const StageReport&)>& on_stage = {});

  /// How many features the window has (the basic set, and the tilted one when extended).
  std::size_t feature_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Grey, histogram-equalised and resized to w x h: what a training sample is made of.
cv::Mat PrepareSample(const cv::Mat& bgr_or_gray, cv::Rect box, int width, int height);

/// Reads an OpenCV info file ("image count x y w h [x y w h ...]" per line, paths relative to
/// the file) into (image path, boxes); errors name file:line.
std::vector<std::pair<std::filesystem::path, std::vector<cv::Rect>>> ReadAnnotations(
    const std::filesystem::path& info);

}  // namespace sv
