// `sonarvision cascade ...`: prepare samples, train a Haar cascade, detect, evaluate.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "commands.h"
#include "sim_session.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/shapes/cascade_samples.h"
#include "sonarvision/vision/cascade.h"
#include "sonarvision/vision/landmark_detector.h"
#include "sonarvision/viz/plot.h"

namespace sv::cli {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> PngsIn(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": not a directory");
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) throw InputError(dir.string() + ": no images");
  return out;
}

cv::Mat ReadGray(const fs::path& p) {
  cv::Mat g;
  cv::cvtColor(ReadImageBgr(p.string()), g, cv::COLOR_BGR2GRAY);
  return g;
}

void SavePng(const fs::path& p, const cv::Mat& m) {
  std::vector<unsigned char> buf;
  if (!cv::imencode(".png", m, buf)) throw InputError(p.string() + ": cannot encode");
  WriteFileAtomic(p, std::string(buf.begin(), buf.end()));
}

// A detection matches a ground-truth box when its centre lies inside it and their sizes are
// within a factor of two.
bool Matches(const cv::Rect& det, const cv::Rect& gt) {
  const cv::Point c(det.x + det.width / 2, det.y + det.height / 2);
  const double ratio = std::sqrt(double(det.area()) / std::max(1, gt.area()));
  return gt.contains(c) && ratio > 0.5 && ratio < 2.0;
}

std::vector<cv::Rect> Detect(cv::CascadeClassifier& det, const cv::Mat& bgr, int min_neighbors,
                             double scale) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  cv::equalizeHist(g, g);
  std::vector<cv::Rect> hits;
  det.detectMultiScale(g, hits, scale, min_neighbors);
  return hits;
}

}  // namespace

void AddCascadeCommands(CLI::App& app, Action* action) {
  CLI::App* cc = app.add_subcommand(
      "cascade", "Object detector: Haar cascade samples, training (OpenCV's format), detection");
  cc->require_subcommand(1);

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
      fs::create_directories(out / "pos");
      fs::create_directories(out / "neg");
      int np = 0, nn = 0;
      if (!sa->info.empty()) {
        if (sa->backgrounds.empty()) throw InputError("--info needs --backgrounds");
        for (const auto& [img, boxes] : ReadAnnotations(sa->info)) {
          const cv::Mat bgr = ReadImageBgr(img.string());
          for (const cv::Rect& b : boxes) {
            const cv::Mat p = PrepareSample(bgr, b, sa->cfg.width, sa->cfg.height);
            cv::Mat m;
            cv::flip(p, m, 1);
            char name[32];
            std::snprintf(name, sizeof name, "%05d.png", np++);
            SavePng(out / "pos" / name, p);
            std::snprintf(name, sizeof name, "%05d.png", np++);
            SavePng(out / "pos" / name, m);
          }
        }
        for (const fs::path& p : PngsIn(sa->backgrounds)) {
          cv::Mat e;
          cv::equalizeHist(ReadGray(p), e);
          char name[32];
          std::snprintf(name, sizeof name, "%04d.png", nn++);
          SavePng(out / "neg" / name, e);
        }
      } else {
        Progress progress("cascade samples", true);
        const CascadeSamples s =
            MakeCascadeSamples(sa->cfg, [&](int d, int t) { progress.Update(d, t); });
        progress.Finish();
        for (const cv::Mat& p : s.positives) {
          char name[32];
          std::snprintf(name, sizeof name, "%05d.png", np++);
          SavePng(out / "pos" / name, p);
        }
        for (const cv::Mat& n : s.negatives) {
          char name[32];
          std::snprintf(name, sizeof name, "%04d.png", nn++);
          SavePng(out / "neg" / name, n);
        }
      }
      std::cout << "wrote " << np << " positives to " << (out / "pos").string() << "/ and " << nn
                << " negatives to " << (out / "neg").string() << "/\n";
      return 0;
    };
  });

  struct TrainArgs {
    std::string pos, neg, out = "cascade.xml", boost = "GAB", mode = "BASIC";
    bool resume = false;
    CascadeTrainConfig cfg;
  };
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
  train->callback([=] {
    *action = [=] {
      if (ta->boost == "GAB") {
        ta->cfg.boost = BoostType::kGentle;
      } else if (ta->boost == "RAB") {
        ta->cfg.boost = BoostType::kReal;
      } else if (ta->boost == "DAB") {
        ta->cfg.boost = BoostType::kDiscrete;
      } else {
        throw InputError("--boost: must be GAB, RAB or DAB, not '" + ta->boost + "'");
      }
      if (ta->mode != "BASIC" && ta->mode != "ALL")
        throw InputError("--mode: must be BASIC or ALL, not '" + ta->mode + "'");
      ta->cfg.extended = ta->mode == "ALL";
      std::vector<cv::Mat> pos, neg;
      for (const fs::path& p : PngsIn(ta->pos)) {
        cv::Mat g = ReadGray(p);
        if (g.cols != ta->cfg.width || g.rows != ta->cfg.height) {
          throw InputError(p.string() + ": " + std::to_string(g.cols) + "x" +
                           std::to_string(g.rows) + ", expected " + std::to_string(ta->cfg.width) +
                           "x" + std::to_string(ta->cfg.height));
        }
        pos.push_back(g);
      }
      for (const fs::path& p : PngsIn(ta->neg)) neg.push_back(ReadGray(p));
      if (fs::path(ta->out).has_parent_path())
        fs::create_directories(fs::path(ta->out).parent_path());
      CascadeTrainer t(ta->cfg, pos, neg);
      std::cout << pos.size() << " positives, " << neg.size() << " background images, "
                << t.feature_count() << " features\n";
      const TrainSummary s = t.Train(ta->out, ta->resume, [](const StageReport& r) {
        std::printf(
            "stage %2d: %3d weak, hit rate %.4f, false alarm %.3f, %d pos, %d neg, negatives "
            "accepted %.2e, %.1f s\n",
            r.stage + 1, r.weak_count, r.hit_rate, r.false_alarm, r.positives, r.negatives,
            r.negative_acceptance, r.seconds);
        std::fflush(stdout);
      });
      std::cout << "wrote " << ta->out << " (" << s.stages << " stages"
                << (s.reached_false_alarm ? ", stopped: the required false-alarm rate is reached"
                                          : "")
                << ")\n";
      return 0;
    };
  });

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
      cv::CascadeClassifier c;
      if (!fs::exists(da->cascade) || !c.load(da->cascade))
        throw InputError(da->cascade + ": not a loadable cascade");
      nlohmann::json all = nlohmann::json::array();
      for (const std::string& path : da->images) {
        const cv::Mat img = ReadImageBgr(path);
        const auto hits = Detect(c, img, da->min_neighbors, da->scale);
        nlohmann::json boxes = nlohmann::json::array();
        for (const cv::Rect& r : hits) boxes.push_back({r.x, r.y, r.width, r.height});
        all.push_back({{"image", path}, {"detections", boxes}});
        if (!da->annotate.empty()) {
          fs::create_directories(da->annotate);
          cv::Mat a = img.clone();
          for (const cv::Rect& r : hits) cv::rectangle(a, r, {0, 255, 0}, 2);
          WriteImage(
              (fs::path(da->annotate) / (fs::path(path).stem().string() + "_det.png")).string(), a);
        }
        if (!da->json) std::cout << path << ": " << hits.size() << " detections\n";
      }
      if (da->json) std::cout << (all.size() == 1 ? all[0] : all).dump(2) << "\n";
      return 0;
    };
  });

  struct EvalArgs {
    std::string cascade, out = "cascade-eval";
    int scenes = 100;
    std::uint64_t seed = 5000;
    int operating = 3;
    bool json = false;
  };
  auto ea = std::make_shared<EvalArgs>();
  CLI::App* ev = cc->add_subcommand(
      "eval", "Detection rate and false positives per image on held-out rendered scenes");
  ev->add_option("--cascade", ea->cascade, "Cascade XML")->required();
  ev->add_option("--scenes", ea->scenes, "Held-out views")->capture_default_str();
  ev->add_option("--seed", ea->seed, "First held-out arena (training used seed * 1000003 + k)")
      ->capture_default_str();
  ev->add_option("--min-neighbors", ea->operating, "The operating point")->capture_default_str();
  ev->add_option("--out", ea->out, "Output directory (eval.json, curve PNG)")
      ->capture_default_str();
  ev->add_flag("--json", ea->json, "Print JSON");
  ev->callback([=] {
    *action = [=] {
      cv::CascadeClassifier c;
      if (!fs::exists(ea->cascade) || !c.load(ea->cascade))
        throw InputError(ea->cascade + ": not a loadable cascade");
      const auto views = RenderLabelledViews(ea->scenes, ea->seed, CascadeSampleConfig{});
      nlohmann::json curve = nlohmann::json::array();
      BarChart dr_chart;
      dr_chart.title = "detection rate by minNeighbors (" + std::to_string(ea->scenes) + " views)";
      dr_chart.x_label = "minNeighbors";
      nlohmann::json at;
      for (int mn = 0; mn <= 10; ++mn) {
        int objects = 0, found = 0, fps = 0;
        for (const LabelledView& v : views) {
          const auto hits = Detect(c, v.bgr, mn, 1.1);
          std::vector<bool> used(v.boxes.size(), false);
          for (const cv::Rect& h : hits) {
            bool ok = false;
            for (std::size_t i = 0; i < v.boxes.size(); ++i) {
              if (Matches(h, v.boxes[i])) {
                ok = true;
                used[i] = true;
              }
            }
            fps += ok ? 0 : 1;
          }
          objects += static_cast<int>(v.boxes.size());
          found += static_cast<int>(std::count(used.begin(), used.end(), true));
        }
        const double dr = objects ? double(found) / objects : 0.0;
        const double fpi = double(fps) / std::max<std::size_t>(1, views.size());
        nlohmann::json p = {{"min_neighbors", mn},
                            {"detection_rate", dr},
                            {"false_positives_per_image", fpi},
                            {"objects", objects}};
        curve.push_back(p);
        if (mn == ea->operating) at = p;
        dr_chart.labels.push_back(std::to_string(mn));
        dr_chart.values.push_back(dr);
      }
      nlohmann::json j = {{"cascade", ea->cascade},
                          {"scenes", ea->scenes},
                          {"seed", ea->seed},
                          {"operating_point", at},
                          {"curve", curve}};
      fs::create_directories(ea->out);
      WriteFileAtomic(fs::path(ea->out) / "eval.json", j.dump(2) + "\n");
      WriteBarChartPng(dr_chart, fs::path(ea->out) / "detection_rate.png");
      if (ea->json) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << "minNeighbors " << ea->operating << ": detection rate "
                  << at["detection_rate"].get<double>() << ", false positives per image "
                  << at["false_positives_per_image"].get<double>() << " (curve in "
                  << (fs::path(ea->out) / "eval.json").string() << ")\n";
      }
      return 0;
    };
  });
}

}  // namespace sv::cli
