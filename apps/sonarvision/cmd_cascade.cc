// `sonarvision cascade ...`: prepare samples, train a Haar cascade, detect, evaluate. The work
// is in shapes/cascade_files.h and shapes/cascade_eval.h; this file parses and prints.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "sim_session.h"
#include "sonarvision/core/error.h"
#include "sonarvision/shapes/cascade_eval.h"
#include "sonarvision/shapes/cascade_files.h"

namespace sv::cli {
namespace {

namespace fs = std::filesystem;

void AddSamplesCommand(CLI::App* cc, Action* action) {
  struct SamplesArgs {
    std::string out = "cascade-samples", info, backgrounds;
    CascadeSampleConfig cfg;
  };
  auto sa = std::make_shared<SamplesArgs>();
  CLI::App* samples = cc->add_subcommand(
      "samples", "Positives (object crops, grey, equalised, 32x24, mirrored) and negatives");
  samples->add_option("--out", sa->out, "Directory: pos/ and neg/")->capture_default_str();
  samples->add_option("--per-class", sa->cfg.per_class, "Rendered object views per class")
      ->capture_default_str();
  samples->add_option("--negatives", sa->cfg.negatives, "Background frames")->capture_default_str();
  samples->add_option("--seed", sa->cfg.seed, "Seed of the arenas and views")
      ->capture_default_str();
  samples->add_option("--width", sa->cfg.width, "Window width")->capture_default_str();
  samples->add_option("--height", sa->cfg.height, "Window height")->capture_default_str();
  samples->add_option("--info", sa->info,
                      "Instead of rendering: an OpenCV info file of photos and boxes "
                      "('image count x y w h ...')");
  samples->add_option("--backgrounds", sa->backgrounds,
                      "With --info: a directory of background images (the negatives)");
  samples->callback([=] {
    *action = [=] {
      const fs::path out = sa->out;
      SampleCounts n;
      if (!sa->info.empty()) {
        if (sa->backgrounds.empty()) throw InputError("--info needs --backgrounds");
        n = WriteAnnotatedSamples(sa->info, sa->backgrounds, sa->cfg.width, sa->cfg.height, out);
      } else {
        Progress progress("cascade samples", true);
        n = WriteRenderedSamples(sa->cfg, out, [&](int d, int t) { progress.Update(d, t); });
        progress.Finish();
      }
      std::cout << "wrote " << n.positives << " positives to " << (out / "pos").string() << "/ and "
                << n.negatives << " negatives to " << (out / "neg").string() << "/\n";
      return 0;
    };
  });
}

BoostType ParseBoost(const std::string& b) {
  if (b == "GAB") return BoostType::kGentle;
  if (b == "RAB") return BoostType::kReal;
  if (b == "DAB") return BoostType::kDiscrete;
  throw InputError("--boost: must be GAB, RAB or DAB, not '" + b + "'");
}

void PrintStage(const StageReport& r) {
  std::printf(
      "stage %2d: %3d weak, hit rate %.4f, false alarm %.3f, %d pos, %d neg, negatives "
      "accepted %.2e, %.1f s\n",
      r.stage + 1, r.weak_count, r.hit_rate, r.false_alarm, r.positives, r.negatives,
      r.negative_acceptance, r.seconds);
  std::fflush(stdout);
}

struct TrainArgs {
  std::string pos, neg, out = "cascade.xml", boost = "GAB", mode = "BASIC";
  bool resume = false;
  CascadeTrainConfig cfg;
};

int RunCascadeTrain(TrainArgs& ta) {
  ta.cfg.boost = ParseBoost(ta.boost);
  if (ta.mode != "BASIC" && ta.mode != "ALL")
    throw InputError("--mode: must be BASIC or ALL, not '" + ta.mode + "'");
  ta.cfg.extended = ta.mode == "ALL";
  const TrainSummary s = TrainCascadeOnFolders(
      ta.cfg, ta.pos, ta.neg, ta.out, ta.resume,
      [](int pos, int neg, std::size_t features) {
        std::cout << pos << " positives, " << neg << " background images, " << features
                  << " features\n";
      },
      PrintStage);
  std::cout << "wrote " << ta.out << " (" << s.stages << " stages"
            << (s.reached_false_alarm ? ", stopped: the required false-alarm rate is reached" : "")
            << ")\n";
  return 0;
}

void AddCascadeTrainCommand(CLI::App* cc, Action* action) {
  auto ta = std::make_shared<TrainArgs>();
  CLI::App* train = cc->add_subcommand(
      "train", "Train a Haar cascade (Gentle AdaBoost stumps) and write OpenCV's cascade XML");
  train->add_option("--pos", ta->pos, "Directory of positive samples (width x height)")->required();
  train->add_option("--neg", ta->neg, "Directory of background images")->required();
  train->add_option("--width", ta->cfg.width, "Window width")->capture_default_str();
  train->add_option("--height", ta->cfg.height, "Window height")->capture_default_str();
  train->add_option("--stages", ta->cfg.stages, "Stages")->capture_default_str();
  train->add_option("--min-hit-rate", ta->cfg.min_hit_rate, "Per stage")->capture_default_str();
  train->add_option("--max-false-alarm", ta->cfg.max_false_alarm, "Per stage")
      ->capture_default_str();
  train->add_option("--max-weak-count", ta->cfg.max_weak_count, "Stumps per stage at most")
      ->capture_default_str();
  train->add_option("--threads", ta->cfg.threads, "Threads")->capture_default_str();
  train->add_option("--mode", ta->mode, "BASIC (upright features) or ALL (also the 45-degree ones)")
      ->capture_default_str();
  train->add_option("--boost", ta->boost, "GAB (Gentle), RAB (Real) or DAB (Discrete AdaBoost)")
      ->capture_default_str();
  train
      ->add_option("--neg-step", ta->cfg.negative_step,
                   "Negative windows this fraction of the window apart")
      ->capture_default_str();
  train
      ->add_option("--neg-scale-step", ta->cfg.negative_scale_step,
                   "Negative image scales this factor apart")
      ->capture_default_str();
  train->add_option("--seed", ta->cfg.seed, "Order of the background images")
      ->capture_default_str();
  train->add_option("--out", ta->out, "Cascade XML (written after every stage)")
      ->capture_default_str();
  train->add_flag("--resume", ta->resume, "Keep the stages already in --out and go on");
  train->callback([=] { *action = [=] { return RunCascadeTrain(*ta); }; });
}

void AddCascadeDetectCommand(CLI::App* cc, Action* action) {
  struct DetectArgs {
    std::string cascade;
    std::vector<std::string> images;
    std::string annotate;
    int min_neighbors = 3;
    double scale = 1.1;
    bool json = false;
  };
  auto da = std::make_shared<DetectArgs>();
  CLI::App* det = cc->add_subcommand("detect", "Run a cascade with OpenCV's CascadeClassifier");
  det->add_option("--cascade", da->cascade, "Cascade XML")->required();
  det->add_option("images", da->images, "Images")->required();
  det->add_option("--annotate", da->annotate, "Directory for the images with detections drawn");
  det->add_option("--min-neighbors", da->min_neighbors, "groupRectangles' minNeighbors")
      ->capture_default_str();
  det->add_option("--scale", da->scale, "Scale factor between pyramid levels")
      ->capture_default_str();
  det->add_flag("--json", da->json, "Print JSON");
  det->callback([=] {
    *action = [=] {
      cv::CascadeClassifier c = OpenCascade(da->cascade);
      nlohmann::json all = nlohmann::json::array();
      for (const std::string& path : da->images) {
        const auto hits = DetectInImageFile(c, path, da->min_neighbors, da->scale, da->annotate);
        nlohmann::json boxes = nlohmann::json::array();
        for (const cv::Rect& r : hits) boxes.push_back({r.x, r.y, r.width, r.height});
        all.push_back({{"image", path}, {"detections", boxes}});
        if (!da->json) std::cout << path << ": " << hits.size() << " detections\n";
      }
      if (da->json) std::cout << (all.size() == 1 ? all[0] : all).dump(2) << "\n";
      return 0;
    };
  });
}

void AddCascadeEvalCommand(CLI::App* cc, Action* action) {
  struct EvalArgs {
    CascadeEvalConfig cfg;
    std::string out = "cascade-eval";
    bool json = false;
  };
  auto ea = std::make_shared<EvalArgs>();
  CLI::App* ev = cc->add_subcommand(
      "eval", "Detection rate and false positives per image on held-out rendered scenes");
  ev->add_option("--cascade", ea->cfg.cascade, "Cascade XML")->required();
  ev->add_option("--scenes", ea->cfg.scenes, "Held-out views")->capture_default_str();
  ev->add_option("--seed", ea->cfg.seed, "First held-out arena (training used seed * 1000003 + k)")
      ->capture_default_str();
  ev->add_option("--min-neighbors", ea->cfg.operating, "The operating point")
      ->capture_default_str();
  ev->add_option("--out", ea->out, "Output directory (eval.json, curve PNG)")
      ->capture_default_str();
  ev->add_flag("--json", ea->json, "Print JSON");
  ev->callback([=] {
    *action = [=] {
      const CascadeEvaluation e = EvaluateCascade(ea->cfg);
      WriteCascadeEvaluation(e, ea->out);
      const nlohmann::json j = ToJson(e);
      if (ea->json) {
        std::cout << j.dump(2) << "\n";
        return 0;
      }
      nlohmann::json at = j["operating_point"];
      std::cout << "minNeighbors " << ea->cfg.operating << ": detection rate "
                << at["detection_rate"].get<double>() << ", false positives per image "
                << at["false_positives_per_image"].get<double>() << " (curve in "
                << (fs::path(ea->out) / "eval.json").string() << ")\n";
      return 0;
    };
  });
}

}  // namespace

void AddCascadeCommands(CLI::App& app, Action* action) {
  CLI::App* cc = app.add_subcommand(
      "cascade", "Object detector: Haar cascade samples, training (OpenCV's format), detection");
  cc->require_subcommand(1);
  AddSamplesCommand(cc, action);
  AddCascadeTrainCommand(cc, action);
  AddCascadeDetectCommand(cc, action);
  AddCascadeEvalCommand(cc, action);
}

}  // namespace sv::cli
