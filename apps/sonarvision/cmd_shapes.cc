// `sonarvision shapes ...`: the recognition paper's shape pipeline and scenarios.

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <optional>
#include <sstream>

#include "commands.h"
#include "experiment_report.h"
#include "sim_session.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/eval/arff.h"
#include "sonarvision/shapes/shape_runs.h"
#include "sonarvision/vision/landmark_detector.h"
#include "sonarvision/vision/shape_pipeline.h"
#include "sonarvision/viz/trajectory.h"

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

struct ScenarioArgs {
  std::string scenario = "ruc";
  int runs = 10;
  std::uint64_t seed = 1;
  std::string out = "shapes-out";
  std::string model;
  std::string cascade;
  int jobs = 2;
  int pictures = -1;
  bool json = false;
};

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The shipped data: $SV_DATA_DIR, else the source tree's data/.
std::filesystem::path DataDir() {
  const char* env = std::getenv("SV_DATA_DIR");
  return env != nullptr ? std::filesystem::path(env) : std::filesystem::path(SONARVISION_DATA_DIR);
}

std::filesystem::path DefaultShapeModel(Scenario s) {
  return DataDir() / "models" /
         (s == Scenario::kRu ? "shapes-ultrasonic.json" : "shapes-image.json");
}

std::filesystem::path DefaultCascade() { return DataDir() / "cascades" / "shapes.xml"; }

void WriteRunPicture(const ShapeRunResult& r, const std::filesystem::path& png) {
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

// The recognition paper's Tables 1-6 (section 6), for printing beside ours.
struct PaperCells {
  const char* metric;
  const char* dataset;  // "image" or "ultrasonic"
  double lr;
  std::array<double, 6> values;  // epochs 25, 50, 100, 500, 10000, 200000
};
constexpr std::array<int, 6> kPaperEpochs{25, 50, 100, 500, 10000, 200000};
const std::vector<PaperCells>& PaperTables() {
  static const std::vector<PaperCells> t = {
      // Table 1 (image) and Table 2 (ultrasonic): success rate and its SD.
      {"percent_correct", "image", 0.3, {90.92, 91.41, 92.09, 92.66, 92.44, 92.67}},
      {"percent_correct_sd", "image", 0.3, {5.95, 5.66, 5.48, 4.73, 5.03, 5.23}},
      {"percent_correct", "image", 0.9, {91.10, 92.17, 92.63, 92.68, 92.26, 92.22}},
      {"percent_correct_sd", "image", 0.9, {6.34, 5.72, 5.51, 5.26, 5.04, 4.90}},
      {"percent_correct", "ultrasonic", 0.3, {81.67, 81.17, 80.50, 78.67, 79.17, 79.00}},
      {"percent_correct_sd", "ultrasonic", 0.3, {15.98, 15.65, 15.54, 16.25, 15.96, 15.28}},
      {"percent_correct", "ultrasonic", 0.9, {80.67, 80.00, 81.17, 80.50, 80.50, 80.50}},
      {"percent_correct_sd", "ultrasonic", 0.9, {16.02, 16.07, 14.92, 15.36, 14.80, 15.54}},
      // Tables 3-6: image lr 0.3, image lr 0.9, ultrasonic lr 0.3, ultrasonic lr 0.9.
      {"f_weighted", "image", 0.3, {0.923, 0.932, 0.928, 0.914, 0.919, 0.919}},
      {"auc_weighted", "image", 0.3, {0.972, 0.968, 0.969, 0.977, 0.974, 0.973}},
      {"mae", "image", 0.3, {0.110, 0.101, 0.092, 0.077, 0.084, 0.085}},
      {"rae", "image", 0.3, {22.1, 20.1, 18.3, 15.3, 16.9, 17.0}},
      {"f_weighted", "image", 0.9, {0.937, 0.932, 0.910, 0.910, 0.905, 0.914}},
      {"auc_weighted", "image", 0.9, {0.968, 0.968, 0.965, 0.969, 0.972, 0.974}},
      {"mae", "image", 0.9, {0.100, 0.096, 0.090, 0.093, 0.094, 0.090}},
      {"rae", "image", 0.9, {20.0, 14.1, 18.1, 18.6, 18.8, 18.0}},
      {"f_weighted", "ultrasonic", 0.3, {0.817, 0.817, 0.783, 0.733, 0.767, 0.750}},
      {"auc_weighted", "ultrasonic", 0.3, {0.858, 0.856, 0.846, 0.859, 0.846, 0.838}},
      {"mae", "ultrasonic", 0.3, {0.296, 0.263, 0.248, 0.256, 0.261, 0.264}},
      {"rae", "ultrasonic", 0.3, {59.1, 52.7, 49.7, 51.2, 52.2, 52.8}},
      {"f_weighted", "ultrasonic", 0.9, {0.800, 0.816, 0.800, 0.816, 0.817, 0.800}},
      {"auc_weighted", "ultrasonic", 0.9, {0.846, 0.843, 0.870, 0.866, 0.877, 0.873}},
      {"mae", "ultrasonic", 0.9, {0.248, 0.253, 0.238, 0.219, 0.188, 0.186}},
      {"rae", "ultrasonic", 0.9, {49.6, 50.5, 47.5, 43.7, 37.6, 37.2}},
  };
  return t;
}

// paper.md: each of the paper's six tables with our value and the paper's in every cell.
std::string PaperComparison(const ExperimentConfig& c, const ExperimentReport& rep,
                            const std::map<std::string, std::string>& dataset_of) {
  auto ours = [&](const std::string& ds, double lr, int epochs, const std::string& metric,
                  bool* found) {
    for (const CellSummary& cell : rep.cells) {
      auto it = dataset_of.find(cell.dataset);
      if (it == dataset_of.end() || it->second != ds || std::abs(cell.lr - lr) > 1e-9 ||
          cell.epochs != epochs)
        continue;
      const bool sd = metric == "percent_correct_sd";
      const auto& m = sd ? cell.sd : cell.mean;
      auto v = m.find(sd ? "percent_correct" : metric);
      if (v == m.end()) continue;
      *found = true;
      std::string mark =
          metric == "percent_correct" && cell.mark != ' ' ? std::string(1, cell.mark) : "";
      char buf[48];
      std::snprintf(buf, sizeof buf,
                    metric.rfind("percent", 0) == 0 || metric == "rae" ? "%.2f%s" : "%.3f%s",
                    v->second, mark.c_str());
      return std::string(buf);
    }
    *found = false;
    return std::string("-");
  };
  static const std::map<std::string, std::string> kNames = {
      {"percent_correct", "Success rate (%)"},
      {"percent_correct_sd", "Standard deviation (%)"},
      {"f_weighted", "F-Measure"},
      {"auc_weighted", "Area under ROC curve"},
      {"mae", "Mean Absolute Error"},
      {"rae", "Relative Absolute Error (%)"}};
  std::ostringstream md;
  md << "# The recognition paper's Tables 1-6: ours (paper)\n\n"
     << c.runs << " x " << c.folds << "-fold cross-validation, momentum " << c.momentum << ", mode "
     << (c.fast ? "fast" : "Weka-exact") << ". Tables 3-6 are means over the " << c.runs * c.folds
     << " folds (the paper's are one 10-fold run). Success-rate marks: "
     << "corrected resampled t-test against lr " << c.baseline_lr << " / " << c.baseline_epochs
     << " epochs at " << c.significance << " (v higher, * lower).\n";
  const struct {
    const char* title;
    const char* ds;
    std::vector<double> lrs;
    std::vector<std::string> metrics;
  } tables[] = {
      {"Table 1: image dataset, success rates",
       "image",
       {0.3, 0.9},
       {"percent_correct", "percent_correct_sd"}},
      {"Table 2: ultrasonic dataset, success rates",
       "ultrasonic",
       {0.3, 0.9},
       {"percent_correct", "percent_correct_sd"}},
      {"Table 3: image dataset, learning rate 0.3",
       "image",
       {0.3},
       {"f_weighted", "auc_weighted", "mae", "rae"}},
      {"Table 4: image dataset, learning rate 0.9",
       "image",
       {0.9},
       {"f_weighted", "auc_weighted", "mae", "rae"}},
      {"Table 5: ultrasonic dataset, learning rate 0.3",
       "ultrasonic",
       {0.3},
       {"f_weighted", "auc_weighted", "mae", "rae"}},
      {"Table 6: ultrasonic dataset, learning rate 0.9",
       "ultrasonic",
       {0.9},
       {"f_weighted", "auc_weighted", "mae", "rae"}},
  };
  for (const auto& t : tables) {
    md << "\n## " << t.title << "\n\n| Maximum number of iterations |";
    for (int e : kPaperEpochs) md << " " << e << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < kPaperEpochs.size(); ++i) md << "---|";
    md << "\n";
    for (double lr : t.lrs) {
      for (const std::string& metric : t.metrics) {
        const PaperCells* paper = nullptr;
        for (const PaperCells& p : PaperTables()) {
          if (p.metric == metric && p.dataset == std::string(t.ds) && std::abs(p.lr - lr) < 1e-9)
            paper = &p;
        }
        md << "| " << kNames.at(metric)
           << (t.lrs.size() > 1 ? " [LR = " + std::to_string(lr).substr(0, 3) + "]" : "") << " |";
        for (std::size_t i = 0; i < kPaperEpochs.size(); ++i) {
          bool found = false;
          const std::string v = ours(t.ds, lr, kPaperEpochs[i], metric, &found);
          char pb[32];
          std::snprintf(pb, sizeof pb, paper->values[i] < 1.0 ? "%.3f" : "%.2f", paper->values[i]);
          md << " " << v << " (" << pb << ") |";
        }
        md << "\n";
      }
    }
  }
  return md.str();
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

  auto sa = std::make_shared<ScenarioArgs>();
  CLI::App* sc = sh->add_subcommand(
      "scenario", "Run a sensing scenario (ru, rc, ruc) in random arenas, end to end");
  sc->add_option("scenario", sa->scenario, "ru (ultrasonic), rc (camera), ruc (both)")->required();
  sc->add_option("--runs", sa->runs, "Runs (arenas shapes:SEED .. SEED+RUNS-1)")
      ->capture_default_str();
  sc->add_option("--seed", sa->seed, "First arena and seed")->capture_default_str();
  sc->add_option("--out", sa->out, "Output directory (summary JSON, one picture per run)")
      ->capture_default_str();
  sc->add_option("--model", sa->model,
                 "Classifier model (default: data/models/shapes-ultrasonic.json for ru, "
                 "shapes-image.json otherwise; none if absent)");
  sc->add_option("--cascade", sa->cascade, "Rc's detector (default: data/cascades/shapes.xml)");
  sc->add_option("--jobs", sa->jobs, "Runs in parallel")->capture_default_str();
  sc->add_option("--pictures", sa->pictures,
                 "Trajectory pictures of the first N runs (default: every run)");
  sc->add_flag("--json", sa->json, "Print the summary as JSON");
  sc->callback([=] {
    *action = [=] {
      const Scenario s = ParseScenario(sa->scenario);
      ShapeRunConfig cfg;
      cfg.scenario = s;
      std::optional<Mlp> model;
      const std::filesystem::path mp =
          sa->model.empty() ? DefaultShapeModel(s) : std::filesystem::path(sa->model);
      if (!sa->model.empty() || std::filesystem::exists(mp)) {
        model = Mlp::FromJson(ReadTextFile(mp.string()), mp.string());
        cfg.model = &*model;
      }
      if (s == Scenario::kRc) {
        cfg.cascade = sa->cascade.empty() ? DefaultCascade().string() : sa->cascade;
        LoadCascade(cfg.cascade);  // a bad file is one line before any run starts
      }
      Progress progress("shapes scenario " + sa->scenario, !sa->json);
      const auto runs = RunShapeScenarios(cfg, sa->runs, sa->seed, sa->jobs,
                                          [&](int done) { progress.Update(done, sa->runs); });
      progress.Finish();
      const ShapeScenarioSummary sum = Summarise(s, runs);
      nlohmann::json j = ToJson(sum);
      j["model"] = cfg.model ? mp.string() : "";
      nlohmann::json per = nlohmann::json::array();
      for (const auto& r : runs) per.push_back(ToJson(r));
      j["per_run"] = per;
      std::filesystem::create_directories(sa->out);
      const int pictures = sa->pictures < 0 ? static_cast<int>(runs.size()) : sa->pictures;
      for (int i = 0; i < std::min<int>(pictures, static_cast<int>(runs.size())); ++i) {
        WriteRunPicture(
            runs[static_cast<std::size_t>(i)],
            std::filesystem::path(sa->out) /
                ("run-" + std::to_string(runs[static_cast<std::size_t>(i)].seed) + ".png"));
      }
      WriteFileAtomic(std::filesystem::path(sa->out) / "summary.json", j.dump(2) + "\n");
      if (sa->json) {
        j.erase("per_run");
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << "scenario " << sa->scenario << ": " << sum.runs << " runs, objects found "
                  << sum.objects_found << ", stopped at 20 +- 5 cm " << sum.stops_ok
                  << ", representations " << sum.acquired << ", correct "
                  << (cfg.model ? std::to_string(sum.correct) : std::string("(no model)"))
                  << ", collisions " << sum.collisions << ", mean time " << sum.time_mean_s
                  << " s\n"
                  << "pictures and summary.json in " << sa->out << "/\n";
      }
      return 0;
    };
  });

  struct DatasetArgs {
    std::string scenario = "ru";
    int samples = 60;
    std::uint64_t seed = 1000;
    std::string out;
    int jobs = 2;
    bool unbalanced = false;
  };
  auto da = std::make_shared<DatasetArgs>();
  CLI::App* ds = sh->add_subcommand(
      "dataset", "Collect a dataset by running a scenario in random arenas (ARFF)");
  ds->add_option("--scenario", da->scenario, "ru (8 ultrasonic features), rc or ruc (13 image)")
      ->capture_default_str();
  ds->add_option("--samples", da->samples, "Samples (the paper: 60 ultrasonic, 222 image)")
      ->capture_default_str();
  ds->add_option("--seed", da->seed, "First arena and seed")->capture_default_str();
  ds->add_option("--out", da->out, "ARFF file to write")->required();
  ds->add_option("--jobs", da->jobs, "Runs in parallel")->capture_default_str();
  ds->add_flag("--unbalanced", da->unbalanced, "Keep every sample (default: half of each class)");
  ds->callback([=] {
    *action = [=] {
      const Scenario s = ParseScenario(da->scenario);
      ShapeRunConfig cfg;
      if (s == Scenario::kRc) {
        cfg.cascade = DefaultCascade().string();
        LoadCascade(cfg.cascade);
      }
      Progress progress("shapes dataset " + da->scenario, true);
      const Dataset d =
          CollectShapeDataset(s, da->samples, da->seed, !da->unbalanced, cfg, da->jobs,
                              [&](int kept, int) { progress.Update(kept, da->samples); });
      progress.Finish();
      WriteArff(d, da->out);
      std::cout << "wrote " << d.size() << " samples to " << da->out << "\n";
      return 0;
    };
  });

  struct TablesArgs {
    std::string ultrasonic, image, out = "shapes-tables", mode = "fast",
                                   epochs = "25,50,100,500,10000,200000";
    int runs = 10, jobs = 2;
  };
  auto ta = std::make_shared<TablesArgs>();
  CLI::App* tb = sh->add_subcommand(
      "tables", "Tables 1-6 and Fig. 5 (ROC) from the datasets, with the paper's values beside");
  ta->ultrasonic = (DataDir() / "shapes" / "ultrasonic.arff").string();
  ta->image = (DataDir() / "shapes" / "image.arff").string();
  tb->add_option("--ultrasonic", ta->ultrasonic,
                 "Ultrasonic dataset (shapes dataset --scenario ru)")
      ->capture_default_str();
  tb->add_option("--image", ta->image, "Image dataset (shapes dataset --scenario ruc)")
      ->capture_default_str();
  tb->add_option("--out", ta->out, "Output directory (paper.md, tables.md, ROC pictures)")
      ->capture_default_str();
  tb->add_option("--mode", ta->mode, "fast, or weka (Weka-exact training; about twice as long)")
      ->capture_default_str();
  tb->add_option("--epochs", ta->epochs, "Epoch counts")->capture_default_str();
  tb->add_option("--runs", ta->runs, "Repetitions of the 10-fold cross-validation")
      ->capture_default_str();
  tb->add_option("--jobs", ta->jobs, "Worker threads")->capture_default_str();
  tb->callback([=] {
    *action = [=] {
      if (ta->mode != "fast" && ta->mode != "weka")
        throw InputError("--mode: must be fast or weka, not '" + ta->mode + "'");
      ExperimentConfig c;
      c.datasets = {ta->image, ta->ultrasonic};
      c.epochs.clear();
      std::stringstream ss(ta->epochs);
      for (std::string item; std::getline(ss, item, ',');) {
        try {
          c.epochs.push_back(std::stoi(item));
        } catch (const std::exception&) {
          throw InputError("--epochs: expected comma-separated whole numbers, got '" + ta->epochs +
                           "'");
        }
      }
      c.runs = ta->runs;
      c.jobs = ta->jobs;
      c.fast = ta->mode == "fast";
      for (const auto& p : c.datasets) {
        if (!std::filesystem::exists(p))
          throw InputError(p.string() + ": no such dataset (make it with `shapes dataset`)");
      }
      Progress progress("shapes tables", true);
      RunExperiment(c, ta->out, [&](int d, int t) { progress.Update(d, t); });
      progress.Finish();
      const ExperimentReport rep = WriteExperimentReport(c, {ta->out}, ta->out);
      const std::map<std::string, std::string> dataset_of = {
          {std::filesystem::path(ta->image).stem().string(), "image"},
          {std::filesystem::path(ta->ultrasonic).stem().string(), "ultrasonic"}};
      WriteFileAtomic(std::filesystem::path(ta->out) / "paper.md",
                      PaperComparison(c, rep, dataset_of));
      std::cout << "wrote " << (std::filesystem::path(ta->out) / "paper.md").string()
                << " (ours beside the paper's)\n";
      return 0;
    };
  });
}

}  // namespace sv::cli
