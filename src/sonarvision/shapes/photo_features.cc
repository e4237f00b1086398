#include "sonarvision/shapes/photo_features.h"

#include <opencv2/imgproc.hpp>

#include "sonarvision/core/error.h"
#include "sonarvision/vision/landmark_detector.h"

namespace sv {

namespace {

ShapePipelineConfig::Polarity ParsePolarity(const std::string& p) {
  if (p == "auto") return ShapePipelineConfig::Polarity::kAuto;
  if (p == "dark") return ShapePipelineConfig::Polarity::kDark;
  if (p == "bright") return ShapePipelineConfig::Polarity::kBright;
  throw InputError("--polarity: must be auto, dark or bright, not '" + p + "'");
}

}  // namespace

std::unique_ptr<ShapePipeline> MakeShapePipeline(const std::string& impl,
                                                 const std::string& polarity,
                                                 std::uint64_t kmeans_seed) {
  if (impl != "fast" && impl != "reference")
    throw InputError("--impl: must be fast or reference, not '" + impl + "'");
  ShapePipelineConfig cfg;
  cfg.polarity = ParsePolarity(polarity);
  cfg.kmeans_seed = kmeans_seed;
  if (impl == "fast") return std::make_unique<FastShapePipeline>(cfg);
  return std::make_unique<ReferenceShapePipeline>(cfg);
}

void WriteShapeStages(const std::filesystem::path& dir, const std::string& stem,
                      const cv::Mat& frame, const ShapeStages& s) {
  std::filesystem::create_directories(dir);
  auto out = [&](const std::string& name, const cv::Mat& m) {
    WriteImage((dir / (stem + "_" + name + ".png")).string(), m);
  };
  out("a_colour", frame);
  out("b_gray", s.gray);
  out("c_kmeans", s.clustered);
  out("d_binary", s.object);
  out("e_dilated", s.dilated);
  cv::Mat big;
  cv::resize(s.cells * 255, big, {}, 20, 20, cv::INTER_NEAREST);
  out("f_cells", big);
}

PhotoFeatures PhotoShapeFeatures(const ShapePipeline& pipe, const std::string& path,
                                 const std::filesystem::path& stages_dir) {
  PhotoFeatures p;
  p.image = path;
  cv::Mat img = ReadImageBgr(path);
  p.resized = img.cols != 320 || img.rows != 240;
  if (p.resized) cv::resize(cv::Mat(img), img, {320, 240}, 0, 0, cv::INTER_AREA);
  p.stages = pipe.Run(img);
  p.features = ImageShapeFeatures(p.stages.cells);
  if (!stages_dir.empty()) {
    WriteShapeStages(stages_dir, std::filesystem::path(path).stem().string(), img, p.stages);
  }
  return p;
}

nlohmann::json ToJson(const PhotoFeatures& p, const std::string& impl) {
  const ShapeStages& s = p.stages;
  nlohmann::json cells = nlohmann::json::array();
  for (int y = 0; y < s.cells.rows; ++y) {
    std::string row;
    for (int x = 0; x < s.cells.cols; ++x) row += s.cells.at<unsigned char>(y, x) ? '1' : '0';
    cells.push_back(row);
  }
  nlohmann::json j = {{"image", p.image},
                      {"impl", impl},
                      {"resized", p.resized},
                      {"features", p.features},
                      {"kmeans_centres", {s.centres[0], s.centres[1]}},
                      {"threshold", s.threshold},
                      {"object", s.inverted ? "dark" : "bright"},
                      {"cells", cells}};
  if (s.iterations >= 0) j["kmeans_iterations"] = s.iterations;
  return j;
}

}  // namespace sv
