#include "sonarvision/shapes/scenario_set.h"

#include <algorithm>
#include <fstream>
#include <memory>
#include <sstream>

#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/data_dir.h"
#include "sonarvision/core/error.h"
#include "sonarvision/core/parallel.h"
#include "sonarvision/viz/trajectory.h"

namespace sv {

namespace fs = std::filesystem;

fs::path DefaultShapeModel(Scenario s) {
  return DataDir() / "models" /
         (s == Scenario::kRu ? "shapes-ultrasonic.json" : "shapes-image.json");
}

fs::path DefaultShapeCascade() { return DataDir() / "cascades" / "shapes.xml"; }

namespace {

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The run config of a set, with the classifier it points to.
struct ScenarioSetup {
  ShapeRunConfig config;
  std::unique_ptr<Mlp> model;
  fs::path model_path;
};

ScenarioSetup SetUp(const ScenarioSetConfig& c) {
  ScenarioSetup s;
  s.config.scenario = c.scenario;
  s.model_path = c.model.empty() ? DefaultShapeModel(c.scenario) : fs::path(c.model);
  if (!c.model.empty() || fs::exists(s.model_path)) {
    s.model = std::make_unique<Mlp>(
        Mlp::FromJson(ReadTextFile(s.model_path.string()), s.model_path.string()));
    s.config.model = s.model.get();
  }
  if (c.clean_camera) s.config.sim = NxtSimConfig{};
  s.config.scenario_config.rc_stop = c.rc_stop;
  s.config.scenario_config.ruc_tracker = c.ruc_tracker;
  if (NeedsCascade(c.scenario, s.config.scenario_config)) {
    s.config.cascade = c.cascade.empty() ? DefaultShapeCascade().string() : c.cascade;
    LoadCascade(s.config.cascade);  // a bad file is one line before any run starts
  }
  return s;
}

}  // namespace

void WriteRunPicture(const ShapeRunResult& r, const fs::path& png) {
  RunResult run;
  RobotRunResult robot;
  robot.name = "nxt";
  double t = 0;
  for (const Pose2& p : r.trajectory) {
    robot.trace.push_back({t, p, {}, {}});
    t += 0.1;
  }
  run.robots.push_back(robot);
  TrajectoryPictureOptions po;
  po.cones_every_s = 0;
  po.max_side_px = 600;
  po.title = std::string(ToString(r.scenario)) + " seed " + std::to_string(r.seed) + ": " +
             (r.acquisition.acquired ? (r.object_found ? std::string("at a ") + ToString(r.truth)
                                                       : std::string("not at an object"))
                                     : r.acquisition.failure) +
             (r.predicted >= 0 ? (r.correct ? ", classified right" : ", classified wrong") : "");
  WriteTrajectoryPictures(r.world, run, {}, po, png, {});
}

namespace {

int PictureCount(const ScenarioSetConfig& c) { return c.pictures < 0 ? c.runs : c.pictures; }

// summary.json of a set from the summary and every run's JSON, in run order.
ScenarioSetReport SetReport(const ScenarioSetConfig& c, const ScenarioSetup& setup,
                            const ShapeScenarioSummary& summary, nlohmann::json per_run) {
  ScenarioSetReport rep;
  rep.summary = summary;
  rep.classified = setup.config.model != nullptr;
  nlohmann::json& j = rep.json;
  j = ToJson(rep.summary);
  j["model"] = rep.classified ? setup.model_path.string() : "";
  j["camera"] = c.clean_camera ? "clean" : "webcam";
  j["per_run"] = std::move(per_run);
  return rep;
}

}  // namespace

ScenarioSetReport RunScenarioSet(const ScenarioSetConfig& c,
                                 const std::function<void(int)>& progress) {
  const ScenarioSetup setup = SetUp(c);
  const auto runs = RunShapeScenarios(setup.config, c.runs, c.seed, c.jobs, progress);
  nlohmann::json per = nlohmann::json::array();
  for (const auto& r : runs) per.push_back(ToJson(r));
  ScenarioSetReport rep = SetReport(c, setup, Summarise(c.scenario, runs), std::move(per));
  fs::create_directories(c.out);
  const int pictures = std::min<int>(PictureCount(c), static_cast<int>(runs.size()));
  for (int i = 0; i < pictures; ++i) {
    const ShapeRunResult& r = runs[static_cast<std::size_t>(i)];
    WriteRunPicture(r, c.out / ("run-" + std::to_string(r.seed) + ".png"));
  }
  WriteFileAtomic(c.out / "summary.json", rep.json.dump(2) + "\n");
  return rep;
}

PartialHeader ScenarioSetPartialHeader(const ScenarioSetConfig& c, nlohmann::json settings,
                                       ShardSpec shard) {
  const ScenarioSetup setup = SetUp(c);
  PartialHeader h;
  h.command = "shapes scenario";
  h.seed = c.seed;
  settings["model"] = setup.config.model ? JsonDigest(ReadTextFile(setup.model_path.string())) : "";
  settings["cascade"] =
      setup.config.cascade.empty() ? "" : JsonDigest(ReadTextFile(setup.config.cascade));
  h.settings = std::move(settings);
  h.shard = shard;
  return h;
}

int RunScenarioSetShard(const ScenarioSetConfig& c, const PartialHeader& h,
                        const std::filesystem::path& dir,
                        const std::function<void(int, int)>& progress) {
  if (c.runs < 1) throw InputError("--runs: must be >= 1");
  const ScenarioSetup setup = SetUp(c);
  const PartialStore store(dir, h, static_cast<std::size_t>(c.runs));
  const std::vector<std::size_t> todo = store.Pending();
  ParallelFor(
      static_cast<int>(todo.size()), std::max(1, c.jobs),
      [&](int n) {
        const std::size_t k = todo[static_cast<std::size_t>(n)];
        ShapeRunConfig rc = setup.config;
        rc.seed = c.seed + k;
        const ShapeRunResult r = RunShapeScenario(rc);
        const bool picture = static_cast<int>(k) < PictureCount(c);
        if (picture) WriteRunPicture(r, dir / "units" / ("run-" + std::to_string(r.seed) + ".png"));
        store.Write(k, {{"run", ToJson(r)},
                        {"walls_rejected", r.acquisition.walls_rejected},
                        {"picture", picture}});
      },
      progress);
  return static_cast<int>(todo.size());
}

namespace {

// The figures Summarise counts, from a unit of a partial.
ShapeRunResult RunFromUnit(const nlohmann::json& u, const std::string& source) {
  ShapeRunResult r;
  try {
    const nlohmann::json& j = u.at("run");
    r.seed = j.at("seed").get<std::uint64_t>();
    r.acquisition.acquired = j.at("acquired").get<bool>();
    r.object_found = j.at("object_found").get<bool>();
    r.stop_ok = j.at("stop_ok").get<bool>();
    r.collisions = j.at("collisions").get<int>();
    r.acquisition.time_s = j.at("time_s").get<double>();
    r.predicted = j.contains("predicted") ? (j["predicted"] == "triangle" ? 0 : 1) : -1;
    r.correct = j.value("correct", false);
    r.acquisition.walls_rejected = u.at("walls_rejected").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": malformed scenario run (" + e.what() + ")");
  }
  return r;
}

}  // namespace

ScenarioSetReport MergeScenarioSetShards(const ScenarioSetConfig& c, const PartialHeader& h,
                                         const std::vector<std::filesystem::path>& dirs) {
  if (c.runs < 1) throw InputError("--runs: must be >= 1");
  const ScenarioSetup setup = SetUp(c);
  const std::vector<nlohmann::json> units =
      MergePartials(dirs, h, static_cast<std::size_t>(c.runs));
  std::vector<ShapeRunResult> runs;
  nlohmann::json per = nlohmann::json::array();
  std::vector<fs::path> pictures;
  for (std::size_t k = 0; k < units.size(); ++k) {
    const std::string source = "unit " + std::to_string(k) + " of the partials";
    runs.push_back(RunFromUnit(units[k], source));
    if (runs.back().seed != c.seed + k)
      throw InputError(source + ": seed " + std::to_string(runs.back().seed) + ", not " +
                       std::to_string(c.seed + k));
    per.push_back(units[k]["run"]);
    if (static_cast<int>(k) < PictureCount(c))
      pictures.push_back("run-" + std::to_string(runs.back().seed) + ".png");
  }
  ScenarioSetReport rep = SetReport(c, setup, Summarise(c.scenario, runs), std::move(per));
  fs::create_directories(c.out);
  for (const fs::path& name : pictures) {  // each in the partial of the shard that ran it
    bool copied = false;
    for (const fs::path& d : dirs) {
      if (!fs::exists(d / "units" / name)) continue;
      WriteFileAtomic(c.out / name, ReadTextFile((d / "units" / name).string()));
      copied = true;
      break;
    }
    if (!copied) throw InputError("merge: no partial holds the picture " + name.string());
  }
  WriteFileAtomic(c.out / "summary.json", rep.json.dump(2) + "\n");
  return rep;
}

bool ParseCleanCamera(const std::string& camera) {
  if (camera != "webcam" && camera != "clean")
    throw InputError("--camera: must be webcam or clean, not '" + camera + "'");
  return camera == "clean";
}

namespace {

// The runs' config of a collection; the cascade loaded once to check it.
ShapeRunConfig DatasetRunConfig(const ScenarioDatasetConfig& c) {
  ShapeRunConfig cfg;
  cfg.scenario = c.data.scenario;
  if (c.clean_camera) cfg.sim = NxtSimConfig{};
  if (NeedsCascade(c.data.scenario, cfg.scenario_config)) {
    cfg.cascade = DefaultShapeCascade().string();
    LoadCascade(cfg.cascade);
  }
  return cfg;
}

// The units of a sharded collection: the collection's own cap, whatever --runs is.
std::size_t DatasetUnits(const ScenarioDatasetConfig& c) {
  ShapeDatasetConfig d = c.data;
  d.max_runs = 0;
  return static_cast<std::size_t>(d.RunCap());
}

}  // namespace

Dataset CollectScenarioDataset(const ScenarioDatasetConfig& c,
                               const std::function<void(int, int)>& progress, int* runs_used) {
  c.data.RunCap();
  return CollectShapeDataset(c.data, DatasetRunConfig(c), c.jobs, progress, runs_used);
}

PartialHeader ScenarioDatasetPartialHeader(const ScenarioDatasetConfig& c, nlohmann::json settings,
                                           ShardSpec shard) {
  const ShapeRunConfig run = DatasetRunConfig(c);
  PartialHeader h;
  h.command = "shapes dataset";
  h.seed = c.data.seed;
  settings["cascade"] = run.cascade.empty() ? "" : JsonDigest(ReadTextFile(run.cascade));
  h.settings = std::move(settings);
  h.shard = shard;
  return h;
}

int RunScenarioDatasetShard(const ScenarioDatasetConfig& c, int runs, const PartialHeader& h,
                            const std::filesystem::path& dir,
                            const std::function<void(int, int)>& progress) {
  const std::size_t units = DatasetUnits(c);
  if (runs < 1 || static_cast<std::size_t>(runs) > units)
    throw InputError("--runs: must be 1 to " + std::to_string(units) +
                     " (40 x --samples) with --shard, not " + std::to_string(runs));
  const ShapeRunConfig base = DatasetRunConfig(c);
  const PartialStore store(dir, h, units);
  std::vector<std::size_t> todo = store.Pending();
  todo.erase(std::lower_bound(todo.begin(), todo.end(), static_cast<std::size_t>(runs)),
             todo.end());
  ParallelFor(
      static_cast<int>(todo.size()), std::max(1, c.jobs),
      [&](int n) {
        const std::size_t k = todo[static_cast<std::size_t>(n)];
        ShapeRunConfig rc = base;
        rc.seed = c.data.seed + k;
        const ShapeRunResult r = RunShapeScenario(rc);
        store.Write(k, {{"seed", r.seed},
                        {"sample", IsShapeSample(r)},
                        {"class", ToString(r.truth)},
                        {"features", r.acquisition.features}});
      },
      progress);
  return static_cast<int>(todo.size());
}

namespace {

// What a merge needs of a `shapes dataset` unit.
struct DatasetUnit {
  bool sample = false;
  ShapeClass truth = ShapeClass::kRectangle;
  std::vector<int> features;
};

// Unit `k` of the partials, checked: the run in arena `seed`, a sample of `width` features.
DatasetUnit DatasetUnitFromJson(const nlohmann::json& u, std::size_t k, std::uint64_t seed,
                                std::size_t width) {
  const std::string source = "unit " + std::to_string(k) + " of the partials";
  DatasetUnit d;
  std::string cls;
  try {
    if (u.at("seed").get<std::uint64_t>() != seed)
      throw InputError(source + ": seed " + u.at("seed").dump() + ", not " + std::to_string(seed));
    cls = u.at("class").get<std::string>();
    d.features = u.at("features").get<std::vector<int>>();
    d.sample = u.at("sample").get<bool>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": malformed dataset run (" + e.what() + ")");
  }
  if ((cls != "triangle" && cls != "rectangle") || (d.sample && d.features.size() != width))
    throw InputError(source + ": a sample of class '" + cls + "' with " +
                     std::to_string(d.features.size()) + " features, not " + std::to_string(width));
  d.truth = cls == "triangle" ? ShapeClass::kTriangle : ShapeClass::kRectangle;
  return d;
}

}  // namespace

Dataset MergeScenarioDatasetShards(const ScenarioDatasetConfig& c, const PartialHeader& h,
                                   const std::vector<std::filesystem::path>& dirs, int* runs_used) {
  ShapeDatasetBuilder b(c.data);
  const std::size_t units = DatasetUnits(c);
  const std::size_t width = b.dataset().attributes.size() - 1;
  auto take = [&](std::size_t k, const nlohmann::json& u) {
    const DatasetUnit d = DatasetUnitFromJson(u, k, c.data.seed + k, width);
    return b.Take(d.sample, d.truth, d.features);
  };
  auto hint = [&](std::size_t k) {
    return ", and the dataset has " + std::to_string(b.dataset().size()) + " of its " +
           std::to_string(c.data.samples) + " samples before it: run the shards again with " +
           "--runs " + std::to_string(k + 1) + " or more (the runs done are kept)";
  };
  MergePartialsWhile(dirs, h, units, take, hint);
  if (!b.Full())
    throw InputError("shapes dataset: only " + std::to_string(b.dataset().size()) + " samples in " +
                     std::to_string(units) + " runs");
  if (runs_used) *runs_used = b.runs();
  return b.dataset();
}

}  // namespace sv
