#include "sim_session.h"

#include "live_options.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/fusion/wander.h"
#include "sonarvision/nav/run_log_world.h"
#include "sonarvision/sim/camera.h"
#include "sonarvision/sim/runner.h"
#include "sonarvision/sim/world_io.h"
#include "sonarvision/viz/image_png.h"
#include "sonarvision/viz/trajectory.h"

namespace sv::cli {

Progress::Progress(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled && ::isatty(STDERR_FILENO)) {}

void Progress::Update(double done, double total) {
  if (!enabled_) return;
  const int pct = total > 0 ? static_cast<int>(100.0 * done / total) : 100;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = done > 0 && total > done ? elapsed * (total - done) / done : 0.0;
  std::fprintf(stderr, "\r%s: %.0f / %.0f (%d%%), %.0f s elapsed, ETA %.0f s   ", label_.c_str(),
               done, total, pct, elapsed, eta);
  std::fflush(stderr);
  printed_ = true;
}

void Progress::Finish() {
  if (printed_) std::fprintf(stderr, "\r\033[K");
  printed_ = false;
}

namespace {

std::unique_ptr<Controller> MakeController(const std::string& name, Rng rng) {
  if (name == "wander") return std::make_unique<WanderController>(WanderConfig{}, rng);
  if (name == "idle") return nullptr;
  throw InputError("--controller: unknown controller '" + name + "' (known: wander, idle)");
}

}  // namespace

void PlaceExtraRobots(Simulator& sim, int n, Rng& rng) {
  const Vec2 size = sim.world().size_m;
  int placed = 0, tries = 0;
  while (placed < n) {
    if (++tries > 1000 * (n + 10)) {
      throw InputError("--robots: could not find free space for " + std::to_string(n) + " robots");
    }
    const Pose2 p{rng.Uniform(0.4, size.x - 0.4), rng.Uniform(0.4, size.y - 0.4),
                  rng.Uniform(-kPi, kPi)};
    if (sim.Collides(sim.Footprint(p), -1)) continue;
    // Only enclosed space: rays in eight directions must all meet something.
    const double reach = size.Norm() + 1.0;
    bool enclosed = true;
    for (int k = 0; k < 8 && enclosed; ++k) {
      enclosed = sim.CastRay(p.position(), UnitFromAngle(k * kPi / 4), reach, -1).has_value();
    }
    if (!enclosed) continue;
    sim.AddRobot({"x" + std::to_string(placed), "p3at", p});
    ++placed;
  }
}

// run.json (the summary, returned) and the trajectory pictures in req.out.
nlohmann::json WriteSimRunOutputs(const SimRunRequest& req, const World& world,
                                  const Simulator& sim, const RunResult& run, const SimConfig& cfg,
                                  int frames_recorded) {
  int collisions = 0;
  double distance = 0, clearance = cfg.clearance_radius_m;
  nlohmann::json robots = nlohmann::json::array();
  for (int i = 0; i < sim.robot_count(); ++i) {
    const auto& r = run.robots[static_cast<std::size_t>(i)];
    collisions += r.collisions;
    distance += r.distance_m;
    clearance = std::min(clearance, r.min_clearance_m);
    const Pose2 p = sim.truth(i).pose;
    robots.push_back({{"name", r.name},
                      {"distance_m", r.distance_m},
                      {"collisions", r.collisions},
                      {"min_clearance_m", r.min_clearance_m},
                      {"final_pose", {p.x_m, p.y_m, Angle::Radians(p.heading_rad).degrees()}}});
  }
  nlohmann::json j;
  j["world"] = req.world;
  j["controller"] = req.controller;
  j["seed"] = req.seed;
  j["robots_count"] = sim.robot_count();
  j["distance_m"] = distance;
  j["collisions"] = collisions;
  j["min_clearance_m"] = clearance;
  j["sim_time_s"] = run.sim_time_s;
  j["steps"] = run.steps;
  j["rays_cast"] = run.rays;
  j["robots"] = robots;
  if (!req.robot_params.empty()) j["robot_params"] = req.robot_params.string();
  // File names relative to run.json's directory, so that outputs do not depend on --out.
  j["outputs"] = {{"png", "trajectory.png"}, {"svg", "trajectory.svg"}, {"json", "run.json"}};
  if (!req.record.empty()) j["frames_recorded"] = frames_recorded;
  j["wall_time_s"] = run.wall_time_s;
  j["wall_realtime_factor"] = run.wall_time_s > 0 ? run.sim_time_s / run.wall_time_s : 0.0;

  TrajectoryPictureOptions pic;
  char title[256];
  std::snprintf(title, sizeof title, "%s  %s  seed %llu  %.0f s  distance %.1f m  collisions %d",
                world.name.c_str(), req.controller.c_str(),
                static_cast<unsigned long long>(req.seed), run.sim_time_s, distance, collisions);
  pic.title = title;
  WriteTrajectoryPictures(sim.world(), run, sim.transducers(), pic, req.out / "trajectory.png",
                          req.out / "trajectory.svg");
  WriteFileAtomic(req.out / "run.json", j.dump(2) + "\n");
  return j;
}

// --log and --foxglove: robot 0's poses (10 Hz), sonar readings, commands and, with --record,
// its frames, to the file and the live view (the log's writer thread feeds the server); null
// without either.
std::unique_ptr<RunLog> OpenRunLog(const SimRunRequest& req, const RunLogScene& scene,
                                   FoxgloveServer* live, RunOptions* opt, Simulator& sim) {
  if (req.log.empty() && !live) return nullptr;
  RunLogOptions lo;
  lo.profile = req.log_profile;
  lo.also = live;
  auto log = std::make_unique<RunLog>(req.log, scene, WorldYamlFor(req.world), lo);
  LogRobotZero(opt, log.get(), sim);
  return log;
}

nlohmann::json RunSimulation(const SimRunRequest& req) {
  if (!(req.duration_s >= 0.0) || !std::isfinite(req.duration_s)) {
    throw InputError("--duration: must be a number of seconds >= 0");
  }
  if (!(req.step_ms > 0.0 && req.step_ms <= 1000.0))
    throw InputError("--step-ms: must be in (0, 1000]");
  if (req.extra_robots < 0 || req.extra_robots > 100000)
    throw InputError("--robots: must be in [0, 100000]");
  World world = LoadWorld(req.world);
  SimConfig cfg;
  cfg.step = FromSeconds(req.step_ms / 1000.0);
  if (!req.robot_params.empty()) {
    cfg.body = LoadRobotBody(req.robot_params);
    if (req.controller == "wander")
      CheckControllerFrontRing(cfg.body.transducers, req.robot_params.string());
  }
  Simulator sim(world, cfg, req.seed);
  Rng place_rng = Rng(req.seed).Fork(1000003);
  PlaceExtraRobots(sim, req.extra_robots, place_rng);
  if (sim.robot_count() == 0)
    throw InputError(req.world + ": the world has no robot (add one or use --robots)");

  std::vector<std::unique_ptr<Controller>> owned;
  std::vector<Controller*> controllers;
  for (int i = 0; i < sim.robot_count(); ++i) {
    owned.push_back(
        MakeController(req.controller, Rng(req.seed).Fork(5000 + static_cast<std::uint64_t>(i))));
    controllers.push_back(owned.back().get());
  }
  std::error_code ec;
  std::filesystem::create_directories(req.out, ec);
  if (ec) throw InputError(req.out.string() + ": cannot create output directory: " + ec.message());

  WallClock wall;
  Progress progress("sim run", req.progress);
  RunOptions opt;
  opt.duration = FromSeconds(req.duration_s);
  opt.realtime = req.realtime;
  opt.wall = &wall;
  opt.progress = [&](double d, double t) { progress.Update(d, t); };
  // --foxglove: the log's messages served live.
  const RunLogScene scene = RunLogSceneFor(sim.world());
  const std::unique_ptr<FoxgloveServer> live =
      StartLiveView({req.foxglove, false}, req.log_profile, scene);
  const std::unique_ptr<RunLog> log = OpenRunLog(req, scene, live.get(), &opt, sim);
  if (req.interrupted) opt.stop = [&](const Simulator&) { return req.interrupted->load(); };
  // --record: robot 0's camera at its frame rate, frames written as PNG files.
  std::unique_ptr<CameraRenderer> camera;
  int frames_recorded = 0;
  if (!req.record.empty()) {
    std::filesystem::create_directories(req.record, ec);
    if (ec) throw InputError(req.record.string() + ": cannot create directory: " + ec.message());
    camera = std::make_unique<CameraRenderer>(sim.world(), CameraConfig{});
    const Duration frame_period = FromSeconds(1.0 / camera->config().rate_hz);
    auto next_frame = std::make_shared<TimePoint>(sim.now());
    opt.on_step = [&, next_frame, frame_period](const Simulator& s) {
      while (s.now() >= *next_frame) {
        std::vector<Pose2> others;
        for (int i = 1; i < s.robot_count(); ++i) others.push_back(s.truth(i).pose);
        ImageBgr img;
        camera->Render(s.truth(0).pose, ToSeconds(s.now()), others, &img);
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06d.png", frames_recorded++);
        WritePng(img, req.record / name);
        if (log) log->Image(ToSeconds(s.now()), img);
        *next_frame += frame_period;
      }
    };
  }
  const RunResult run = RunClosedLoop(sim, controllers, opt);
  progress.Finish();
  if (log) {
    log->Event(run.sim_time_s, "info", "run",
               req.interrupted && req.interrupted->load() ? "interrupted" : "end of the run");
    log->Close();
  }

  return WriteSimRunOutputs(req, world, sim, run, cfg, frames_recorded);
}

}  // namespace sv::cli
