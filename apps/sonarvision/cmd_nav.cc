// `sonarvision nav ...`: the fusion paper's navigation commands. Every command that builds a
// controller takes --profile and --set (profile_options.h); sensor faults are flags.

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "live_options.h"
#include "log_options.h"
#include "nav_commands.h"
#include "profile_options.h"
#include "sim_session.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/nav/nav_eval.h"
#include "sonarvision/nav/nav_outputs.h"
#include "sonarvision/nav/nav_run.h"
#include "sonarvision/nav/realtime_run.h"
#include "sonarvision/nav/run_log_world.h"
#include "sonarvision/sim/world_io.h"

namespace sv::cli {
void AddEdgeEchoesFlag(CLI::App* c, NavFaults* f) {
  c->add_flag("--edge-echoes", f->edge_echoes,
              "Sonar hears wall ends and corners (door jambs, box corners) as point reflectors");
}

void AddFaultOptions(CLI::App* c, NavFaults* f) {
  c->add_option("--sonar-dropout", f->sonar_dropout_prob,
                "Fault: probability of a missed echo per reading (default: the model's 0.02)");
  c->add_option("--false-echo-rate", f->false_echo_rate_per_m,
                "Fault: false short echoes per metre of range (ARNL's figure: 0.02)");
  c->add_option("--dead-transducer", f->dead_transducer,
                "Fault: this transducer (0 = +90 deg .. 7 = -90 deg) never echoes");
  c->add_option("--frame-loss", f->frame_loss_prob, "Fault: probability a camera frame is lost");
  c->add_option("--frame-delay", f->frame_delay_s, "Fault: extra delay of A's fixes (s)");
  c->add_option("--hide", f->hide, "Fault: hide the landmark's left, right or both circles");
  AddEdgeEchoesFlag(c, f);
}

namespace {

// ---- nav run ----

struct NavRunRequest {
  std::string world = "builtin:door";
  std::string controller = "fusion";
  std::string model;
  std::filesystem::path out = "nav-out";
  std::uint64_t seed = 1;
  double max_time_s = 0;
  NavFaults faults;
  ProfileOptions profile;
  std::filesystem::path log;
  LogProfile log_profile = LogProfile::kJson;
  LiveViewRequest live;
  std::filesystem::path robot_params;
  bool json = false;
};

int RunNavCommand(const NavRunRequest& rr) {
  const ControllerProfile profile = rr.profile.Resolve();
  NavRunConfig cfg;
  cfg.seed = rr.seed;
  cfg.faults = rr.faults;
  cfg.max_time_s = rr.max_time_s;
  cfg.record_ticks = true;
  cfg.record_floor_feet = true;
  ApplyProfile(profile, rr.controller, &cfg);
  if (!rr.robot_params.empty()) {
    cfg.sim.body = LoadRobotBody(rr.robot_params);
    CheckControllerFrontRing(cfg.sim.body.transducers, rr.robot_params.string());
  }
  const NavController ctl = MakeNavController(rr.controller, rr.model, profile);
  NoteInputMismatches(ctl, profile);
  auto policy = ctl.make();
  const RunLogScene scene = RunLogSceneFor(LoadWorld(rr.world));
  const std::unique_ptr<FoxgloveServer> live = StartLiveView(rr.live, rr.log_profile, scene);
  std::unique_ptr<RunLog> log;
  RunLogOptions lo;
  lo.profile = rr.log_profile;
  lo.also = live.get();
  if (!rr.log.empty() || live)
    log = std::make_unique<RunLog>(rr.log, scene, WorldYamlFor(rr.world), lo);
  const NavRunOutput out = RunNavigation(rr.world, *policy, nullptr, cfg, log.get());
  if (log) log->Close();
  const nlohmann::json j = WriteNavRunFiles(out, rr.world + " - " + rr.controller, rr.out);
  if (rr.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << NavMetricsText(out.metrics) << "wrote " << (rr.out / "trajectory.png").string()
              << ", " << (rr.out / "run.json").string() << "\n";
  }
  return 0;
}

void AddRunCommand(CLI::App* nav, Action* action) {
  auto rr = std::make_shared<NavRunRequest>();
  CLI::App* run = nav->add_subcommand("run", "One run of a controller in one world");
  run->add_option("--world", rr->world,
                  "World: builtin:door, builtin:door-plain, nav-door:SEED, nav-plain:SEED, "
                  "nav-obstacle:SEED, or any world spec")
      ->capture_default_str();
  run->add_option("--controller", rr->controller, kControllerHelp)->capture_default_str();
  run->add_option("--model", rr->model, kModelHelp);
  AddProfileOptions(run, &rr->profile);
  run->add_option("--seed", rr->seed, "Seed for every random choice")->capture_default_str();
  run->add_option("--out", rr->out, "Output directory (trajectory.png/.svg, run.json)")
      ->capture_default_str();
  run->add_option("--max-time", rr->max_time_s, "Simulated seconds at most (0: from the world)");
  AddFaultOptions(run, &rr->faults);
  run->add_option(
      "--log", rr->log,
      "Record the run as an MCAP log (Foxglove): poses, sonar, camera, A/B/C, commands");
  AddLogProfileOption(run, &rr->log_profile);
  AddFoxgloveOptions(run, &rr->live);
  run->add_flag("--webcam", rr->faults.webcam,
                "The camera as a cheap webcam: light, shadows, exposure, white balance, noise, "
                "motion blur, JPEG (docs/camera-model.md); drive it with --profile webcam, "
                "whose visual sonar learns the floor from each frame");
  run->add_option("--robot-params", rr->robot_params,
                  "ARIA robot parameter file (.p): the simulated body and sonar ring (units 0-7 "
                  "must be a front ring: the controller reads those)");
  run->add_flag("--json", rr->json, "Print the metrics as JSON");
  run->callback([=] { *action = [=] { return RunNavCommand(*rr); }; });
}

// ---- nav soak ----

struct NavSoakRequest {
  RealtimeNavConfig config;
  std::string world = "builtin:office";
  std::string controller = "fusion";
  std::string model;
  ProfileOptions profile;
  LiveViewRequest live;
  bool json = false;
};

int SoakNavCommand(const NavSoakRequest& req) {
  RealtimeNavConfig c = req.config;
  const ControllerProfile profile = req.profile.Resolve();
  ApplyProfile(profile, req.controller, &c.run);
  const NavController ctl = MakeNavController(req.controller, req.model, profile);
  NoteInputMismatches(ctl, profile);
  auto policy = ctl.make();
  // --foxglove: a log without a file feeds the live view.
  const RunLogScene scene = RunLogSceneFor(LoadWorld(req.world), c.run.camera);
  const std::unique_ptr<FoxgloveServer> live = StartLiveView(req.live, LogProfile::kJson, scene);
  RunLogOptions lo;
  lo.also = live.get();
  std::unique_ptr<RunLog> log;
  if (live) log = std::make_unique<RunLog>("", scene, WorldYamlFor(req.world), lo);
  const RealtimeNavResult r = RunNavigationRealtime(req.world, *policy, c, log.get());
  if (log) log->Close();
  if (req.json) {
    std::cout << RealtimeNavJson(c, r).dump(2) << "\n";
  } else {
    std::cout << "soak: " << r.sim_time_s << " s of robot time in " << r.wall_time_s << " s (x"
              << c.time_scale << "), C " << r.stats.c_cycles << " cycles, "
              << r.stats.c_deadline_misses << " late, longest " << r.stats.c_max_cycle_s * 1e6
              << " us; A " << r.stats.a_frames << " frames; B " << r.stats.b_cycles
              << " cycles; max lag " << r.max_lag_s << " s; memory " << r.rss_start_kb << " -> "
              << r.rss_end_kb << " KiB; collisions " << r.metrics.collisions << "\n";
  }
  return 0;
}

void AddSoakCommand(CLI::App* nav, Action* action) {
  auto req = std::make_shared<NavSoakRequest>();
  req->config.duration_s = 3600;
  req->config.time_scale = 30;
  CLI::App* soak = nav->add_subcommand(
      "soak", "Run the real-time mode (a thread per processor) for a long time at top speed");
  soak->add_option("--world", req->world, "World spec")->capture_default_str();
  soak->add_option("--controller", req->controller, kControllerHelp)->capture_default_str();
  soak->add_option("--model", req->model, kModelHelp);
  AddProfileOptions(soak, &req->profile);
  soak->add_option("--duration", req->config.duration_s, "Robot seconds")->capture_default_str();
  soak->add_option("--time-scale", req->config.time_scale, "Robot seconds per wall second")
      ->capture_default_str();
  soak->add_option("--seed", req->config.run.seed, "Seed")->capture_default_str();
  AddFaultOptions(soak, &req->config.run.faults);
  AddFoxgloveOptions(soak, &req->live);
  soak->add_flag("--json", req->json, "Print the result as JSON");
  soak->callback([=] { *action = [=] { return SoakNavCommand(*req); }; });
}

}  // namespace

void AddNavCommands(CLI::App& app, Action* action) {
  CLI::App* nav = app.add_subcommand(
      "nav", "Fusion navigation: processors A/B/C, the 37-15-1 controller, experiments");
  nav->require_subcommand(1);
  AddRunCommand(nav, action);
  AddEvalCommand(nav, action);
  AddNavTrainingCommands(nav, action);
  AddNavFiguresCommand(nav, action);
  AddSoakCommand(nav, action);
  AddProfileCommands(nav, action);
}

}  // namespace sv::cli
