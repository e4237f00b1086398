// `sonarvision shapes ...`: the recognition paper's shape pipeline and scenarios.

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.h"
#include "sonarvision/core/error.h"
#include "sonarvision/vision/landmark_detector.h"
#include "sonarvision/vision/shape_pipeline.h"

namespace sv::cli {
namespace {

struct FeaturesArgs {
  std::vector<std::string> images;
  std::string impl = "fast";
  std::string stages;
  std::string polarity = "auto";
  std::uint64_t kmeans_seed = 0xffffffffULL;
  bool json = false;
};

ShapePipelineConfig::Polarity ParsePolarity(const std::string& p) {
  if (p == "auto") return ShapePipelineConfig::Polarity::kAuto;
  if (p == "dark") return ShapePipelineConfig::Polarity::kDark;
  if (p == "bright") return ShapePipelineConfig::Polarity::kBright;
  throw InputError("--polarity: must be auto, dark or bright, not '" + p + "'");
}

// Fig. 4 a-f of one frame, as PNG files named after the image.
void WriteStages(const std::filesystem::path& dir, const std::string& stem, const cv::Mat& frame,
                 const ShapeStages& s) {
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

}  // namespace

void AddShapesCommands(CLI::App& app, Action* action) {
  CLI::App* sh = app.add_subcommand(
      "shapes", "Shape recognition (triangular vs rectangular): image pipeline, features");
  sh->require_subcommand(1);

  auto fa = std::make_shared<FeaturesArgs>();
  CLI::App* feat = sh->add_subcommand(
      "features", "The 13 image features of photos: gray, k-means, max-entropy, dilate, 16x12");
  feat->add_option("images", fa->images, "Image files (PNG, JPEG, ...); resized to 320x240")
      ->required();
  feat->add_option("--impl", fa->impl, "fast, or reference (the plain OpenCV composition)")
      ->capture_default_str();
  feat->add_option("--stages", fa->stages,
                   "Directory for each stage as PNG (Fig. 4 a-f: colour, gray, k-means, "
                   "binary, dilated, 16x12)");
  feat->add_option("--polarity", fa->polarity,
                   "Which class is the object: auto (the one covering less of the border), "
                   "dark or bright")
      ->capture_default_str();
  feat->add_option("--kmeans-seed", fa->kmeans_seed,
                   "State of the RNG of k-means's initial centres (cv::RNG; default: a fresh "
                   "thread's theRNG)");
  feat->add_flag("--json", fa->json, "Print JSON (key 'features': the 13 values)");
  feat->callback([=] {
    *action = [=] {
      if (fa->impl != "fast" && fa->impl != "reference")
        throw InputError("--impl: must be fast or reference, not '" + fa->impl + "'");
      ShapePipelineConfig cfg;
      cfg.polarity = ParsePolarity(fa->polarity);
      cfg.kmeans_seed = fa->kmeans_seed;
      std::unique_ptr<ShapePipeline> pipe;
      if (fa->impl == "fast") {
        pipe = std::make_unique<FastShapePipeline>(cfg);
      } else {
        pipe = std::make_unique<ReferenceShapePipeline>(cfg);
      }
      nlohmann::json all = nlohmann::json::array();
      for (const std::string& path : fa->images) {
        cv::Mat img = ReadImageBgr(path);
        const bool resized = img.cols != 320 || img.rows != 240;
        if (resized) cv::resize(cv::Mat(img), img, {320, 240}, 0, 0, cv::INTER_AREA);
        const ShapeStages s = pipe->Run(img);
        const std::vector<int> f = ImageShapeFeatures(s.cells);
        if (!fa->stages.empty()) {
          WriteStages(fa->stages, std::filesystem::path(path).stem().string(), img, s);
        }
        nlohmann::json cells = nlohmann::json::array();
        for (int y = 0; y < s.cells.rows; ++y) {
          std::string row;
          for (int x = 0; x < s.cells.cols; ++x) row += s.cells.at<unsigned char>(y, x) ? '1' : '0';
          cells.push_back(row);
        }
        nlohmann::json j = {{"image", path},
                            {"impl", fa->impl},
                            {"resized", resized},
                            {"features", f},
                            {"kmeans_centres", {s.centres[0], s.centres[1]}},
                            {"threshold", s.threshold},
                            {"object", s.inverted ? "dark" : "bright"},
                            {"cells", cells}};
        if (s.iterations >= 0) j["kmeans_iterations"] = s.iterations;
        all.push_back(j);
        if (!fa->json) {
          std::cout << path << ":";
          for (int v : f) std::cout << " " << v;
          std::cout << "  (object " << (s.inverted ? "dark" : "bright") << ", centres "
                    << s.centres[0] << " / " << s.centres[1] << ", threshold " << s.threshold
                    << ")\n";
        }
      }
      if (fa->json) std::cout << (all.size() == 1 ? all[0] : all).dump(2) << "\n";
      if (!fa->stages.empty() && !fa->json) std::cout << "stages in " << fa->stages << "/\n";
      return 0;
    };
  });
}

}  // namespace sv::cli
