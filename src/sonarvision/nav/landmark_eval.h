#pragma once
// Evaluation of the landmark detector against the simulator's ground truth: a robot drives
// toward the landmark in a world (or in random worlds that have one), its camera renders
// frames at the camera rate with noise and varied illumination, distractors are painted in
// the world, and every frame's detection is compared with the true projections of the circles.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sonarvision/sim/camera.h"
#include "sonarvision/vision/landmark_detector.h"

namespace sv {

struct LandmarkEvalConfig {
  std::string world =
      "random";  ///< a world spec, or "random" for random:SEED worlds with a landmark
  int runs = 20;
  std::uint64_t seed = 1;
  double speed_mps = 0.3;
  bool distractors = true;
  double noise_sigma = 3.0;  ///< the clean camera's noise (the webcam has its own sensor model)
  /// "clean": the plain renderer with noise_sigma; "webcam": a lit scene (a light drawn per
  /// run, shadows, textures) through the webcam model (sim/webcam.h, docs/camera-model.md).
  std::string camera = "clean";
  double match_px = 4.0;  ///< a detected centre within this of the truth is correct
  double stop_distance_m = 1.0;
  int jobs = 1;  ///< worker threads (the results do not depend on it)
  void Validate() const;
};

struct DistanceBand {
  double from_m = 0, to_m = 0;
  int visible_frames = 0;   ///< frames in which both circles are in view and unoccluded
  int detected_frames = 0;  ///< of those, detected as the pair at the right place
};

struct LandmarkEvalResult {
  int frames = 0;
  int false_positive_frames = 0;  ///< a pair reported where the landmark is not, or not seen
  double false_positive_rate = 0.0;
  std::vector<DistanceBand> bands;
  std::vector<double> first_detection_per_run_m;  ///< < 0: never detected in that run
  double first_detection_m = -1.0;                ///< median over the runs that detected it
  double centre_error_mean_px = 0.0, centre_error_median_px = 0.0;
  std::vector<std::string> worlds;
};

/// One run's counts: a unit of the evaluation (`landmark eval --shard`). The evaluation's
/// result is the runs' counts summed in run order (AssembleLandmarkEval).
struct LandmarkRunResult {
  std::string world;  ///< the world spec driven
  int frames = 0, false_positive_frames = 0;
  std::vector<int> visible_frames, detected_frames;  ///< per distance band (0-1 m, ..., 10+ m)
  double first_detection_m = -1.0;                   ///< < 0: never detected
  std::vector<double> centre_errors_px;              ///< of the correct detections, in order
};

/// Runs the evaluation on config.jobs threads; `progress(done, runs)` is called after each run.
LandmarkEvalResult EvaluateLandmarkDetector(const LandmarkEvalConfig& config,
                                            const LandmarkDetector& detector,
                                            const std::function<void(int, int)>& progress = {});

/// The world spec of every run, in run order: cfg.world, or for "random" the random worlds
/// that have a landmark. An InputError if a world has no landmark or no robot.
std::vector<std::string> LandmarkEvalWorlds(const LandmarkEvalConfig& config);
/// Run `run` (0-based) of the evaluation in world `world` (LandmarkEvalWorlds()[run]).
LandmarkRunResult RunLandmarkEvalRun(const LandmarkEvalConfig& config,
                                     const LandmarkDetector& detector, int run,
                                     const std::string& world);
/// The evaluation's result from every run's counts, in run order.
LandmarkEvalResult AssembleLandmarkEval(const std::vector<LandmarkRunResult>& runs);

/// A run's counts as JSON (every double written so that it reads back to the same bits).
nlohmann::json LandmarkRunJson(const LandmarkRunResult& run);
/// The counts from LandmarkRunJson's JSON; an InputError naming `source` if malformed.
LandmarkRunResult LandmarkRunFromJson(const nlohmann::json& j, const std::string& source);

}  // namespace sv
