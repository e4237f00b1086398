#include "sim_serve.h"

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "interrupt.h"
#include "sim_session.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/drivers/mjpeg.h"
#include "sonarvision/nav/nav_run.h"
#include "sonarvision/sim/camera.h"
#include "sonarvision/sim/world_io.h"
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

}  // namespace

int RunSimServe(const SimServeRequest& r) {
  if (!(r.duration_s >= 0 && std::isfinite(r.duration_s)))
    throw InputError("--duration: must be >= 0 seconds");
  if (r.camera_port < -1 || r.camera_port > 65535)
    throw InputError("--camera-port: must be in [0, 65535] (or -1 for none)");
  const World world = LoadWorld(r.world);
  SimConfig sc = DefaultNavSimConfig();
  sc.sonar.edge_echoes = r.edge_echoes;
  Simulator sim(world, sc, r.seed);
  if (r.robots < 0 || r.robots > 64) throw InputError("--robots: must be in [0, 64]");
  if (r.robots > 0 && r.robots < sim.robot_count())
    throw InputError("--robots: the world has " + std::to_string(sim.robot_count()) +
                     " robots already (" + std::to_string(r.robots) + " asked for)");
  if (r.robots > sim.robot_count()) {
    Rng place(r.seed + 1000003);
    PlaceExtraRobots(sim, r.robots - sim.robot_count(), place);
  }
  ArcosServerConfig c;
  c.address = r.address;
  c.port = r.port;
  c.subclass = r.subclass;
  c.time_scale = r.time_scale;
  c.pty = r.pty;
  ArcosServer server(sim, c);
  const int n = sim.robot_count();

  // Cameras: each robot's view at 15 Hz of simulated time, as the navigation runs render it.
  const NavRunConfig nav;
  std::vector<std::unique_ptr<MjpegServer>> cams;
  std::unique_ptr<CameraRenderer> renderer;
  if (r.camera_port >= 0) {
    renderer = std::make_unique<CameraRenderer>(sim.world(), nav.camera);
    for (int i = 0; i < n; ++i)
      cams.push_back(
          std::make_unique<MjpegServer>(r.address, r.camera_port == 0 ? 0 : r.camera_port + i));
  }
  for (int i = 0; i < n; ++i) {
    std::cout << "robot " << sim.truth(i).name << " on ";
    if (r.pty) {
      std::cout << "serial " << server.serial_path(i);
    } else {
      std::cout << c.address << ":" << server.port(i);
    }
    if (!cams.empty())
      std::cout << ", camera mjpeg:" << r.address << ":"
                << cams[static_cast<std::size_t>(i)]->port();
    std::cout << "\n";
  }
  std::cout.flush();

  std::vector<DoorWatch> doors;
  for (int i = 0; i < n; ++i) doors.emplace_back(sim.world(), r.world);
  RunResult trace;
  trace.robots.resize(static_cast<std::size_t>(n));
  Rng image_rng(r.seed + 7);
  ImageEffects effects;
  effects.noise_sigma = nav.image_noise_sigma;
  const Duration frame_period = FromSeconds(1.0 / nav.timing.camera_rate_hz);
  TimePoint next_frame = sim.now(), next_trace = sim.now();
  ImageBgr frame;
  server.SetStepHook([&] {
    const TimePoint now = sim.now();
    const double t = ToSeconds(now);
    for (int i = 0; i < n; ++i) doors[static_cast<std::size_t>(i)].Update(sim.truth(i).pose, t);
    if (now >= next_trace) {
      for (int i = 0; i < n; ++i) {
        TraceSample s;
        s.t_s = t;
        s.pose = sim.truth(i).pose;
        trace.robots[static_cast<std::size_t>(i)].trace.push_back(std::move(s));
      }
      next_trace = now + std::chrono::milliseconds(200);
    }
    if (renderer && now >= next_frame) {
      next_frame = now + frame_period;
      for (int i = 0; i < n; ++i) {
        std::vector<Pose2> others;
        for (int k = 0; k < n; ++k)
          if (k != i) others.push_back(sim.truth(k).pose);
        renderer->Render(sim.truth(i).pose, t, others, &frame);
        renderer->ApplyEffects(effects, image_rng, &frame);
        cams[static_cast<std::size_t>(i)]->Publish(Jpeg(frame));
      }
    }
  });

  std::atomic<bool>& interrupted = InterruptFlag();
  std::atomic<bool> stop{false};
  std::thread watcher([&] {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(r.duration_s);
    while (!interrupted && (r.duration_s <= 0 || std::chrono::steady_clock::now() < end))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    stop = true;
  });
  server.Run(stop);
  watcher.join();

  const ArcosServerStats st = server.stats();
  std::cout << "served " << st.sessions << " sessions, " << st.sips_sent << " SIPs, " << st.commands
            << " commands, " << st.bad_packets << " bad packets\n";
  nlohmann::json robots = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    const RobotTruth& t = sim.truth(i);
    const DoorWatch& d = doors[static_cast<std::size_t>(i)];
    RobotRunResult& rr = trace.robots[static_cast<std::size_t>(i)];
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
  if (!r.out.empty()) {
    std::filesystem::create_directories(r.out);
    trace.sim_time_s = ToSeconds(sim.now());
    const nlohmann::json summary = {{"world", r.world},
                                    {"sim_time_s", trace.sim_time_s},
                                    {"sessions", st.sessions},
                                    {"sips_sent", st.sips_sent},
                                    {"commands", st.commands},
                                    {"bad_packets", st.bad_packets},
                                    {"dropped_clients", st.dropped_clients},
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
  return 0;
}

}  // namespace sv::cli
