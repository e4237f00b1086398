#include "sonarvision/shapes/shape_runs.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <utility>

#include "sonarvision/core/error.h"
#include "sonarvision/core/parallel.h"
#include "sonarvision/sim/world_io.h"

namespace sv {

cv::CascadeClassifier LoadCascade(const std::string& path) {
  cv::CascadeClassifier c;
  if (path.empty() || !std::filesystem::exists(path) || !c.load(path) || c.empty())
    throw InputError(path + ": not a loadable cascade (train one with `cascade train`)");
  return c;
}

ShapeRunResult RunShapeScenario(const ShapeRunConfig& cfg, cv::CascadeClassifier* cascade) {
  cv::CascadeClassifier own;
  if (cascade == nullptr && NeedsCascade(cfg.scenario, cfg.scenario_config) &&
      !cfg.cascade.empty()) {
    own = LoadCascade(cfg.cascade);
    cascade = &own;
  }
  const ShapeArena arena = MakeShapeArena(cfg.seed);
  ShapeRunResult r;
  r.seed = cfg.seed;
  r.scenario = cfg.scenario;
  r.world = ParseWorldYaml(ShapeArenaYaml(arena), "shapes:" + std::to_string(cfg.seed), ".");
  NxtSimConfig sc = cfg.sim;
  sc.image.illumination *= arena.illumination;
  NxtSim nxt(r.world, arena.start, sc, cfg.seed * 2 + 1);
  Rng rng(cfg.seed * 2 + 2);
  r.acquisition = RunScenario(cfg.scenario, nxt, cfg.scenario_config, rng, cascade);
  r.collisions = nxt.collisions();
  r.trajectory = nxt.trajectory();
  if (r.acquisition.acquired) {
    r.object = nxt.ObjectAhead(3.0);
    if (r.object >= 0) {
      r.object_found = true;
      r.truth = arena.objects[static_cast<std::size_t>(r.object)].shape;
      const Vec3 o = nxt.SensorOrigin();
      const BoxTester bt(r.world.boxes[static_cast<std::size_t>(r.object)].Footprint());
      r.stop_distance_m = bt.DistanceToSegment({{o.x, o.y}, {o.x, o.y}});
      r.stop_ok =
          std::abs(r.stop_distance_m - cfg.scenario_config.stop_cm / 100.0) <= cfg.stop_tolerance_m;
    }
    if (cfg.model != nullptr) {
      std::vector<double> row(r.acquisition.features.begin(), r.acquisition.features.end());
      row.push_back(Dataset::Missing());
      const std::vector<double> p = cfg.model->Distribution(row);
      r.predicted = static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
      const int truth_index = r.truth == ShapeClass::kTriangle ? 0 : 1;
      r.correct = r.object_found && r.predicted == truth_index;
    }
  }
  return r;
}

ShapeScenarioSummary Summarise(Scenario s, const std::vector<ShapeRunResult>& runs) {
  ShapeScenarioSummary m;
  m.scenario = s;
  double t = 0;
  for (const ShapeRunResult& r : runs) {
    ++m.runs;
    m.objects_found += r.object_found;
    m.stops_ok += r.stop_ok;
    m.acquired += r.acquisition.acquired;
    m.classified += r.predicted >= 0;
    m.correct += r.correct;
    m.collisions += r.collisions;
    m.walls_rejected += r.acquisition.walls_rejected;
    t += r.acquisition.time_s;
  }
  m.time_mean_s = runs.empty() ? 0.0 : t / double(runs.size());
  return m;
}

nlohmann::json ToJson(const ShapeScenarioSummary& s) {
  auto rate = [&](int k) { return s.runs ? double(k) / s.runs : 0.0; };
  return {{"scenario", ToString(s.scenario)},
          {"runs", s.runs},
          {"objects_found", s.objects_found},
          {"stops_at_distance", s.stops_ok},
          {"representations_acquired", s.acquired},
          {"classified", s.classified},
          {"correct", s.correct},
          {"correct_rate", rate(s.correct)},
          {"found_rate", rate(s.objects_found)},
          {"collisions", s.collisions},
          {"walls_rejected", s.walls_rejected},
          {"time_mean_s", s.time_mean_s}};
}

nlohmann::json ToJson(const ShapeRunResult& r) {
  nlohmann::json j = {{"seed", r.seed},
                      {"scenario", ToString(r.scenario)},
                      {"acquired", r.acquisition.acquired},
                      {"features", r.acquisition.features},
                      {"object_found", r.object_found},
                      {"stop_distance_m", r.stop_distance_m},
                      {"stop_ok", r.stop_ok},
                      {"collisions", r.collisions},
                      {"time_s", r.acquisition.time_s}};
  if (r.object_found) j["truth"] = ToString(r.truth);
  if (r.predicted >= 0) {
    j["predicted"] = r.predicted == 0 ? "triangle" : "rectangle";
    j["correct"] = r.correct;
  }
  if (!r.acquisition.failure.empty()) j["failure"] = r.acquisition.failure;
  return j;
}

Dataset ShapeDatasetHeader(Scenario s) {
  Dataset d;
  const bool us = s == Scenario::kRu;
  d.relation = us ? "ultrasonic" : "image";
  const int diffs = us ? 6 : 11;
  for (int i = 1; i <= diffs; ++i) d.attributes.push_back({"a" + std::to_string(i), false, {}});
  d.attributes.push_back({"zeros", false, {}});
  d.attributes.push_back({"ones", false, {}});
  d.attributes.push_back({"class", true, {"triangle", "rectangle"}});
  d.class_index = static_cast<int>(d.attributes.size()) - 1;
  return d;
}

namespace {

// Rc's classifiers, one per run in progress (cv::CascadeClassifier is not safe to share):
// loaded when a run finds none free, handed back when it ends.
class CascadePool {
 public:
  explicit CascadePool(std::string path) : path_(std::move(path)) {}
  cv::CascadeClassifier Take() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (!free_.empty()) {
        cv::CascadeClassifier c = std::move(free_.back());
        free_.pop_back();
        return c;
      }
    }
    return LoadCascade(path_);
  }
  void Give(cv::CascadeClassifier c) {
    std::lock_guard<std::mutex> lock(mu_);
    free_.push_back(std::move(c));
  }

 private:
  const std::string path_;
  std::mutex mu_;
  std::vector<cv::CascadeClassifier> free_;  // guarded by mu_
};

// The runs of seeds [from, from + n) on `jobs` threads, in seed order.
std::vector<ShapeRunResult> ParallelRuns(const ShapeRunConfig& base, std::uint64_t from, int n,
                                         int jobs) {
  std::vector<ShapeRunResult> out(static_cast<std::size_t>(n));
  const bool rc = NeedsCascade(base.scenario, base.scenario_config) && !base.cascade.empty();
  CascadePool cascades(base.cascade);
  ParallelFor(n, std::max(1, jobs), [&](int i) {
    ShapeRunConfig c = base;
    c.seed = from + static_cast<std::uint64_t>(i);
    if (!rc) {
      out[static_cast<std::size_t>(i)] = RunShapeScenario(c, nullptr);
      return;
    }
    cv::CascadeClassifier cascade = cascades.Take();
    out[static_cast<std::size_t>(i)] = RunShapeScenario(c, &cascade);
    cascades.Give(std::move(cascade));
  });
  return out;
}

}  // namespace

std::vector<ShapeRunResult> RunShapeScenarios(const ShapeRunConfig& base, int runs,
                                              std::uint64_t seed, int jobs,
                                              const std::function<void(int)>& progress) {
  if (runs < 1) throw InputError("--runs: must be >= 1");
  std::vector<ShapeRunResult> all;
  const int batch = std::max(1, jobs) * 4;
  for (int done = 0; done < runs; done += batch) {
    const int n = std::min(batch, runs - done);
    auto part = ParallelRuns(base, seed + static_cast<std::uint64_t>(done), n, jobs);
    for (auto& r : part) all.push_back(std::move(r));
    if (progress) progress(static_cast<int>(all.size()));
  }
  return all;
}

int ShapeDatasetConfig::RunCap() const {
  if (samples < 2) throw InputError("--samples: must be >= 2");
  if (balanced && samples % 2 != 0) throw InputError("--samples: must be even when balanced");
  if (max_runs < 0) throw InputError("--runs: must be >= 1");
  return max_runs > 0 ? max_runs : 40 * samples;
}

ShapeDatasetBuilder::ShapeDatasetBuilder(const ShapeDatasetConfig& c)
    : data_(ShapeDatasetHeader(c.scenario)), samples_(c.samples), balanced_(c.balanced) {
  c.RunCap();
}

bool ShapeDatasetBuilder::Take(bool sample, ShapeClass truth, const std::vector<int>& features) {
  if (Full()) return false;
  ++runs_;
  const int k = truth == ShapeClass::kTriangle ? 0 : 1;
  if (sample && !(balanced_ && per_class_[k] >= samples_ / 2)) {
    ++per_class_[k];
    std::vector<double> row(features.begin(), features.end());
    row.push_back(k);
    data_.rows.push_back(std::move(row));
    data_.weights.push_back(1.0);
  }
  return !Full();
}

bool IsShapeSample(const ShapeRunResult& r) { return r.acquisition.acquired && r.object_found; }

bool ShapeDatasetBuilder::Take(const ShapeRunResult& r) {
  return Take(IsShapeSample(r), r.truth, r.acquisition.features);
}

Dataset CollectShapeDataset(const ShapeDatasetConfig& config, const ShapeRunConfig& base, int jobs,
                            const std::function<void(int, int)>& progress, int* runs_used) {
  const int cap = config.RunCap();
  ShapeDatasetBuilder b(config);
  ShapeRunConfig c = base;
  c.scenario = config.scenario;
  c.model = nullptr;
  const int batch = std::max(1, jobs) * 4;
  for (int runs = 0; !b.Full(); runs += batch) {
    if (runs >= cap) {
      throw InputError("shapes dataset: only " + std::to_string(b.dataset().size()) +
                       " samples in " + std::to_string(cap) + " runs");
    }
    const auto part = ParallelRuns(c, config.seed + static_cast<std::uint64_t>(runs),
                                   std::min(batch, cap - runs), jobs);
    for (const ShapeRunResult& r : part)
      if (!b.Take(r)) break;
    if (progress)
      progress(static_cast<int>(b.dataset().size()), runs + static_cast<int>(part.size()));
  }
  if (runs_used) *runs_used = b.runs();
  return b.dataset();
}

}  // namespace sv
