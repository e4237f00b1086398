#include <atomic>
#include <cmath>
#include <iostream>
#include <thread>

#include "commands.h"
#include "interrupt.h"
#include "live_options.h"
#include "log_options.h"
#include "sim_serve.h"
#include "sim_session.h"
#include "sonarvision/core/error.h"
#include "sonarvision/shapes/scenario_set.h"
#include "sonarvision/sim/camera.h"
#include "sonarvision/sim/webcam.h"
#include "sonarvision/sim/world_io.h"
#include "sonarvision/viz/image_png.h"

namespace sv::cli {
namespace {
Pose2 ParsePose(const std::string& text, const std::string& flag) {
  double v[3];
  std::size_t pos = 0;
  std::string rest = text;
  for (int i = 0; i < 3; ++i) {
    try {
      v[i] = std::stod(rest, &pos);
    } catch (const std::exception&) {
      throw InputError(flag + ": expected x,y,heading_deg, got '" + text + "'");
    }
    if (!std::isfinite(v[i])) throw InputError(flag + ": values must be finite");
    rest = rest.substr(pos);
    if (i < 2) {
      if (rest.empty() || rest[0] != ',') {
        throw InputError(flag + ": expected x,y,heading_deg, got '" + text + "'");
      }
      rest = rest.substr(1);
    }
  }
  if (!rest.empty()) throw InputError(flag + ": expected x,y,heading_deg, got '" + text + "'");
  return {v[0], v[1], Angle::Degrees(v[2]).radians()};
}
}  // namespace

namespace {

void AddSimRunCommand(CLI::App* sim, Action* action) {
  auto req = std::make_shared<SimRunRequest>();
  auto json = std::make_shared<bool>(false);
  CLI::App* run =
      sim->add_subcommand("run", "Run a controller in a world (virtual time by default)");
  run->add_option(
         "--world", req->world,
         "World: builtin:NAME (corridor, corridor-plain, office), random:SEED, a YAML file or an "
         "ARIA .map")
      ->capture_default_str();
  run->add_option("--controller", req->controller, "Controller: wander or idle")
      ->capture_default_str();
  run->add_option("--duration", req->duration_s, "Simulated seconds")->capture_default_str();
  run->add_option("--seed", req->seed, "Seed for every random choice")->capture_default_str();
  run->add_option("--out", req->out, "Output directory (trajectory.png/.svg, run.json)")
      ->capture_default_str();
  run->add_option("--robots", req->extra_robots, "Extra robots placed at random free poses")
      ->capture_default_str();
  run->add_option("--step-ms", req->step_ms, "Physics step in milliseconds")->capture_default_str();
  run->add_option("--robot-params", req->robot_params,
                  "ARIA robot parameter file (.p): every robot's body and sonar ring (default: "
                  "a Pioneer 3-AT's body and front ring)");
  run->add_flag("--realtime", req->realtime, "Pace virtual time against the wall clock");
  run->add_option("--record", req->record,
                  "Save robot 0's camera frames (15 Hz PNG) in this directory");
  run->add_option("--log", req->log,
                  "Record robot 0's run as an MCAP log (poses, sonar, commands; frames with "
                  "--record); Ctrl-C finishes it");
  AddLogProfileOption(run, &req->log_profile);
  auto live = std::make_shared<LiveViewRequest>();
  AddFoxgloveOptions(run, live.get());
  run->add_flag("--json", *json, "Print the run summary as JSON on stdout");
  run->callback([=] {
    *action = [=] {
      SimRunRequest r = *req;
      r.foxglove = live->foxglove;
      r.interrupted = &InterruptFlag();
      const auto j = RunSimulation(r);
      if (*json) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << "world " << j["world"].get<std::string>() << ", "
                  << j["sim_time_s"].get<double>() << " s simulated in "
                  << j["wall_time_s"].get<double>() << " s\n"
                  << "distance " << j["distance_m"].get<double>() << " m, collisions "
                  << j["collisions"].get<int>() << ", min clearance "
                  << j["min_clearance_m"].get<double>() << " m\n"
                  << "wrote " << (r.out / "trajectory.png").string() << ", "
                  << (r.out / "trajectory.svg").string() << ", " << (r.out / "run.json").string()
                  << "\n";
      }
      return 0;
    };
  });
}

void AddRenderCommand(CLI::App* sim, Action* action) {
  struct RenderArgs {
    std::string world = "builtin:corridor";
    std::string pose = "1,1,0";
    std::string out = "frame.png";
    double time_s = 0.0, pitch_deg = 0.0, illumination = 1.0, noise = 0.0, turn_radps = 0.0;
    int blur = 0;
    std::uint64_t seed = 1;
    std::string camera = "clean";
  };
  auto ra = std::make_shared<RenderArgs>();
  CLI::App* render = sim->add_subcommand("render", "Render one camera frame (320x240 PNG)");
  render->add_option("--world", ra->world, "World spec")->capture_default_str();
  render->add_option("--pose", ra->pose, "Robot pose x,y,heading_deg")->capture_default_str();
  render->add_option("--out", ra->out, "PNG file to write")->capture_default_str();
  render->add_option("--time", ra->time_s, "Simulated time (boxes appear on time)")
      ->capture_default_str();
  render->add_option("--pitch-deg", ra->pitch_deg, "Camera pitch, degrees up")
      ->capture_default_str();
  render->add_option("--illumination", ra->illumination, "Global illumination gain")
      ->capture_default_str();
  render->add_option("--noise", ra->noise, "Sensor noise sigma (grey levels)")
      ->capture_default_str();
  render->add_option("--blur", ra->blur, "Horizontal motion blur (pixels)")->capture_default_str();
  render->add_option("--seed", ra->seed, "Seed of the noise and the webcam")->capture_default_str();
  render->add_option("--camera", ra->camera, "webcam (docs/camera-model.md) or clean")
      ->capture_default_str();
  render->add_option("--turn", ra->turn_radps, "Turn rate in the exposure (rad/s; webcam blur)");
  render->callback([=] {
    *action = [=] {
      const bool webcam = !ParseCleanCamera(ra->camera);
      const World wd = LoadWorld(ra->world);
      const Pose2 pose = ParsePose(ra->pose, "--pose");
      CameraConfig cc;
      cc.pitch = Angle::Degrees(ra->pitch_deg);
      CameraRenderer cam(wd, cc);
      if (webcam) cam.SetLight(SceneLight{.enabled = true});
      ImageBgr img;
      cam.Render(pose, ra->time_s, {}, &img);
      const ImageEffects fx{
          .illumination = ra->illumination, .noise_sigma = ra->noise, .motion_blur_px = ra->blur};
      Rng rng(ra->seed);
      cam.ApplyEffects(fx, rng, &img);
      ApplyWebcam(WebcamConfig{.enabled = webcam}, cc, {ra->turn_radps}, rng, &img);
      WritePng(img, ra->out);
      std::cout << "wrote " << ra->out << " (" << img.width << "x" << img.height << ")\n";
      return 0;
    };
  });
}

void AddWorldCommand(CLI::App* sim, Action* action) {
  auto world = std::make_shared<std::string>();
  auto yaml = std::make_shared<bool>(false);
  auto wjson = std::make_shared<bool>(false);
  CLI::App* w = sim->add_subcommand("world", "Check a world and print what it holds");
  w->add_option("world", *world, "builtin:NAME, random:SEED, a YAML file or an ARIA .map")
      ->required();
  w->add_flag("--yaml", *yaml, "Print the world's YAML (for built-in, random and .map worlds)");
  w->add_flag("--json", *wjson, "Print the summary as JSON");
  w->callback([=] {
    *action = [=] {
      if (*yaml) {
        std::cout << WorldYamlFor(*world);
        return 0;
      }
      const World wd = LoadWorld(*world);
      const nlohmann::json j = {{"name", wd.name},
                                {"size_m", {wd.size_m.x, wd.size_m.y}},
                                {"walls", wd.walls.size()},
                                {"doors", wd.doors.size()},
                                {"boxes", wd.boxes.size()},
                                {"landmarks", wd.landmarks.size()},
                                {"robots", wd.robots.size()},
                                {"map_cells", wd.grid ? wd.grid->width() * wd.grid->height() : 0}};
      if (*wjson) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << wd.name << ": " << wd.size_m.x << " x " << wd.size_m.y << " m, "
                  << wd.walls.size() << " wall segments, " << wd.doors.size() << " doors, "
                  << wd.boxes.size() << " boxes, " << wd.landmarks.size() << " landmarks, "
                  << wd.robots.size() << " robots" << (wd.grid ? ", occupancy map" : "") << "\n";
      }
      return 0;
    };
  });
}

void AddServeCommand(CLI::App* sim, Action* action) {
  auto sv_args = std::make_shared<SimServeRequest>();
  CLI::App* serve = sim->add_subcommand(
      "serve",
      "Serve the simulator's robots over ARCOS (TCP or a pseudo-terminal), as MobileSim "
      "does, with each robot's camera as an MJPEG stream");
  serve->add_option("--world", sv_args->world, "World spec (its robots are served)")
      ->capture_default_str();
  serve->add_option("--port", sv_args->port, "First robot's TCP port (robot i: port + i; 0: any)")
      ->capture_default_str();
  serve
      ->add_option("--robots", sv_args->robots,
                   "Robots to serve (0: the world's own); extra ones at random free poses")
      ->capture_default_str();
  serve
      ->add_option("--address", sv_args->address,
                   "Address to listen on (default loopback only; another only if you mean it)")
      ->capture_default_str();
  serve->add_option("--subclass", sv_args->subclass, "p3at (DistConvFactor 0.465) or p3at-sh (1.0)")
      ->capture_default_str();
  serve->add_option("--robot-params", sv_args->robot_params,
                    "ARIA robot parameter file (.p): the robots' body and sonar ring, the "
                    "subclass served, its DistConvFactor and top speeds (instead of --subclass)");
  serve->add_flag("--pty", sv_args->pty,
                  "Serve each robot on a pseudo-terminal (serial clients) instead of TCP");
  serve
      ->add_option("--camera-port", sv_args->camera_port,
                   "Robot i's camera as MJPEG over HTTP on this port + i (0: any; -1: none)")
      ->capture_default_str();
  serve->add_option("--duration", sv_args->duration_s, "Seconds to serve (0: until interrupted)")
      ->capture_default_str();
  serve->add_option("--time-scale", sv_args->time_scale, "Simulated seconds per wall second")
      ->capture_default_str();
  serve->add_option("--seed", sv_args->seed, "Seed of the sonar and image noise")
      ->capture_default_str();
  serve->add_option("--out", sv_args->out,
                    "On exit write summary.json (truth: collisions, door) and trajectory.png/.svg");
  serve->add_flag("--edge-echoes", sv_args->edge_echoes,
                  "The sonar hears wall ends and corners (door jambs) as point reflectors");
  auto live = std::make_shared<LiveViewRequest>();
  AddFoxgloveOptions(serve, live.get(), /*teleop=*/true);
  serve->callback([=] {
    sv_args->foxglove = live->foxglove;
    sv_args->foxglove_teleop = live->teleop;
    *action = [=] { return RunSimServe(*sv_args); };
  });
}

}  // namespace

void AddSimCommands(CLI::App& app, Action* action) {
  CLI::App* sim = app.add_subcommand("sim", "Run the simulator");
  sim->require_subcommand(1);
  AddSimRunCommand(sim, action);
  AddRenderCommand(sim, action);
  AddWorldCommand(sim, action);
  AddServeCommand(sim, action);
}

}  // namespace sv::cli
