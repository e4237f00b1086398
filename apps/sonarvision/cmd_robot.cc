// `sonarvision robot run`: a controller on a robot over a real link — a Pioneer over ARCOS on
// a serial port or TCP (a real P3-AT, MobileSim, or `sonarvision sim serve`), with an optional
// camera. The same processors A, B and C as the navigation runs, in their real-time threads.

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "commands.h"
#include "interrupt.h"
#include "profile_options.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/core/rng.h"
#include "sonarvision/drivers/camera_source.h"
#include "sonarvision/drivers/event_log.h"
#include "sonarvision/drivers/pioneer.h"
#include "sonarvision/fusion/realtime.h"
#include "sonarvision/fusion/wander.h"
#include "sonarvision/nav/nav_eval.h"
#include "sonarvision/nav/nav_run.h"
#include "sonarvision/nav/run_log.h"

namespace sv::cli {
namespace {

struct RobotRunRequest {
  std::string connect;
  std::string controller = "fusion";
  std::string camera;
  std::string model;
  double duration_s = 0.0;
  std::filesystem::path out = "robot-run";
  int host_baud = -1;
  std::uint64_t seed = 1;
  bool json = false;
  std::filesystem::path log;
  ProfileOptions profile;  ///< the controller's processors (e.g. vision.floor_scan.floor_bgr)
};

// Camera frames with the odometry read as they are taken (a webcam knows nothing of wheels),
// logged when a log runs.
class FramesWithOdometry final : public FrameSource {
 public:
  FramesWithOdometry(CameraSource* camera, const OdometrySource& odometry, RunLog* log)
      : camera_(camera), odometry_(odometry), log_(log) {}
  std::optional<CameraFrame> TakeFrame() override {
    if (camera_ == nullptr) return std::nullopt;
    auto f = camera_->TakeFrame();
    if (f) {
      f->odometry = odometry_.Odometry();
      if (log_) log_->Image(ToSeconds(f->stamp), f->image);
    }
    return f;
  }

 private:
  CameraSource* camera_;
  const OdometrySource& odometry_;
  RunLog* log_;
};

// The robot as the processors see it, with every reading and command going to the log too.
class LoggedRobot final : public RangeSource, public DriveSink {
 public:
  LoggedRobot(RobotInterface& robot, RunLog* log, const Clock& clock)
      : robot_(robot), log_(log), clock_(clock) {}
  std::vector<RangeReading> TakeRanges() override {
    auto r = robot_.TakeRanges();
    if (log_)
      for (const RangeReading& x : r) log_->Range(ToSeconds(x.stamp), x);
    return r;
  }
  const std::vector<TransducerPose>& Transducers() const override { return robot_.Transducers(); }
  double MaxRange_m() const override { return robot_.MaxRange_m(); }
  void Drive(const DriveCommand& cmd) override {
    robot_.Drive(cmd);
    if (log_) log_->Command(ToSeconds(clock_.Now()), cmd);
  }

 private:
  RobotInterface& robot_;
  RunLog* log_;
  const Clock& clock_;
};

// Driver events to the events file and, when a log runs, to its /events channel.
class TeeEvents final : public EventLog {
 public:
  TeeEvents(EventLog& file, RunLog* log) : file_(file), log_(log) {}
  void Write(const LogEvent& e) override {
    file_.Write(e);
    if (log_) log_->Event(ToSeconds(e.stamp), e.level, "driver", e.message);
  }

 private:
  EventLog& file_;
  RunLog* log_;
};

int RunRobot(const RobotRunRequest& r) {
  if (r.connect.empty())
    throw InputError("--connect: required (tcp:HOST:PORT or serial:/dev/PORT[@BAUD])");
  if (!(r.duration_s >= 0 && std::isfinite(r.duration_s)))
    throw InputError("--duration: must be >= 0 seconds");
  const bool wander = r.controller == "wander";
  const ControllerProfile profile = r.profile.Resolve();
  std::optional<NavController> nav;
  if (!wander) {
    nav = MakeNavController(r.controller, r.model, profile);  // names the bad controller
    NoteInputMismatches(*nav, profile);
  }
  std::filesystem::create_directories(r.out);
  FileEventLog file_log(r.out / "events.log", /*echo_stderr=*/true);
  WallClock clock;
  std::unique_ptr<RunLog> run_log;
  if (!r.log.empty()) {
    RunLogOptions lo;
    lo.pose_frame = "odom";  // a real robot knows its odometry, not the truth
    run_log = std::make_unique<RunLog>(r.log, World{}, "", lo);
  }
  TeeEvents log(file_log, run_log.get());
  std::unique_ptr<CameraSource> camera;
  if (!r.camera.empty()) camera = OpenCameraSource(r.camera, clock);

  std::unique_ptr<ByteStream> link;
  try {
    link = OpenLink(r.connect);
  } catch (const IoError& e) {
    throw InputError(r.connect + ": " + e.what());
  }
  PioneerConfig pc;
  pc.host_baud = r.host_baud;
  PioneerDriver robot(std::move(link), clock, pc, &log);
  std::cerr << "connected to " << robot.identity().name << " (" << robot.identity().subclass
            << ") on " << r.connect << "\n";

  std::atomic<bool>& interrupted = InterruptFlag();
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  std::ostringstream odo_csv;
  odo_csv << "t_s,x_m,y_m,heading_rad,forward_mps,turn_radps\n" << std::fixed;
  double path_m = 0.0;
  Pose2 last_pose;
  bool have_pose = false;
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  auto sample = [&] {
    const OdometryReading o = robot.Odometry();
    if (have_pose) path_m += (o.pose.position() - last_pose.position()).Norm();
    if (run_log) {
      const double t = ToSeconds(clock.Now());
      run_log->Pose(t, o.pose);
      run_log->Odometry(t, o);
    }
    last_pose = o.pose;
    have_pose = robot.has_odometry();
    odo_csv << std::setprecision(3) << elapsed() << "," << std::setprecision(4) << o.pose.x_m << ","
            << o.pose.y_m << "," << o.pose.heading_rad << "," << o.forward_mps << ","
            << o.turn_radps << "\n";
    if (tty) {
      std::fprintf(stderr, "\r  t %6.1f s  x %6.2f  y %6.2f  v %5.2f m/s  sips %llu   ", elapsed(),
                   o.pose.x_m, o.pose.y_m, o.forward_mps,
                   static_cast<unsigned long long>(robot.stats().sips));
    }
  };
  auto running = [&] {
    return !interrupted && robot.fault().empty() && (r.duration_s <= 0 || elapsed() < r.duration_s);
  };

  nlohmann::json controller_stats;
  FramesWithOdometry frames(camera.get(), robot, run_log.get());
  LoggedRobot logged(robot, run_log.get(), clock);
  if (wander) {
    WanderController ctl({}, Rng(r.seed));
    LatestRanges latest(static_cast<int>(robot.Transducers().size()));
    while (running()) {
      for (const RangeReading& x : logged.TakeRanges()) latest.Add(x);
      logged.Drive(ctl.Step({latest.latest(), robot.Odometry(), clock.Now()}));
      sample();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  } else {
    NavRunConfig defaults;
    ApplyProfile(profile, r.controller, &defaults);
    std::unique_ptr<SteeringPolicy> policy = nav->make();
    VisionProcessor a(NavVisionConfig(defaults));
    SonarProcessor b(defaults.sonar);
    FusionProcessor c(defaults.fusion, policy.get());
    RealtimeConfig rc;
    rc.b_period = FromSeconds(defaults.timing.b_period_s);
    rc.c_period = FromSeconds(defaults.timing.c_period_s);
    RealtimeFusion rt(clock, frames, logged, logged, a, b, c, rc);
    rt.Start();
    std::uint64_t seen_step = 0, seen_fix = 0, seen_ranges = 0;
    while (running()) {
      sample();
      if (run_log) {  // the processors' newest outputs, as the main loop sees them (10 Hz)
        if (auto s = rt.LastStep(); s && s->sequence != seen_step) {
          run_log->Fusion(ToSeconds(s->stamp), s->value);
          seen_step = s->sequence;
        }
        if (auto f = rt.LastLandmark(); f && f->sequence != seen_fix) {
          run_log->Landmark(ToSeconds(f->stamp), f->value);
          seen_fix = f->sequence;
        }
        if (auto g = rt.LastRanges(); g && g->sequence != seen_ranges) {
          run_log->Filtered(ToSeconds(g->stamp), g->value);
          seen_ranges = g->sequence;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    rt.Stop();
    const RealtimeStats st = rt.stats();
    controller_stats = {{"a_frames", st.a_frames},
                        {"landmark_detections", a.detections()},
                        {"b_cycles", st.b_cycles},
                        {"c_cycles", st.c_cycles},
                        {"c_deadline_misses", st.c_deadline_misses},
                        {"c_max_cycle_s", st.c_max_cycle_s},
                        {"safety_interventions", st.safety_interventions}};
  }
  if (tty) std::fprintf(stderr, "\n");
  sample();
  const std::string fault = robot.fault();
  robot.Close();
  const PioneerStats ps = robot.stats();
  const OdometryReading o = robot.Odometry();
  const nlohmann::json j = {
      {"connect", r.connect},
      {"controller", r.controller},
      {"robot",
       {{"name", robot.identity().name},
        {"class", robot.identity().cls},
        {"subclass", robot.identity().subclass},
        {"config_packet", robot.robot_config().has_value()}}},
      {"duration_s", elapsed()},
      {"ended", interrupted ? "interrupted" : (!fault.empty() ? "fault" : "duration")},
      {"fault", fault},
      {"odometry", {{"x_m", o.pose.x_m}, {"y_m", o.pose.y_m}, {"heading_rad", o.pose.heading_rad}}},
      {"odometry_path_m", path_m},
      {"link",
       {{"sips", ps.sips},
        {"max_sip_gap_s", ps.max_sip_gap_s},
        {"bad_checksums", ps.bad_checksums},
        {"bad_sips", ps.bad_sips},
        {"skipped_bytes", ps.skipped_bytes},
        {"commands_sent", ps.commands_sent},
        {"sonar_readings", ps.sonar_readings}}},
      {"camera",
       {{"source", r.camera},
        {"dropped", camera ? camera->dropped() : 0},
        {"error", camera ? camera->error() : ""}}},
      {"controller_stats", controller_stats}};
  if (run_log) {
    run_log->Event(ToSeconds(clock.Now()), fault.empty() ? "info" : "error", "run",
                   fault.empty() ? "end of the run" : fault);
    run_log->Close();
  }
  WriteFileAtomic(r.out / "odometry.csv", odo_csv.str());
  WriteFileAtomic(r.out / "run.json", j.dump(2) + "\n");
  if (r.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << std::fixed << std::setprecision(2) << "robot run: " << r.controller << " on "
              << robot.identity().name << " for " << elapsed() << " s, " << path_m
              << " m by odometry, " << ps.sips << " SIPs";
    if (!controller_stats.empty())
      std::cout << ", " << controller_stats["landmark_detections"].get<int>()
                << " landmark detections, safety acted "
                << controller_stats["safety_interventions"].get<int>() << " times";
    std::cout << "\n  files " << (r.out / "run.json").string() << ", odometry.csv, events.log\n";
  }
  if (!fault.empty()) {
    std::cerr << "sonarvision: error: " << r.connect << ": " << fault << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void AddRobotCommands(CLI::App& app, Action* action) {
  CLI::App* robot = app.add_subcommand("robot", "Run controllers on robots over real links");
  robot->require_subcommand(1);
  auto req = std::make_shared<RobotRunRequest>();
  CLI::App* run = robot->add_subcommand(
      "run",
      "Run a controller on a Pioneer over ARCOS (serial or TCP: a P3-AT, MobileSim or `sim "
      "serve`)");
  run->add_option("--connect", req->connect, "tcp:HOST:PORT or serial:/dev/PORT[@BAUD]")
      ->required();
  run->add_option("--controller", req->controller,
                  "fusion (the 37-15-1 MLP), sonar-only, vision-only, teacher or wander")
      ->capture_default_str();
  run->add_option("--camera", req->camera,
                  "Camera: v4l2:/dev/video0, mjpeg:HOST:PORT, file:VIDEO, dir:FOLDER (none: the "
                  "landmark is never seen)");
  run->add_option("--model", req->model, "Model file (default: data/models/nav-VARIANT.json)");
  run->add_option("--duration", req->duration_s, "Wall seconds to run (0: until interrupted)")
      ->capture_default_str();
  run->add_option("--out", req->out, "Output directory (run.json, odometry.csv, events.log)")
      ->capture_default_str();
  run->add_option("--host-baud", req->host_baud,
                  "Serial: switch with HOSTBAUD after connecting (0..4 = 9600..115200; -1 no)")
      ->capture_default_str();
  run->add_option("--seed", req->seed, "Seed of the wander controller")->capture_default_str();
  run->add_option(
      "--log", req->log,
      "Record the run as an MCAP log: odometry, sonar, camera, A/B/C, commands, events");
  AddProfileOptions(run, &req->profile);
  run->add_flag("--json", req->json, "Print the run summary as JSON");
  run->callback([=] { *action = [=] { return RunRobot(*req); }; });
}

}  // namespace sv::cli
