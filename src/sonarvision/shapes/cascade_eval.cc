#include "sonarvision/shapes/cascade_eval.h"

#include <algorithm>
#include <cmath>

#include "sonarvision/core/atomic_file.h"
#include "sonarvision/shapes/cascade_files.h"
#include "sonarvision/vision/cascade_detect.h"
#include "sonarvision/viz/plot.h"

namespace sv {

bool DetectionMatches(const cv::Rect& det, const cv::Rect& gt) {
  const cv::Point c(det.x + det.width / 2, det.y + det.height / 2);
  const double ratio = std::sqrt(double(det.area()) / std::max(1, gt.area()));
  return gt.contains(c) && ratio > 0.5 && ratio < 2.0;
}

ViewScore ScoreDetections(const std::vector<cv::Rect>& detections,
                          const std::vector<cv::Rect>& truth) {
  ViewScore s;
  std::vector<bool> used(truth.size(), false);
  for (const cv::Rect& h : detections) {
    bool ok = false;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (DetectionMatches(h, truth[i])) {
        ok = true;
        used[i] = true;
      }
    }
    s.false_positives += ok ? 0 : 1;
  }
  s.objects = static_cast<int>(truth.size());
  s.found = static_cast<int>(std::count(used.begin(), used.end(), true));
  return s;
}

CascadeCurvePoint EvaluateAt(cv::CascadeClassifier& cascade, const std::vector<LabelledView>& views,
                             int min_neighbors, double scale_factor) {
  int objects = 0, found = 0, fps = 0;
  for (const LabelledView& v : views) {
    const ViewScore s =
        ScoreDetections(DetectObjects(cascade, v.bgr, min_neighbors, scale_factor), v.boxes);
    fps += s.false_positives;
    objects += s.objects;
    found += s.found;
  }
  CascadeCurvePoint p;
  p.min_neighbors = min_neighbors;
  p.detection_rate = objects ? double(found) / objects : 0.0;
  p.false_positives_per_image = double(fps) / std::max<std::size_t>(1, views.size());
  p.objects = objects;
  return p;
}

CascadeEvaluation EvaluateCascade(const CascadeEvalConfig& config) {
  cv::CascadeClassifier c = OpenCascade(config.cascade);
  const auto views = RenderLabelledViews(config.scenes, config.seed, CascadeSampleConfig{});
  CascadeEvaluation e;
  e.config = config;
  for (int mn = 0; mn <= 10; ++mn) e.curve.push_back(EvaluateAt(c, views, mn, config.scale_factor));
  return e;
}

namespace {

nlohmann::json ToJson(const CascadeCurvePoint& p) {
  return {{"min_neighbors", p.min_neighbors},
          {"detection_rate", p.detection_rate},
          {"false_positives_per_image", p.false_positives_per_image},
          {"objects", p.objects}};
}

}  // namespace

nlohmann::json ToJson(const CascadeEvaluation& e) {
  nlohmann::json curve = nlohmann::json::array();
  nlohmann::json at;
  for (const CascadeCurvePoint& p : e.curve) {
    curve.push_back(ToJson(p));
    if (p.min_neighbors == e.config.operating) at = ToJson(p);
  }
  return {{"cascade", e.config.cascade},
          {"scenes", e.config.scenes},
          {"seed", e.config.seed},
          {"operating_point", at},
          {"curve", curve}};
}

void WriteCascadeEvaluation(const CascadeEvaluation& e, const std::filesystem::path& out) {
  BarChart chart;
  chart.title = "detection rate by minNeighbors (" + std::to_string(e.config.scenes) + " views)";
  chart.x_label = "minNeighbors";
  for (const CascadeCurvePoint& p : e.curve) {
    chart.labels.push_back(std::to_string(p.min_neighbors));
    chart.values.push_back(p.detection_rate);
  }
  std::filesystem::create_directories(out);
  WriteFileAtomic(out / "eval.json", ToJson(e).dump(2) + "\n");
  WriteBarChartPng(chart, out / "detection_rate.png");
}

}  // namespace sv
