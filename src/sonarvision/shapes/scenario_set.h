#pragma once
// A set of scenario runs as `sonarvision shapes scenario` makes it: the classifier and the
// cascade (by default the shipped ones in the data folder), the runs in arenas seed ..
// seed + runs - 1, one trajectory picture per run and summary.json (the summary, the model
// used and every run) in the output folder; and the datasets of `shapes dataset`.
//
// @code
//   ScenarioSetConfig c;
//   c.scenario = Scenario::kRuc;
//   const ScenarioSetReport r = RunScenarioSet(c, {});  // writes shapes-out/
//   std::cout << r.summary.correct << " correct\n";
// @endcode

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "sonarvision/core/shard.h"
#include "sonarvision/shapes/shape_runs.h"

namespace sv {

/// The shipped classifier of a scenario's features: models/shapes-ultrasonic.json for Ru,
/// models/shapes-image.json otherwise, in DataDir().
std::filesystem::path DefaultShapeModel(Scenario s);
/// The shipped detector of Rc: cascades/shapes.xml in DataDir().
std::filesystem::path DefaultShapeCascade();

struct ScenarioSetConfig {
  Scenario scenario = Scenario::kRuc;
  int runs = 10;
  std::uint64_t seed = 1;
  std::filesystem::path out = "shapes-out";
  std::string model;    ///< the classifier; empty: DefaultShapeModel, none if it is absent
  std::string cascade;  ///< Rc's (and Ruc's) detector; empty: DefaultShapeCascade
  RcStop rc_stop = RcStop::kFrames;               ///< Rc's stop rule
  RucTracker ruc_tracker = RucTracker::kCascade;  ///< Ruc's tracker
  int jobs = 2;
  int pictures = -1;          ///< trajectory pictures of the first N runs; < 0: every run
  bool clean_camera = false;  ///< the clean renderer instead of the realistic webcam
};

struct ScenarioSetReport {
  ShapeScenarioSummary summary;
  bool classified = false;  ///< a model classified the representations
  nlohmann::json json;      ///< what summary.json holds
};

/// Loads the model and the cascade (InputError naming a file that does not load, before any
/// run), runs the scenarios and writes the output folder. `progress` hears the runs done.
ScenarioSetReport RunScenarioSet(const ScenarioSetConfig& config,
                                 const std::function<void(int done)>& progress);

/// The partial header of `shapes scenario` (core/shard.h; a unit is the run in arena seed + k):
/// the first seed, `settings` (the command's flags) and the digests of the model and cascade
/// files, of shard `shard`.
PartialHeader ScenarioSetPartialHeader(const ScenarioSetConfig& config, nlohmann::json settings,
                                       ShardSpec shard);
/// Runs the shard's runs not yet in `dir` (resume), config.jobs at a time, each written (with
/// its picture when it is one of the first config.pictures) as soon as it is done. Returns the
/// number computed now.
int RunScenarioSetShard(const ScenarioSetConfig& config, const PartialHeader& header,
                        const std::filesystem::path& dir,
                        const std::function<void(int, int)>& progress = {});
/// Writes config.out from the partials in `dirs` (checked by MergePartials): the files of
/// RunScenarioSet, byte for byte.
ScenarioSetReport MergeScenarioSetShards(const ScenarioSetConfig& config,
                                         const PartialHeader& header,
                                         const std::vector<std::filesystem::path>& dirs);

/// --camera's value: "webcam" (false) or "clean" (true, the clean renderer); else InputError.
bool ParseCleanCamera(const std::string& camera);

/// A dataset collection as `shapes dataset` makes it.
struct ScenarioDatasetConfig {
  ShapeDatasetConfig data;
  bool clean_camera = false;  ///< the clean renderer instead of the realistic webcam
  int jobs = 2;
};

/// CollectShapeDataset with the default run config and, for Rc and Ruc, the shipped cascade
/// (InputError before any run when it does not load).
Dataset CollectScenarioDataset(const ScenarioDatasetConfig& config,
                               const std::function<void(int kept, int runs)>& progress,
                               int* runs_used = nullptr);

/// The partial header of `shapes dataset` (core/shard.h): a unit is the run in arena seed + k,
/// of at most 40 x samples (the collection's own cap, whatever --runs is); the first seed,
/// `settings` (the command's flags) and the cascade's digest, of shard `shard`.
PartialHeader ScenarioDatasetPartialHeader(const ScenarioDatasetConfig& config,
                                           nlohmann::json settings, ShardSpec shard);
/// Runs the shard's runs among the first `runs` that are not yet in `dir` (resume; a later
/// call with more `runs` extends the partial), config.jobs at a time, each written as soon
/// as it is done. Returns the number computed now.
int RunScenarioDatasetShard(const ScenarioDatasetConfig& config, int runs,
                            const PartialHeader& header, const std::filesystem::path& dir,
                            const std::function<void(int, int)>& progress = {});
/// CollectScenarioDataset's dataset, row for row, from the partials in `dirs`: their runs in
/// seed order until it has its samples (MergePartialsWhile); a run missing before that is an
/// InputError naming its shard and the --runs that would hold it.
Dataset MergeScenarioDatasetShards(const ScenarioDatasetConfig& config, const PartialHeader& header,
                                   const std::vector<std::filesystem::path>& dirs,
                                   int* runs_used = nullptr);

/// A run's trajectory in its arena as PNG, titled with the seed and the outcome.
void WriteRunPicture(const ShapeRunResult& run, const std::filesystem::path& png);

}  // namespace sv
