#pragma once
// Where the simulated NXT meets the recognition scenarios: one scenario run in one arena with
// its ground truth (which object the robot stopped at, how far it really was, its class),
// summaries over many runs, and dataset collection by running the scenarios (section 6: 60
// ultrasonic samples, 222 image samples).
//
// @code
//   ShapeRunConfig cfg;
//   cfg.scenario = Scenario::kRuc;
//   cfg.seed = 4;
//   ShapeRunResult r = RunShapeScenario(cfg);
//   Dataset d = CollectShapeDataset(ShapeDatasetConfig{}, {}, /*jobs=*/2, nullptr);
// @endcode

#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/objdetect.hpp>
#include <string>
#include <vector>

#include "sonarvision/core/dataset.h"
#include "sonarvision/nn/mlp.h"
#include "sonarvision/recognition/scenarios.h"
#include "sonarvision/shapes/shape_worlds.h"
#include "sonarvision/sim/nxt_sim.h"
#include "sonarvision/sim/world.h"

namespace sv {

struct ShapeRunConfig {
  Scenario scenario = Scenario::kRu;
  std::uint64_t seed = 1;  ///< the arena (shapes:SEED) and every random choice of the run
  ScenarioConfig scenario_config;
  /// The NXT; its camera is the realistic webcam by default (docs/camera-model.md), the clean
  /// renderer with NxtSimConfig{}.
  NxtSimConfig sim = NxtSimConfig{}.WithWebcam();
  const Mlp* model = nullptr;  ///< classifier of the features, if any
  /// Rc's detector: an OpenCV cascade XML file. Each run in progress has a classifier of its
  /// own (detectMultiScale keeps per-call state in the classifier, so one cannot be shared).
  std::string cascade;
  double stop_tolerance_m = 0.05;  ///< "stopped at the right distance": 20 cm +- this
};

struct ShapeRunResult {
  std::uint64_t seed = 0;
  Scenario scenario = Scenario::kRu;
  Acquisition acquisition;
  int object = -1;  ///< the arena object in front of the sensor when the robot stopped
  ShapeClass truth = ShapeClass::kRectangle;
  bool object_found = false;
  double stop_distance_m = -1.0;  ///< true distance from the sensor to that object
  bool stop_ok = false;
  int predicted = -1;  ///< class index of the model's answer (0 triangle, 1 rectangle)
  bool correct = false;
  int collisions = 0;
  World world;
  std::vector<Pose2> trajectory;
};

/// One run; `cascade` is Rc's detector when given, else one loaded from config.cascade.
ShapeRunResult RunShapeScenario(const ShapeRunConfig& config,
                                cv::CascadeClassifier* cascade = nullptr);

/// A classifier loaded from `path` (InputError naming the file when it does not load).
cv::CascadeClassifier LoadCascade(const std::string& path);

struct ShapeScenarioSummary {
  Scenario scenario = Scenario::kRu;
  int runs = 0, objects_found = 0, stops_ok = 0, acquired = 0, classified = 0, correct = 0;
  int collisions = 0, walls_rejected = 0;
  double time_mean_s = 0.0;
};
ShapeScenarioSummary Summarise(Scenario s, const std::vector<ShapeRunResult>& runs);
nlohmann::json ToJson(const ShapeScenarioSummary& s);
nlohmann::json ToJson(const ShapeRunResult& r);

/// The ARFF header of a scenario's samples: a1..a6 or a1..a11, zeros, ones, class
/// {triangle, rectangle}.
Dataset ShapeDatasetHeader(Scenario s);

/// A dataset collection: the scenario run in arenas seed, seed + 1, ..., each run that
/// acquired a representation of an object a sample (the truth labels it), until `samples` are
/// kept; with `balanced`, half of each class.
struct ShapeDatasetConfig {
  Scenario scenario = Scenario::kRu;
  int samples = 60;
  std::uint64_t seed = 1000;
  bool balanced = true;
  int max_runs = 0;  ///< arenas seed .. seed + max_runs - 1 at most; 0: 40 x samples
  /// max_runs, or its default; InputError on a bad sample count or cap.
  int RunCap() const;
};

/// The samples of a collection as its runs arrive, in seed order.
class ShapeDatasetBuilder {
 public:
  explicit ShapeDatasetBuilder(const ShapeDatasetConfig& config);
  /// Takes the next run: a sample when `sample` (of class `truth`, with `features`) unless
  /// its class is full. Returns false once the dataset has its samples (and takes no more).
  bool Take(bool sample, ShapeClass truth, const std::vector<int>& features);
  bool Take(const ShapeRunResult& run);
  bool Full() const { return static_cast<int>(data_.size()) >= samples_; }
  int runs() const { return runs_; }  ///< the runs taken
  const Dataset& dataset() const { return data_; }

 private:
  Dataset data_;
  int samples_;
  bool balanced_;
  int per_class_[2] = {0, 0};
  int runs_ = 0;
};

/// Whether a run gives a collection a sample: it acquired a representation at an object.
bool IsShapeSample(const ShapeRunResult& run);

/// Collects `config`'s dataset, `base` the runs' config, `jobs` runs in parallel, results
/// taken in seed order; InputError when the cap is reached first. `runs_used`: the runs it
/// took (the last one gave the last sample).
Dataset CollectShapeDataset(const ShapeDatasetConfig& config, const ShapeRunConfig& base, int jobs,
                            const std::function<void(int kept, int runs)>& progress,
                            int* runs_used = nullptr);

/// Runs `runs` scenarios in arenas seed .. seed + runs - 1, `jobs` in parallel.
std::vector<ShapeRunResult> RunShapeScenarios(const ShapeRunConfig& base, int runs,
                                              std::uint64_t seed, int jobs,
                                              const std::function<void(int done)>& progress);

}  // namespace sv
