#include <array>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "sim_session.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/nav/landmark_eval.h"
#include "sonarvision/vision/floor_scan.h"
#include "sonarvision/vision/landmark_detector.h"
#include "sonarvision/viz/plot.h"

namespace sv::cli {
namespace {

nlohmann::json ToJson(const std::string& image, const LandmarkDetection& d) {
  nlohmann::json circles = nlohmann::json::array();
  for (const auto& c : d.circles) {
    circles.push_back({{"center_px", {c.center_px.x, c.center_px.y}},
                       {"radius_px", c.radius_px},
                       {"pixels", c.pixels},
                       {"shape_ratio", c.shape_ratio}});
  }
  nlohmann::json j = {{"image", image},
                      {"found", ToString(d.found)},
                      {"circles", circles},
                      {"candidates", d.candidates},
                      {"band_rows", {d.band_top, d.band_bottom}}};
  if (d.found != LandmarkFound::kNone) {
    j["bearing_deg"] = Angle::Radians(d.bearing_rad).degrees();
    j["range_m"] = d.range_m;
  }
  return j;
}

}  // namespace

namespace {

void AddDetectCommand(CLI::App* lm, Action* action) {
  struct DetectArgs {
    std::vector<std::string> images;
    bool json = false;
    std::string annotate;
    double vanishing_row = -1;
    double focal_px = 0;
  };
  auto da = std::make_shared<DetectArgs>();
  CLI::App* det = lm->add_subcommand("detect", "Detect the landmark in image files");
  det->add_option("images", da->images, "Image files (PNG, JPEG, ...)")->required();
  det->add_flag("--json", da->json, "Print one JSON object per image (an array)");
  det->add_option("--annotate", da->annotate,
                  "Write the image with the band and circles drawn (one image: this file; "
                  "several: a directory)");
  det->add_option("--vanishing-row", da->vanishing_row,
                  "Row of the vanishing point (default: the middle row)");
  det->add_option("--focal-px", da->focal_px,
                  "Focal length in pixels for bearing and range (default: the simulator camera's, "
                  "scaled to the image width)");
  det->callback([=] {
    *action = [=] {
      LandmarkDetectorConfig cfg;
      cfg.vanishing_row = da->vanishing_row;
      const LandmarkDetector detector(cfg);
      nlohmann::json all = nlohmann::json::array();
      for (const std::string& path : da->images) {
        const cv::Mat img = ReadImageBgr(path);
        LandmarkDetection d = detector.Detect(img);
        const CameraConfig cc;
        const double f = da->focal_px > 0 ? da->focal_px : cc.focal_px() * img.cols / cc.width;
        EstimateLandmarkPose({f, img.cols / 2.0, img.rows / 2.0}, {}, &d);
        all.push_back(ToJson(path, d));
        if (!da->annotate.empty()) {
          std::filesystem::path out = da->annotate;
          if (da->images.size() > 1) {
            std::filesystem::create_directories(out);
            out /= std::filesystem::path(path).stem().string() + "_landmark.png";
          }
          WriteImage(out.string(), AnnotateLandmark(img, d));
        }
        if (!da->json) {
          std::cout << path << ": " << ToString(d.found);
          for (const auto& c : d.circles) {
            std::cout << "  circle at (" << c.center_px.x << ", " << c.center_px.y << ") r "
                      << c.radius_px << " px, " << c.pixels << " px";
          }
          if (d.found != LandmarkFound::kNone) {
            std::cout << "  bearing " << Angle::Radians(d.bearing_rad).degrees() << " deg, range ~"
                      << d.range_m << " m";
          }
          std::cout << "\n";
        }
      }
      if (da->json) std::cout << (all.size() == 1 ? all[0] : all).dump(2) << "\n";
      return 0;
    };
  });
}

}  // namespace

void AddFloorCommand(CLI::App* lm, Action* action);

namespace {

void AddLandmarkEvalCommand(CLI::App* lm, Action* action) {
  auto ec = std::make_shared<LandmarkEvalConfig>();
  auto ejson = std::make_shared<bool>(false);
  auto eout = std::make_shared<std::string>("landmark-eval");
  CLI::App* ev = lm->add_subcommand("eval", "Evaluate the detector against the simulator's truth");
  ev->add_option("--world", ec->world, "World spec, or 'random' for random worlds with a landmark")
      ->capture_default_str();
  ev->add_option("--runs", ec->runs, "Approaches to drive")->capture_default_str();
  ev->add_option("--seed", ec->seed, "Seed")->capture_default_str();
  ev->add_option("--noise", ec->noise_sigma, "Sensor noise sigma")->capture_default_str();
  ev->add_flag("!--no-distractors", ec->distractors, "Do not paint distractors");
  ev->add_option("--out", *eout, "Output directory (report JSON and detection-rate plot)")
      ->capture_default_str();
  ev->add_flag("--json", *ejson, "Print the report as JSON");
  ev->callback([=] {
    *action = [=] {
      const LandmarkDetector detector{LandmarkDetectorConfig{}};
      Progress progress("landmark eval", true);
      const LandmarkEvalResult r = EvaluateLandmarkDetector(
          *ec, detector, [&](int done, int total) { progress.Update(done, total); });
      progress.Finish();
      nlohmann::json bands = nlohmann::json::array();
      BarChart chart;
      chart.title = "landmark detection rate by distance (" + ec->world + ", " +
                    std::to_string(ec->runs) + " runs)";
      chart.x_label = "distance from the camera to the landmark (m)";
      for (const auto& b : r.bands) {
        const double rate = b.visible_frames ? double(b.detected_frames) / b.visible_frames : -1.0;
        bands.push_back(
            {{"from_m", b.from_m},
             {"to_m", b.to_m > 1e8 ? nlohmann::json(nullptr) : nlohmann::json(b.to_m)},
             {"visible_frames", b.visible_frames},
             {"detected_frames", b.detected_frames},
             {"detection_rate", rate < 0 ? nlohmann::json(nullptr) : nlohmann::json(rate)}});
        chart.labels.push_back(b.to_m > 1e8 ? std::to_string(int(b.from_m)) + "+"
                                            : std::to_string(int(b.from_m)) + "-" +
                                                  std::to_string(int(b.to_m)));
        chart.values.push_back(rate);
      }
      nlohmann::json j = {{"world", ec->world},
                          {"runs", ec->runs},
                          {"seed", ec->seed},
                          {"frames", r.frames},
                          {"first_detection_m", r.first_detection_m},
                          {"first_detection_per_run_m", r.first_detection_per_run_m},
                          {"false_positive_rate", r.false_positive_rate},
                          {"false_positive_frames", r.false_positive_frames},
                          {"centre_error_mean_px", r.centre_error_mean_px},
                          {"centre_error_median_px", r.centre_error_median_px},
                          {"bands", bands},
                          {"worlds", r.worlds}};
      std::filesystem::create_directories(*eout);
      WriteFileAtomic(std::filesystem::path(*eout) / "landmark_eval.json", j.dump(2) + "\n");
      WriteBarChartPng(chart, std::filesystem::path(*eout) / "detection_rate.png");
      if (*ejson) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << "frames " << r.frames << ", first detection (median) " << r.first_detection_m
                  << " m, false positives " << r.false_positive_rate << " per frame, centre error "
                  << r.centre_error_mean_px << " px (mean)\n";
        for (const auto& b : bands) std::cout << "  " << b.dump() << "\n";
        std::cout << "wrote " << *eout << "/landmark_eval.json, " << *eout
                  << "/detection_rate.png\n";
      }
      return 0;
    };
  });
}

}  // namespace

void AddLandmarkCommands(CLI::App& app, Action* action) {
  CLI::App* lm = app.add_subcommand("landmark", "The two-circle landmark detector (processor A)");
  lm->require_subcommand(1);
  AddDetectCommand(lm, action);
  AddFloorCommand(lm, action);
  AddLandmarkEvalCommand(lm, action);
}

}  // namespace sv::cli
