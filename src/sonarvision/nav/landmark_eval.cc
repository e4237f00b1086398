#include "sonarvision/nav/landmark_eval.h"

#include <algorithm>
#include <cmath>

#include "sonarvision/core/error.h"
#include "sonarvision/core/parallel.h"
#include "sonarvision/nav/nav_worlds.h"
#include "sonarvision/sim/webcam.h"
#include "sonarvision/sim/world_io.h"

namespace sv {

void LandmarkEvalConfig::Validate() const {
  if (runs < 1 || runs > 100000) throw InputError("--runs: must be in [1, 100000]");
  if (!(speed_mps > 0.0 && speed_mps <= 5.0)) throw InputError("speed: must be in (0, 5] m/s");
  if (!(noise_sigma >= 0.0)) throw InputError("noise: must be >= 0");
  if (!(match_px > 0.0)) throw InputError("match_px: must be > 0");
  if (jobs < 1 || jobs > 256) throw InputError("--jobs: must be in [1, 256]");
  if (camera != "clean" && camera != "webcam")
    throw InputError("--camera: must be webcam or clean, not '" + camera + "'");
}

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Paints distractors on the two longest walls and the floor: a blue rectangle (a square
/// poster), a blue circle too big to be the landmark's, and a blue mat.
void AddDistractors(World* w, Rng& rng) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < w->walls.size(); ++i) {
    if (w->walls[i].box < 0) idx.push_back(i);
  }
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return w->walls[a].segment.Length() > w->walls[b].segment.Length();
  });
  const Vec2 start = w->robots.empty() ? Vec2{0, 0} : w->robots[0].start.position();
  for (std::size_t k = 0; k < std::min<std::size_t>(2, idx.size()); ++k) {
    const Wall& wall = w->walls[idx[k]];
    const Vec2 e = wall.segment.b - wall.segment.a;
    const double len = e.Norm();
    Vec2 n{-e.y / len, e.x / len};
    if (Dot(start - wall.segment.a, n) < 0) n = -n;  // the face toward the robot
    WallDecal d;
    d.center = wall.segment.a + e * rng.Uniform(0.3, 0.7);
    d.facing = n;
    d.height_m = 1.0;
    if (k == 0) {
      d.shape = WallDecal::Shape::kRectangle;
      d.width_m = d.tall_m = 0.25;
    } else {
      d.shape = WallDecal::Shape::kCircle;
      d.radius_m = 0.3;
    }
    w->decals.push_back(d);
  }
  FloorPatch f;
  f.pose = {start.x + rng.Uniform(3.0, 6.0), start.y, 0.0};
  f.length_m = 1.0;
  f.width_m = 0.6;
  w->floor_patches.push_back(f);
}

constexpr int kBands = 11;  // 0-1 m, ..., 9-10 m, 10+ m

/// World `w` of spec `spec`, checked: it must have a landmark and a robot.
World CheckedWorld(const std::string& spec, World w) {
  if (w.landmarks.empty()) throw InputError(spec + ": the world has no landmark to evaluate");
  if (w.robots.empty()) throw InputError(spec + ": the world has no robot start pose");
  return w;
}

/// The world of the next run: cfg.world, or (for "random") the next random world with a
/// landmark; `spec` names it.
World NextWorld(const LandmarkEvalConfig& cfg, std::uint64_t* next_world_seed, std::string* spec) {
  *spec = cfg.world;
  if (cfg.world == "random") {
    for (;;) {
      *spec = "random:" + std::to_string((*next_world_seed)++);
      World w = LoadNavWorld(*spec);
      if (!w.landmarks.empty()) return CheckedWorld(*spec, std::move(w));
    }
  }
  return CheckedWorld(*spec, LoadNavWorld(*spec));
}

/// One frame's detection against the truth: the landmark's circles lc and rc both in view and
/// unoccluded, the pair detected within match_px of their projections, and the camera's
/// distance to the landmark.
struct FrameScore {
  bool visible = false, correct = false;
  double dist = 0.0;
};

FrameScore ScoreFrame(const LandmarkEvalConfig& cfg, const CameraRenderer& cam, const Pose2& pose,
                      double t, const Landmark& lm, Vec3 lc, Vec3 rc, const LandmarkDetection& d,
                      std::vector<double>* errors) {
  const CameraConfig& cc = cam.config();
  const auto pl = cam.Project(pose, lc), pr = cam.Project(pose, rc);
  auto in_view = [&](const std::optional<Vec2>& p) {
    return p && p->x >= 0 && p->y >= 0 && p->x < cc.width && p->y < cc.height;
  };
  FrameScore s;
  s.visible =
      in_view(pl) && in_view(pr) && cam.Visible(pose, t, {}, lc) && cam.Visible(pose, t, {}, rc);
  s.dist = (lm.center - cam.CameraPose(pose).position()).Norm();
  if (d.found == LandmarkFound::kPair && s.visible) {
    const double e0 = (d.circles[0].center_px - *pl).Norm();
    const double e1 = (d.circles[1].center_px - *pr).Norm();
    s.correct = e0 <= cfg.match_px && e1 <= cfg.match_px;
    if (s.correct) {
      errors->push_back(e0);
      errors->push_back(e1);
    }
  }
  return s;
}

/// One run: the robot drives from (near) its start toward the world's first landmark until
/// stop_distance_m, its camera detecting at the camera rate. Returns the camera's distance at
/// the first correct detection (-1 if none).
double DriveRun(const LandmarkEvalConfig& cfg, const LandmarkDetector& detector, const World& w,
                Rng& rng, LandmarkRunResult* res) {
  std::vector<double>* errors = &res->centre_errors_px;
  const CameraConfig cc;
  CameraRenderer cam(w, cc);
  const Landmark& lm = w.landmarks[0];
  const Vec3 lc{lm.LeftCircle().x, lm.LeftCircle().y, lm.height_m};
  const Vec3 rc{lm.RightCircle().x, lm.RightCircle().y, lm.height_m};
  ImageEffects fx;
  fx.noise_sigma = cfg.noise_sigma;
  fx.illumination = rng.Uniform(0.7, 1.2);
  // The webcam's draws come from a stream of their own: the clean camera's are unchanged.
  const bool webcam = cfg.camera == "webcam";
  Rng webcam_rng = rng.Fork(0x77ebca);
  WebcamConfig wc;
  wc.enabled = webcam;
  if (webcam) {
    fx.noise_sigma = 0.0;  // the webcam's sensor noise instead
    SceneLight light;
    light.enabled = true;
    light.azimuth = Angle::Radians(webcam_rng.Uniform(-kPi, kPi));
    light.elevation = Angle::Degrees(webcam_rng.Uniform(35.0, 65.0));
    cam.SetLight(light);
  }
  Pose2 pose = w.robots[0].start;
  pose.y_m += rng.Uniform(-0.25, 0.25);
  const double wobble = Angle::Degrees(rng.Uniform(0.0, 4.0)).radians();
  const double dt = 1.0 / cc.rate_hz;
  double first = -1.0;
  ImageBgr img;
  for (int frame = 0; frame < 100000; ++frame) {
    const Vec2 to = lm.center - pose.position();
    const double dist_robot = to.Norm();
    if (dist_robot < cfg.stop_distance_m) break;
    pose.heading_rad = std::atan2(to.y, to.x) + wobble * std::sin(0.7 * frame * dt);
    cam.Render(pose, frame * dt, {}, &img);
    cam.ApplyEffects(fx, rng, &img);
    ApplyWebcam(wc, cc, {0.7 * wobble * std::cos(0.7 * frame * dt)}, webcam_rng, &img);
    const cv::Mat m(img.height, img.width, CV_8UC3, img.data.data());
    const LandmarkDetection d = detector.Detect(m);
    const FrameScore s = ScoreFrame(cfg, cam, pose, frame * dt, lm, lc, rc, d, errors);
    ++res->frames;
    if (d.found == LandmarkFound::kPair && !s.correct) ++res->false_positive_frames;
    if (s.visible) {
      const std::size_t b = std::min<std::size_t>(kBands - 1, static_cast<std::size_t>(s.dist));
      ++res->visible_frames[b];
      res->detected_frames[b] += s.correct;
    }
    if (s.correct && first < 0) first = s.dist;
    // Drive on.
    pose = {pose.x_m + cfg.speed_mps * dt * std::cos(pose.heading_rad),
            pose.y_m + cfg.speed_mps * dt * std::sin(pose.heading_rad), pose.heading_rad};
  }
  return first;
}

/// The medians and means over every run.
void Summarise(const std::vector<double>& errors, LandmarkEvalResult* res) {
  std::vector<double> firsts;
  for (double f : res->first_detection_per_run_m) {
    if (f >= 0) firsts.push_back(f);
  }
  res->first_detection_m = Median(firsts);
  res->false_positive_rate = res->frames ? double(res->false_positive_frames) / res->frames : 0.0;
  if (!errors.empty()) {
    double s = 0;
    for (double e : errors) s += e;
    res->centre_error_mean_px = s / errors.size();
    res->centre_error_median_px = Median(errors);
  }
}

/// Run `run` in world `w` named `spec`.
LandmarkRunResult DriveWorld(const LandmarkEvalConfig& cfg, const LandmarkDetector& detector,
                             int run, World w, const std::string& spec) {
  Rng rng = Rng(cfg.seed).Fork(static_cast<std::uint64_t>(run) + 1);
  LandmarkRunResult r;
  r.world = spec;
  r.visible_frames.assign(kBands, 0);
  r.detected_frames.assign(kBands, 0);
  if (cfg.distractors) AddDistractors(&w, rng);
  r.first_detection_m = DriveRun(cfg, detector, w, rng, &r);
  return r;
}

}  // namespace

std::vector<std::string> LandmarkEvalWorlds(const LandmarkEvalConfig& cfg) {
  cfg.Validate();
  std::vector<std::string> specs;
  std::uint64_t next_world_seed = cfg.seed * 1000;
  for (int run = 0; run < cfg.runs; ++run) {
    std::string spec;
    NextWorld(cfg, &next_world_seed, &spec);
    specs.push_back(spec);
  }
  return specs;
}

LandmarkRunResult RunLandmarkEvalRun(const LandmarkEvalConfig& cfg,
                                     const LandmarkDetector& detector, int run,
                                     const std::string& world) {
  return DriveWorld(cfg, detector, run, CheckedWorld(world, LoadNavWorld(world)), world);
}

LandmarkEvalResult AssembleLandmarkEval(const std::vector<LandmarkRunResult>& runs) {
  LandmarkEvalResult res;
  for (int b = 0; b < kBands; ++b)
    res.bands.push_back({double(b), b < kBands - 1 ? b + 1.0 : 1e9, 0, 0});
  std::vector<double> errors;
  for (const LandmarkRunResult& r : runs) {
    res.worlds.push_back(r.world);
    res.frames += r.frames;
    res.false_positive_frames += r.false_positive_frames;
    for (int b = 0; b < kBands; ++b) {
      res.bands[b].visible_frames += r.visible_frames.at(b);
      res.bands[b].detected_frames += r.detected_frames.at(b);
    }
    res.first_detection_per_run_m.push_back(r.first_detection_m);
    errors.insert(errors.end(), r.centre_errors_px.begin(), r.centre_errors_px.end());
  }
  Summarise(errors, &res);
  return res;
}

LandmarkEvalResult EvaluateLandmarkDetector(const LandmarkEvalConfig& cfg,
                                            const LandmarkDetector& detector,
                                            const std::function<void(int, int)>& progress) {
  const std::vector<std::string> worlds = LandmarkEvalWorlds(cfg);
  std::vector<LandmarkRunResult> runs(worlds.size());
  ParallelFor(
      cfg.runs, cfg.jobs,
      [&](int run) { runs[run] = RunLandmarkEvalRun(cfg, detector, run, worlds[run]); }, progress);
  return AssembleLandmarkEval(runs);
}

nlohmann::json LandmarkRunJson(const LandmarkRunResult& r) {
  return {{"world", r.world},
          {"frames", r.frames},
          {"false_positive_frames", r.false_positive_frames},
          {"visible_frames", r.visible_frames},
          {"detected_frames", r.detected_frames},
          {"first_detection_m", r.first_detection_m},
          {"centre_errors_px", r.centre_errors_px}};
}

LandmarkRunResult LandmarkRunFromJson(const nlohmann::json& j, const std::string& source) {
  LandmarkRunResult r;
  try {
    r.world = j.at("world").get<std::string>();
    r.frames = j.at("frames").get<int>();
    r.false_positive_frames = j.at("false_positive_frames").get<int>();
    r.visible_frames = j.at("visible_frames").get<std::vector<int>>();
    r.detected_frames = j.at("detected_frames").get<std::vector<int>>();
    r.first_detection_m = j.at("first_detection_m").get<double>();
    r.centre_errors_px = j.at("centre_errors_px").get<std::vector<double>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": malformed landmark run (" + e.what() + ")");
  }
  if (r.visible_frames.size() != kBands || r.detected_frames.size() != kBands)
    throw InputError(source + ": malformed landmark run (" + std::to_string(kBands) +
                     " distance bands expected)");
  return r;
}

}  // namespace sv
