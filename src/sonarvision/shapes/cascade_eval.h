#pragma once
// How well a trained cascade finds the objects of held-out rendered views (`sonarvision
// cascade eval`): for every minNeighbors from 0 to 10, the detection rate (the share of
// ground-truth boxes some detection matches) and the false positives per image (detections
// that match no box). A detection matches a ground-truth box when its centre lies inside the
// box and their sizes are within a factor of two.
//
// @code
//   CascadeEvalConfig c;
//   c.cascade = "c.xml";
//   const CascadeEvaluation e = EvaluateCascade(c);
//   WriteCascadeEvaluation(e, "eval");  // eval.json, detection_rate.png
// @endcode

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/objdetect.hpp>
#include <string>
#include <vector>

#include "sonarvision/shapes/cascade_samples.h"

namespace sv {

/// The match rule: the detection's centre inside the truth, the square root of their areas'
/// ratio in (0.5, 2).
bool DetectionMatches(const cv::Rect& detection, const cv::Rect& truth);

/// One view's detections against its ground truth.
struct ViewScore {
  int objects = 0;          ///< ground-truth boxes
  int found = 0;            ///< boxes some detection matches
  int false_positives = 0;  ///< detections that match no box
};
ViewScore ScoreDetections(const std::vector<cv::Rect>& detections,
                          const std::vector<cv::Rect>& truth);

struct CascadeCurvePoint {
  int min_neighbors = 0;
  double detection_rate = 0.0;  ///< found / objects (0 without objects)
  double false_positives_per_image = 0.0;
  int objects = 0;
};

/// The point of one minNeighbors over the views (detections at `scale_factor`).
CascadeCurvePoint EvaluateAt(cv::CascadeClassifier& cascade, const std::vector<LabelledView>& views,
                             int min_neighbors, double scale_factor);

struct CascadeEvalConfig {
  std::string cascade;  ///< the cascade XML
  int scenes = 100;     ///< held-out views (RenderLabelledViews)
  std::uint64_t seed = 5000;
  int operating = 3;  ///< the minNeighbors reported as the operating point
  double scale_factor = 1.1;
};

struct CascadeEvaluation {
  CascadeEvalConfig config;
  std::vector<CascadeCurvePoint> curve;  ///< minNeighbors 0 .. 10
};

/// Loads the cascade (OpenCascade), renders the views and measures every curve point.
CascadeEvaluation EvaluateCascade(const CascadeEvalConfig& config);

/// {cascade, scenes, seed, operating_point (null when outside the curve), curve}.
nlohmann::json ToJson(const CascadeEvaluation& e);

/// Writes out/eval.json and out/detection_rate.png (the rates by minNeighbors).
void WriteCascadeEvaluation(const CascadeEvaluation& e, const std::filesystem::path& out);

}  // namespace sv
