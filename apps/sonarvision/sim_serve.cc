#include "sim_serve.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "interrupt.h"
#include "sim_serve_live.h"
#include "sim_session.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/drivers/mjpeg.h"
#include "sonarvision/nav/nav_run.h"
#include "sonarvision/sim/camera.h"
#include "sonarvision/sim_server/arcos_server.h"
#include "sonarvision/viz/trajectory.h"

namespace sv::cli {
namespace {

std::vector<std::uint8_t> Jpeg(const ImageBgr& img) {
  const cv::Mat m(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.data.data()));
  std::vector<std::uint8_t> out;
  cv::imencode(".jpg", m, out, {cv::IMWRITE_JPEG_QUALITY, 92});
  return out;
}

void CheckRequest(const SimServeRequest& r) {
  if (!(r.duration_s >= 0 && std::isfinite(r.duration_s)))
    throw InputError("--duration: must be >= 0 seconds");
  if (r.camera_port < -1 || r.camera_port > 65535)
    throw InputError("--camera-port: must be in [0, 65535] (or -1 for none)");
  if (r.robots < 0 || r.robots > 64) throw InputError("--robots: must be in [0, 64]");
}

// Adds robots until the world holds as many as asked for (the world's own are never removed).
void PlaceRequestedRobots(const SimServeRequest& r, Simulator& sim) {
  if (r.robots > 0 && r.robots < sim.robot_count())
    throw InputError("--robots: the world has " + std::to_string(sim.robot_count()) +
                     " robots already (" + std::to_string(r.robots) + " asked for)");
  if (r.robots > sim.robot_count()) {
    Rng place(r.seed + 1000003);
    PlaceExtraRobots(sim, r.robots - sim.robot_count(), place);
  }
}

ArcosServerConfig ServerConfigFor(const SimServeRequest& r) {
  ArcosServerConfig c;
  c.address = r.address;
  c.port = r.port;
  c.subclass = r.subclass;
  if (!r.robot_params.empty()) c.robot_params = LoadRobotParams(r.robot_params);
  c.time_scale = r.time_scale;
  c.pty = r.pty;
  return c;
}

// Everything the served run keeps beside the protocol: the door watches, a 5 Hz trace of the
// true poses for the picture, and each robot's camera view at the navigation camera's rate.
class ServeRecorder {
 public:
  ServeRecorder(const SimServeRequest& r, const Simulator& sim)
      : sim_(sim), n_(sim.robot_count()), image_rng_(r.seed + 7) {
    effects_.noise_sigma = nav_.image_noise_sigma;
    frame_period_ = FromSeconds(1.0 / nav_.timing.camera_rate_hz);
    next_frame_ = next_trace_ = sim.now();
    for (int i = 0; i < n_; ++i) doors_.emplace_back(sim.world(), r.world);
    trace_.robots.resize(static_cast<std::size_t>(n_));
    if (r.camera_port < 0) return;
    renderer_ = std::make_unique<CameraRenderer>(sim.world(), nav_.camera);
    for (int i = 0; i < n_; ++i)
      cams_.push_back(
          std::make_unique<MjpegServer>(r.address, r.camera_port == 0 ? 0 : r.camera_port + i));
  }

  void PrintEndpoints(const SimServeRequest& r, const ArcosServer& server) const {
    for (int i = 0; i < n_; ++i) {
      std::cout << "robot " << sim_.truth(i).name << " on ";
      if (r.pty) {
        std::cout << "serial " << server.serial_path(i);
      } else {
        std::cout << r.address << ":" << server.port(i);
      }
      if (!cams_.empty())
        std::cout << ", camera mjpeg:" << r.address << ":"
                  << cams_[static_cast<std::size_t>(i)]->port();
      std::cout << "\n";
    }
    std::cout.flush();
  }

  void OnStep() {  // after every simulator step
    const TimePoint now = sim_.now();
    const double t = ToSeconds(now);
    for (int i = 0; i < n_; ++i) door(i).Update(sim_.truth(i).pose, t);
    if (now >= next_trace_) {
      for (int i = 0; i < n_; ++i) {
        TraceSample s;
        s.t_s = t;
        s.pose = sim_.truth(i).pose;
        robot_trace(i).trace.push_back(std::move(s));
      }
      next_trace_ = now + std::chrono::milliseconds(200);
    }
    if (renderer_ && now >= next_frame_) {
      next_frame_ = now + frame_period_;
      PublishFrames(t);
    }
  }

  const DoorWatch& watch(int i) const { return doors_[static_cast<std::size_t>(i)]; }
  RobotRunResult& robot_trace(int i) { return trace_.robots[static_cast<std::size_t>(i)]; }
  RunResult& trace() { return trace_; }
  std::function<void(int robot, double t_s, const ImageBgr&)> on_frame;  ///< each one rendered

 private:
  DoorWatch& door(int i) { return doors_[static_cast<std::size_t>(i)]; }

  void PublishFrames(double t) {
    for (int i = 0; i < n_; ++i) {
      std::vector<Pose2> others;
      for (int k = 0; k < n_; ++k)
        if (k != i) others.push_back(sim_.truth(k).pose);
      renderer_->Render(sim_.truth(i).pose, t, others, &frame_);
      renderer_->ApplyEffects(effects_, image_rng_, &frame_);
      cams_[static_cast<std::size_t>(i)]->Publish(Jpeg(frame_));
      if (on_frame) on_frame(i, t, frame_);
    }
  }

  const Simulator& sim_;
  const int n_;
  const NavRunConfig nav_;
  std::vector<DoorWatch> doors_;
  RunResult trace_;
  Rng image_rng_;
  ImageEffects effects_;
  Duration frame_period_{};
  TimePoint next_frame_{}, next_trace_{};
  ImageBgr frame_;
  std::unique_ptr<CameraRenderer> renderer_;
  std::vector<std::unique_ptr<MjpegServer>> cams_;
};

// Serves until --duration has passed on the wall clock (0: forever) or the user interrupts.
void ServeUntilStopped(const SimServeRequest& r, ArcosServer& server) {
  std::atomic<bool>& interrupted = InterruptFlag();
  std::atomic<bool> stop{false};
  std::thread watcher([&] {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(r.duration_s);
    while (!stop && !interrupted && (r.duration_s <= 0 || std::chrono::steady_clock::now() < end))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    stop = true;
  });
  server.Run(stop);
  stop = true;  // Run() also returns on a client's SIM_EXIT
  watcher.join();
}

// Prints one line per robot, fills the trace's per-robot results and returns their JSON.
nlohmann::json ReportRobots(const Simulator& sim, ServeRecorder& rec) {
  nlohmann::json robots = nlohmann::json::array();
  for (int i = 0; i < sim.robot_count(); ++i) {
    const RobotTruth& t = sim.truth(i);
    const DoorWatch& d = rec.watch(i);
    RobotRunResult& rr = rec.robot_trace(i);
    rr.name = t.name;
    rr.distance_m = t.distance_m;
    rr.collisions = t.collisions;
    rr.min_clearance_m = t.min_clearance_m;
    robots.push_back({{"name", t.name},
                      {"collisions", t.collisions},
                      {"distance_m", t.distance_m},
                      {"min_clearance_m", t.min_clearance_m},
                      {"has_door", d.present()},
                      {"door_reached", d.reached()},
                      {"door_passed", d.passed()},
                      {"door_time_s", d.pass_time_s()},
                      {"final_pose", {t.pose.x_m, t.pose.y_m, t.pose.heading_rad}}});
    std::cout << "robot " << t.name << ": " << t.distance_m << " m driven, " << t.collisions
              << " collisions"
              << (d.present()
                      ? (d.passed() ? ", door passed at " + std::to_string(d.pass_time_s()) + " s"
                                    : ", door not passed")
                      : "")
              << "\n";
  }
  return robots;
}

void WriteServeOutputs(const SimServeRequest& r, const Simulator& sim, const ArcosServerStats& st,
                       const nlohmann::json& robots, RunResult& trace) {
  std::filesystem::create_directories(r.out);
  trace.sim_time_s = ToSeconds(sim.now());
  const nlohmann::json summary = {{"world", r.world},
                                  {"sim_time_s", trace.sim_time_s},
                                  {"sessions", st.sessions},
                                  {"sips_sent", st.sips_sent},
                                  {"commands", st.commands},
                                  {"bad_packets", st.bad_packets},
                                  {"dropped_clients", st.dropped_clients},
                                  {"overflowed_clients", st.overflowed_clients},
                                  {"robots", robots}};
  TrajectoryPictureOptions po;
  po.cones_every_s = 0;
  po.title = "sim serve " + r.world + ": true paths of the served robots";
  WriteTrajectoryPictures(sim.world(), trace, sim.transducers(), po, r.out / "trajectory.png",
                          r.out / "trajectory.svg");
  // The summary last: its presence says every file of the run is there.
  WriteFileAtomic(r.out / "summary.json", summary.dump(2) + "\n");
  std::cout << "summary " << (r.out / "summary.json").string() << "\n";
}

}  // namespace

int RunSimServe(const SimServeRequest& r) {
  CheckRequest(r);
  const World world = LoadWorld(r.world);
  SimConfig sc = DefaultNavSimConfig();
  sc.sonar.edge_echoes = r.edge_echoes;
  const ArcosServerConfig server_config = ServerConfigFor(r);
  if (const auto& p = server_config.robot_params)
    sc.body = RobotBodyFromParams(*p, r.robot_params.string());
  Simulator sim(world, sc, r.seed);
  PlaceRequestedRobots(r, sim);
  // First: a bad --foxglove fails before serving.
  ServeLiveView live({r.foxglove, r.foxglove_teleop}, r.world, sim);
  ArcosServer server(sim, server_config);
  ServeRecorder rec(r, sim);
  rec.PrintEndpoints(r, server);
  rec.on_frame = [&](int i, double t, const ImageBgr& f) { live.OnFrame(i, t, f); };
  live.Attach(server, sim, [&] { rec.OnStep(); });
  server.SetMessageHook([&](int robot, const std::string& text) {
    std::cout << "robot " << sim.truth(robot).name << ": " << text << std::endl;
  });
  ServeUntilStopped(r, server);
  live.Close(ToSeconds(sim.now()));
  const ArcosServerStats st = server.stats();
  std::cout << "served " << st.sessions << " sessions, " << st.sips_sent << " SIPs, " << st.commands
            << " commands, " << st.bad_packets << " bad packets\n";
  const nlohmann::json robots = ReportRobots(sim, rec);
  if (!r.out.empty()) WriteServeOutputs(r, sim, st, robots, rec.trace());
  return std::max(server.exit_code(), 0);  // a client's SIM_EXIT code
}

}  // namespace sv::cli
