// `sonarvision nav ...`: the fusion paper's navigation commands. Every command that builds a
// controller takes --profile and --set (profile_options.h); sensor faults are flags.

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "nav_figures.h"
#include "profile_options.h"
#include "sim_session.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/eval/arff.h"
#include "sonarvision/nav/nav_eval.h"
#include "sonarvision/nav/nav_run.h"
#include "sonarvision/nav/realtime_run.h"
#include "sonarvision/nav/run_log.h"
#include "sonarvision/sim/world_io.h"
#include "sonarvision/sonar/ring.h"
#include "sonarvision/viz/trajectory.h"

namespace sv::cli {
namespace {

constexpr const char* kControllerHelp = "fusion, sonar-only, vision-only or teacher";
constexpr const char* kModelHelp = "Model file (default: data/models/nav-VARIANT.json)";
constexpr int kPicturesPerScenario = 3;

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

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string FileName(std::string world) {
  for (char& ch : world)
    if (ch == ':') ch = '-';
  return world;
}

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
  const NavController ctl = MakeNavController(rr.controller, rr.model, profile);
  NoteInputMismatches(ctl, profile);
  auto policy = ctl.make();
  std::unique_ptr<RunLog> log;
  if (!rr.log.empty())
    log = std::make_unique<RunLog>(rr.log, LoadWorld(rr.world), WorldYamlFor(rr.world),
                                   RunLogOptions{});
  const NavRunOutput out = RunNavigation(rr.world, *policy, nullptr, cfg, log.get());
  if (log) log->Close();
  const nlohmann::json j = NavMetricsJson(out.metrics);
  std::filesystem::create_directories(rr.out);
  TrajectoryPictureOptions po;
  po.title = rr.world + " - " + rr.controller;
  po.cones_every_s = 4.0;
  po.marks_m = out.floor_feet_world_m;
  WriteTrajectoryPictures(out.world, out.trace, Pioneer3AtFrontRing(), po,
                          rr.out / "trajectory.png", rr.out / "trajectory.svg");
  WriteFileAtomic(rr.out / "run.json", j.dump(2) + "\n");
  WriteFileAtomic(rr.out / "ticks.csv", NavTicksCsv(out.ticks));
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
  run->add_flag("--json", rr->json, "Print the metrics as JSON");
  run->callback([=] { *action = [=] { return RunNavCommand(*rr); }; });
}

// ---- nav eval ----

struct NavEvalRequest {
  NavEvalConfig config;
  std::filesystem::path out = "nav-eval";
  std::string scenarios = "all";
  ProfileOptions profile;
  bool json = false;
};

// Pictures of the first runs of each scenario (re-run: runs are reproducible).
void WriteEvalPictures(const NavEvalConfig& c, const NavEvalResult& r,
                       const std::filesystem::path& out) {
  const NavController ctl = MakeNavController(c.controller, c.model, c.profile);
  NavRunConfig rc = c.run;
  ApplyProfile(c.profile, c.controller, &rc);
  const int per = c.world == "random" ? c.runs : static_cast<int>(r.runs.size());
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(per)) >= kPicturesPerScenario) continue;
    auto policy = ctl.make();
    rc.seed = r.run_seeds[i];
    const NavRunOutput o = RunNavigation(r.worlds[i], *policy, nullptr, rc);
    TrajectoryPictureOptions po;
    po.title = r.worlds[i] + " - " + r.controller + (o.metrics.door_passed ? " - passed" : "");
    po.cones_every_s = 4.0;
    WriteTrajectoryPictures(o.world, o.trace, Pioneer3AtFrontRing(), po,
                            out / (FileName(r.worlds[i]) + ".png"), {});
  }
}

int EvalNavCommand(const NavEvalRequest& req) {
  NavEvalConfig c = req.config;
  c.scenarios = ParseScenarios(req.scenarios);
  c.profile = req.profile.Resolve();
  NoteInputMismatches(MakeNavController(c.controller, c.model, c.profile), c.profile);
  Progress progress("nav eval " + c.controller, !req.json);
  const NavEvalResult r =
      EvaluateNavigation(c, [&](int done, int total) { progress.Update(done, total); });
  progress.Finish();
  std::filesystem::create_directories(req.out);
  const nlohmann::json j = NavEvalJson(r);
  WriteFileAtomic(req.out / "summary.json", j.dump(2) + "\n");
  WriteFileAtomic(req.out / "summary.md", NavEvalMarkdown({r}));
  WriteEvalPictures(c, r, req.out);
  if (req.json) {
    nlohmann::json brief = j;
    brief.erase("runs_detail");
    std::cout << brief.dump(2) << "\n";
  } else {
    std::cout << NavEvalMarkdown({r}) << "\n"
              << r.runs.size() << " runs, " << r.sim_time_s << " s simulated in " << r.wall_time_s
              << " s; wrote " << (req.out / "summary.md").string() << ", "
              << (req.out / "summary.json").string() << "\n";
  }
  return 0;
}

void AddEvalCommand(CLI::App* nav, Action* action) {
  auto req = std::make_shared<NavEvalRequest>();
  NavEvalConfig* ev = &req->config;
  CLI::App* eval = nav->add_subcommand(
      "eval", "Evaluate a controller over random navigation worlds (or one world)");
  eval->add_option("--world", ev->world, "random (nav-SCENARIO:SEED worlds) or one world spec")
      ->capture_default_str();
  eval->add_option("--scenario", req->scenarios, "door, plain, obstacle (comma list) or all")
      ->capture_default_str();
  eval->add_option("--controller", ev->controller, kControllerHelp)->capture_default_str();
  eval->add_option("--model", ev->model, kModelHelp);
  AddProfileOptions(eval, &req->profile);
  eval->add_option("--runs", ev->runs, "Runs per scenario (random) or in all (one world)")
      ->capture_default_str();
  eval->add_option("--seed", ev->seed, "First world seed; run seeds derive from it")
      ->capture_default_str();
  eval->add_option("--jobs", ev->jobs, "Worker threads")->capture_default_str();
  eval->add_option("--log", ev->log,
                   "Log every run as MCAP: FILE.mcap -> FILE-NNNN-WORLD.mcap, one per run");
  eval->add_option("--out", req->out,
                   "Output directory (summary.md, summary.json, the first 3 runs' pictures)")
      ->capture_default_str();
  AddFaultOptions(eval, &ev->run.faults);
  eval->add_flag("--json", req->json, "Print the summary as JSON");
  eval->callback([=] { *action = [=] { return EvalNavCommand(*req); }; });
}

// ---- nav collect ----

struct NavCollectRequest {
  NavCollectConfig config;
  std::string out = "nav-data.arff";
  std::string scenarios = "all";
  ProfileOptions profile;
};

int CollectNavCommand(const NavCollectRequest& req) {
  NavCollectConfig c = req.config;
  c.scenarios = ParseScenarios(req.scenarios);
  c.profile = req.profile.Resolve();
  Progress progress("nav collect", true);
  const Dataset d =
      CollectNavData(c, nullptr, [&](int done, int total) { progress.Update(done, total); });
  progress.Finish();
  if (EndsWith(req.out, ".csv")) {
    WriteFileAtomic(req.out, NavDatasetCsv(d));
  } else {
    WriteArff(d, req.out);
  }
  std::cout << "wrote " << req.out << ": " << d.rows.size() << " rows of "
            << d.attributes.size() - 1 << " inputs and the teacher's turn\n";
  return 0;
}

void AddCollectCommand(CLI::App* nav, Action* action) {
  auto req = std::make_shared<NavCollectRequest>();
  NavCollectConfig* co = &req->config;
  CLI::App* collect = nav->add_subcommand(
      "collect", "Drive the teacher in random worlds and record (36 inputs, teacher turn)");
  collect->add_option("--runs", co->runs, "Runs per scenario")->capture_default_str();
  collect->add_option("--seed", co->seed, "First world seed")->capture_default_str();
  collect->add_option("--scenario", req->scenarios, "door, plain, obstacle (comma list) or all")
      ->capture_default_str();
  collect
      ->add_option("--perturb", co->perturb_sigma_radps,
                   "Exploration noise on the executed turn (rad/s; labels stay clean)")
      ->capture_default_str();
  collect->add_option("--jobs", co->jobs, "Worker threads")->capture_default_str();
  AddProfileOptions(collect, &req->profile);
  AddEdgeEchoesFlag(collect, &co->run.faults);
  collect->add_option("--out", req->out, "Output file: .arff or .csv")->capture_default_str();
  collect->callback([=] { *action = [=] { return CollectNavCommand(*req); }; });
}

// ---- nav train ----

struct NavTrainRequest {
  NavTrainConfig config;
  std::string out = "nav-model.json";
  std::string data;
  std::string save_data;
  ProfileOptions profile;
};

// How the model was made: the network, the collection (or the dataset), the whole profile.
nlohmann::json TrainProvenance(const NavTrainConfig& c, const std::string& data) {
  nlohmann::json prov;
  prov["variant"] = c.variant;
  prov["mlp"] = {{"hidden", c.mlp.hidden},
                 {"lr", c.mlp.learning_rate},
                 {"momentum", c.mlp.momentum},
                 {"epochs", c.mlp.epochs},
                 {"seed", c.mlp.seed}};
  if (!data.empty()) {
    prov["data"] = data;
  } else {
    prov["collect"] = {{"runs_per_scenario", c.collect.runs},
                       {"seed", c.collect.seed},
                       {"perturb_radps", c.collect.perturb_sigma_radps},
                       {"dagger_rounds", c.dagger_rounds},
                       {"dagger_runs", c.dagger_runs}};
    if (c.collect.run.faults.edge_echoes) prov["collect"]["edge_echoes"] = true;
  }
  prov["profile"] = ProfileToJson(c.collect.profile);
  return prov;
}

int TrainNavCommand(const NavTrainRequest& req) {
  NavTrainConfig c = req.config;
  c.collect.profile = req.profile.Resolve();
  NavTrainResult r;
  if (!req.data.empty()) {
    const Dataset train_set = SelectVariant(ReadDataset(req.data), c.variant);
    r.policy = std::make_unique<MlpPolicy>(Mlp::Train(train_set, c.mlp), c.variant);
    r.rounds.push_back({0, train_set.rows.size(), 0.0});
  } else {
    r = TrainNavModel(c, [](const std::string& line) { std::cerr << line << "\n"; });
    if (!req.save_data.empty()) WriteArff(r.data, req.save_data);
  }
  nlohmann::json prov = TrainProvenance(c, req.data);
  for (const NavTrainRound& k : r.rounds)
    prov["rounds"].push_back(
        {{"round", k.round}, {"rows", k.rows}, {"train_rmse_radps", k.train_rmse_radps}});
  r.policy->Save(req.out, prov.dump());
  std::cout << "wrote " << req.out << " (" << c.variant << ", " << r.policy->net().layers().front()
            << "-" << c.mlp.hidden << "-1, " << r.rounds.back().rows << " rows)\n";
  return 0;
}

void AddTrainCommand(CLI::App* nav, Action* action) {
  auto req = std::make_shared<NavTrainRequest>();
  NavTrainConfig* tr = &req->config;
  CLI::App* train = nav->add_subcommand(
      "train", "Fit the 37-15-1 network (backpropagation with momentum) to the teacher");
  train->add_option("--variant", tr->variant, "fusion, sonar-only or vision-only")
      ->capture_default_str();
  train->add_option("--data", req->data,
                    "Train on this dataset (from nav collect) instead of collecting one");
  train->add_option("--runs", tr->collect.runs, "Teacher runs per scenario to collect")
      ->capture_default_str();
  train->add_option("--seed", tr->collect.seed, "First world seed of the collection")
      ->capture_default_str();
  train
      ->add_option("--perturb", tr->collect.perturb_sigma_radps,
                   "Exploration noise while collecting (rad/s)")
      ->capture_default_str();
  train
      ->add_option("--dagger", tr->dagger_rounds,
                   "DAgger rounds (the learner drives, the teacher labels, the data grows)")
      ->capture_default_str();
  train->add_option("--dagger-runs", tr->dagger_runs, "Runs per scenario and DAgger round")
      ->capture_default_str();
  train->add_option("--hidden", tr->mlp.hidden, "Hidden layer sizes (Weka's -H)")
      ->capture_default_str();
  train->add_option("--lr", tr->mlp.learning_rate, "Learning rate")->capture_default_str();
  train->add_option("--momentum", tr->mlp.momentum, "Momentum")->capture_default_str();
  train->add_option("--epochs", tr->mlp.epochs, "Epochs")->capture_default_str();
  train->add_flag("--decay,!--no-decay", tr->mlp.decay,
                  "Learning rate divided by the epoch number (Weka's -D)");
  train->add_option("--mlp-seed", tr->mlp.seed, "Seed of the network's initial weights")
      ->capture_default_str();
  train->add_option("--jobs", tr->collect.jobs, "Worker threads")->capture_default_str();
  train->add_option("--save-data", req->save_data, "Also write the training data (ARFF)");
  AddProfileOptions(train, &req->profile);
  AddEdgeEchoesFlag(train, &tr->collect.run.faults);
  train->add_option("--out", req->out, "Model file to write")->capture_default_str();
  train->callback([=] { *action = [=] { return TrainNavCommand(*req); }; });
}

// ---- nav figures, nav soak ----

void AddFiguresCommand(CLI::App* nav, Action* action) {
  auto fr = std::make_shared<NavFiguresRequest>();
  auto profile = std::make_shared<ProfileOptions>();
  fr->out = "nav-figures";
  CLI::App* figures = nav->add_subcommand("figures", "Remake the paper's Figs. 8 and 10");
  figures->add_option("--controller", fr->controller, kControllerHelp)->capture_default_str();
  figures->add_option("--model", fr->model, kModelHelp);
  AddProfileOptions(figures, profile.get());
  figures->add_option("--seed", fr->seed, "Seed of the runs")->capture_default_str();
  figures->add_option("--out", fr->out, "Output directory")->capture_default_str();
  figures->callback([=] {
    *action = [=] {
      NavFiguresRequest req = *fr;
      req.profile = profile->Resolve();
      const nlohmann::json j = MakeNavFigures(req);
      for (const auto& p : j["pictures"]) std::cout << "wrote " << p.get<std::string>() << "\n";
      return 0;
    };
  });
}

struct NavSoakRequest {
  RealtimeNavConfig config;
  std::string world = "builtin:office";
  std::string controller = "fusion";
  std::string model;
  ProfileOptions profile;
  bool json = false;
};

nlohmann::json SoakJson(const RealtimeNavConfig& c, const RealtimeNavResult& r) {
  nlohmann::json j = NavMetricsJson(r.metrics);
  j["wall_time_s"] = r.wall_time_s;
  j["sim_time_s"] = r.sim_time_s;
  j["time_scale"] = c.time_scale;
  j["max_lag_s"] = r.max_lag_s;
  j["a_frames"] = r.stats.a_frames;
  j["b_cycles"] = r.stats.b_cycles;
  j["c_cycles"] = r.stats.c_cycles;
  j["c_deadline_misses"] = r.stats.c_deadline_misses;
  j["c_max_cycle_s"] = r.stats.c_max_cycle_s;
  j["c_stale_landmark"] = r.stats.c_stale_landmark;
  j["rss_start_kb"] = r.rss_start_kb;
  j["rss_end_kb"] = r.rss_end_kb;
  j["rss_growth_kb"] = r.rss_growth_kb();
  return j;
}

int SoakNavCommand(const NavSoakRequest& req) {
  RealtimeNavConfig c = req.config;
  const ControllerProfile profile = req.profile.Resolve();
  ApplyProfile(profile, req.controller, &c.run);
  const NavController ctl = MakeNavController(req.controller, req.model, profile);
  NoteInputMismatches(ctl, profile);
  auto policy = ctl.make();
  const RealtimeNavResult r = RunNavigationRealtime(req.world, *policy, c);
  if (req.json) {
    std::cout << SoakJson(c, r).dump(2) << "\n";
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
  AddCollectCommand(nav, action);
  AddTrainCommand(nav, action);
  AddFiguresCommand(nav, action);
  AddSoakCommand(nav, action);
  AddProfileCommands(nav, action);
}

}  // namespace sv::cli
