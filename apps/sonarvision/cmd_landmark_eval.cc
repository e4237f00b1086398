// `sonarvision landmark eval`: the landmark detector against the simulator's truth, whole, as
// one shard of N (--shard I/N: a partial result) or joined from the shards' partials (--merge).

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "shard_options.h"
#include "sim_session.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/nav/landmark_eval.h"
#include "sonarvision/nav/nav_shard.h"
#include "sonarvision/viz/plot.h"

namespace sv::cli {
namespace {

struct LandmarkEvalRequest {
  LandmarkEvalConfig config;
  std::filesystem::path out = "landmark-eval";
  ShardOptions shard;
  nlohmann::json settings;  ///< the flags, for a partial's header
  bool json = false;
};

nlohmann::json BandsJson(const LandmarkEvalResult& r, BarChart* chart) {
  nlohmann::json bands = nlohmann::json::array();
  for (const auto& b : r.bands) {
    const double rate = b.visible_frames ? double(b.detected_frames) / b.visible_frames : -1.0;
    bands.push_back(
        {{"from_m", b.from_m},
         {"to_m", b.to_m > 1e8 ? nlohmann::json(nullptr) : nlohmann::json(b.to_m)},
         {"visible_frames", b.visible_frames},
         {"detected_frames", b.detected_frames},
         {"detection_rate", rate < 0 ? nlohmann::json(nullptr) : nlohmann::json(rate)}});
    chart->labels.push_back(b.to_m > 1e8 ? std::to_string(int(b.from_m)) + "+"
                                         : std::to_string(int(b.from_m)) + "-" +
                                               std::to_string(int(b.to_m)));
    chart->values.push_back(rate);
  }
  return bands;
}

// landmark_eval.json and detection_rate.png of `r` in req.out, and the report on stdout.
void WriteLandmarkEval(const LandmarkEvalRequest& req, const LandmarkEvalResult& r) {
  const LandmarkEvalConfig& ec = req.config;
  BarChart chart;
  chart.title = "landmark detection rate by distance (" + ec.world + ", " +
                std::to_string(ec.runs) + " runs" + (ec.camera != "clean" ? ", " + ec.camera : "") +
                ")";
  chart.x_label = "distance from the camera to the landmark (m)";
  const nlohmann::json bands = BandsJson(r, &chart);
  nlohmann::json j = {{"world", ec.world},
                      {"runs", ec.runs},
                      {"seed", ec.seed},
                      {"frames", r.frames},
                      {"first_detection_m", r.first_detection_m},
                      {"first_detection_per_run_m", r.first_detection_per_run_m},
                      {"false_positive_rate", r.false_positive_rate},
                      {"false_positive_frames", r.false_positive_frames},
                      {"centre_error_mean_px", r.centre_error_mean_px},
                      {"centre_error_median_px", r.centre_error_median_px},
                      {"bands", bands},
                      {"worlds", r.worlds}};
  if (ec.camera != "clean") j["camera"] = ec.camera;  // only a non-default camera is named
  std::filesystem::create_directories(req.out);
  WriteFileAtomic(req.out / "landmark_eval.json", j.dump(2) + "\n");
  WriteBarChartPng(chart, req.out / "detection_rate.png");
  if (req.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "frames " << r.frames << ", first detection (median) " << r.first_detection_m
            << " m, false positives " << r.false_positive_rate << " per frame, centre error "
            << r.centre_error_mean_px << " px (mean)\n";
  for (const auto& b : bands) std::cout << "  " << b.dump() << "\n";
  std::cout << "wrote " << req.out.string() << "/landmark_eval.json, " << req.out.string()
            << "/detection_rate.png\n";
}

int EvalLandmarkCommand(const LandmarkEvalRequest& req) {
  const LandmarkDetector detector{LandmarkDetectorConfig{}};
  const LandmarkEvalConfig& c = req.config;
  Progress progress("landmark eval", true);
  auto update = [&](int done, int total) { progress.Update(done, total); };
  if (!req.shard.shard.empty()) {
    const PartialHeader h = LandmarkEvalPartialHeader(c, req.settings, req.shard.Spec());
    const int computed = RunLandmarkEvalShard(c, detector, h, req.out, update);
    progress.Finish();
    std::cout << "shard " << h.shard.Text() << ": computed " << computed
              << " runs (the rest were already on disk); partial in " << req.out.string() << "\n";
    return 0;
  }
  const LandmarkEvalResult r =
      req.shard.merge.empty()
          ? EvaluateLandmarkDetector(c, detector, update)
          : MergeLandmarkEvalShards(c, LandmarkEvalPartialHeader(c, req.settings, {}),
                                    req.shard.Dirs());
  progress.Finish();
  WriteLandmarkEval(req, r);
  return 0;
}

}  // namespace

void AddLandmarkEvalCommand(CLI::App* lm, Action* action) {
  auto req = std::make_shared<LandmarkEvalRequest>();
  LandmarkEvalConfig* ec = &req->config;
  CLI::App* ev = lm->add_subcommand("eval", "Evaluate the detector against the simulator's truth");
  ev->add_option("--world", ec->world, "World spec, or 'random' for random worlds with a landmark")
      ->capture_default_str();
  ev->add_option("--runs", ec->runs, "Approaches to drive")->capture_default_str();
  ev->add_option("--seed", ec->seed, "Seed")->capture_default_str();
  ev->add_option("--noise", ec->noise_sigma, "Sensor noise sigma (the clean camera)")
      ->capture_default_str();
  ev->add_option("--camera", ec->camera,
                 "clean (the plain renderer) or webcam (a lit scene through the webcam model: "
                 "docs/camera-model.md)")
      ->capture_default_str();
  ev->add_flag("!--no-distractors", ec->distractors, "Do not paint distractors");
  ev->add_option("--jobs", ec->jobs, "Worker threads (the results do not depend on it)")
      ->capture_default_str();
  ev->add_option("--out", req->out,
                 "Output directory (report JSON and detection-rate plot; with --shard, the "
                 "partial result)")
      ->capture_default_str();
  AddShardOptions(ev, &req->shard);
  ev->add_flag("--json", req->json, "Print the report as JSON");
  ev->callback([=] {
    req->settings = ShardSettings(ev);
    *action = [=] { return EvalLandmarkCommand(*req); };
  });
}

}  // namespace sv::cli
