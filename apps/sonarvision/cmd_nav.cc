#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "nav_figures.h"
#include "sim_session.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/eval/arff.h"
#include "sonarvision/fusion/teacher.h"
#include "sonarvision/nav/nav_eval.h"
#include "sonarvision/nav/nav_run.h"
#include "sonarvision/nav/realtime_run.h"
#include "sonarvision/nav/run_log.h"
#include "sonarvision/sim/world_io.h"
#include "sonarvision/sonar/ring.h"
#include "sonarvision/viz/trajectory.h"

namespace sv::cli {
namespace {

/// Processor A's options that give back an earlier A (for measuring what changed).
struct VisionFlags {
  bool square_depth = false;
  bool edge_circles = false;
  void ApplyTo(VisionProcessorConfig* v) const {
    v->wall_depth = !square_depth;
    v->detector.inside_frame = !edge_circles;
  }
};

struct NavRunRequest {
  std::string world = "builtin:door";
  std::string controller = "fusion";
  std::string model;
  std::filesystem::path out = "nav-out";
  std::uint64_t seed = 1;
  bool no_safety = false;
  bool no_predict = false;
  VisionFlags vision;
  FusionConfig fusion;  ///< the speed rule's and the safety layer's options
  double max_time_s = 0;
  NavFaults faults;
  std::filesystem::path log;
};

constexpr const char* kSafetyGroup = "Speed rule and safety layer";
constexpr const char* kSquareDepthHelp =
    "Processor A takes the landmark's wall as square to the camera (depth = spacing / image "
    "distance), as before session 13";

void AddVisionFlags(CLI::App* app, VisionFlags* f) {
  app->add_flag("--square-depth", f->square_depth, kSquareDepthHelp);
  app->add_flag("--edge-circles", f->edge_circles,
                "Processor A's detector keeps a circle cut by the frame's side edge (its centroid "
                "biased inward), as before session 15");
}

const std::map<std::string, SafetyConfig::MemoryFront>& MemoryFrontNames() {
  static const std::map<std::string, SafetyConfig::MemoryFront> kNames{
      {"always", SafetyConfig::MemoryFront::kAlways},
      {"without-door", SafetyConfig::MemoryFront::kWithoutDoor},
      {"never", SafetyConfig::MemoryFront::kNever}};
  return kNames;
}

void AddSafetyOptions(CLI::App* c, FusionConfig* fusion) {
  SafetyConfig* s = &fusion->safety;
  // Every option but --echo-memory (off unless given) shows its default.
  auto opt = [c](const std::string& name, auto& value, const std::string& help) {
    c->add_option(name, value, help)->capture_default_str()->group(kSafetyGroup);
  };
  opt("--lateral-margin", fusion->speed.lateral_margin_m,
      "Speed rule: an echo counts as in the path up to this far beside the body (m)");
  opt("--beside-clear", fusion->speed.beside_body_clear,
      "Speed rule: an echo beside the body, behind its front corners, is not in the "
      "path (1), or counts at distance 0 within the margin (0)");
  opt("--corner-margin", fusion->speed.corner_margin_m,
      "Speed rule: an echo near the front corners counts as in the path up to this far "
      "beside the body (m; at most the lateral margin 0.06: off)");
  opt("--door-guard", s->door_guard_half_width_m,
      "Safety layer: take the landmark's door to be this wide either side of its "
      "centre (m; 0: off) and stop before its jambs");
  opt("--door-memory", s->door_memory_s,
      "Safety layer: keep the door guard's jambs this long after the landmark is "
      "lost, until they are behind the robot (s; 0: off)");
  c->add_option("--echo-memory", s->memory_s,
                "Safety layer: remember echoes this many seconds (0: off) and refuse turns "
                "that swing the body into them")
      ->group(kSafetyGroup);
  opt("--echo-memory-range", s->memory_range_m,
      "Safety layer: remember echoes nearer than this to the robot's front (m)");
  // A string option (the provenance records it as given), mapped onto the enum.
  std::string front_default;
  for (const auto& [name, value] : MemoryFrontNames())
    if (value == s->memory_front) front_default = name;
  c->add_option_function<std::string>(
       "--echo-memory-front",
       [s](const std::string& name) { s->memory_front = MemoryFrontNames().at(name); },
       "Safety layer: remember the front beams' echoes always, without-door (while the door "
       "guard has no jambs) or never (the +-90 deg ones always)")
      ->check(CLI::IsMember(MemoryFrontNames()))
      ->default_str(front_default)
      ->group(kSafetyGroup);
  opt("--arc-reaction", s->arc_reaction_s,
      "Safety layer: refuse forward motion while turning when the body, driven on "
      "the arc this long and then braked, would touch an echo or jamb (s; 0: off)");
  opt("--jamb-echo-cone", s->jamb_echo_half_angle_rad,
      "Safety layer: a reading with a door-guard jamb this near its transducer's axis, "
      "at its range, is placed in the jamb's direction and checked as one (rad, "
      "half-angle; 0: off)");
  opt("--jamb-echo-near", s->jamb_echo_near_m,
      "Safety layer: a reading whose point on its transducer's axis is this near a "
      "door-guard jamb is checked as that jamb (m; 0: off)");
  opt("--sweep-echoes", s->sweep_echoes,
      "Safety layer: refuse a turn whose sweep would swing the body onto one of this "
      "tick's echoes (1), or check only remembered ones by the sweep (0)");
  opt("--echo-arc", s->echo_arc_half_angle_rad,
      "Safety layer: the forward stop, the sweep and the arc check also take each near "
      "echo this far either side of its transducer's axis (rad; 0: the axis only)");
  opt("--echo-arc-range", s->echo_arc_range_m,
      "Safety layer: the echo arc applies to echoes nearer than this to the front (m)");
  opt("--join-echoes", s->join_range_m,
      "Safety layer: two adjacent beams' readings shorter than this, on their axes at most "
      "--join-gap apart, are one thing: the forward stop, the sweep and the arc check take "
      "the segment between them as solid (m; 0: off)");
  opt("--join-gap", s->join_gap_m, "Safety layer: the echo joins' longest segment (m)");
  opt("--floor-memory", s->floor_memory_m,
      "Safety layer: keep the feet of walls, jambs and pillars that processor A's visual "
      "sonar finds on the floor until seen again or this much farther driven, and while no "
      "door is known refuse motion that would meet them (m; 0: off); camera controllers");
  opt("--floor-range", s->floor_range_m,
      "Safety layer: the floor memory's points within this far of the robot's centre count (m)");
  opt("--escape-after", s->escape_after_s,
      "Safety layer: after this long held still, turn in place away from the "
      "nearest echo (s; 0: off)");
  opt("--escape-stall", s->escape_stall_s,
      "Safety layer: forward motion refused this long while the policy's turns are allowed "
      "also starts the escape, which keeps its turn until forward motion is allowed (s; 0: "
      "off)");
  opt("--dead-end-hold", s->dead_end_hold,
      "Safety layer: with one landmark circle seen without the other lately and no door "
      "known, refuse forward motion once the path ahead is short, until the door is "
      "known (1), or not (0); camera controllers");
  opt("--dead-end", s->dead_end_m, "Safety layer: the dead-end hold's path ahead (m)");
  opt("--dead-end-circle", s->dead_end_circle_s,
      "Safety layer: the dead-end hold needs a lone circle seen this recently (s; 0: "
      "none needed)");
  opt("--dead-end-circle-range", s->dead_end_circle_m,
      "Safety layer: ... and this near the robot, moved by odometry since (m)");
}

// The speed rule's and safety layer's options given on `app`, by name, as given.
nlohmann::json SafetyOptionsGiven(const CLI::App& app) {
  nlohmann::json out = nlohmann::json::object();
  for (const CLI::Option* o : app.get_options(
           [](const CLI::Option* o) { return o->get_group() == kSafetyGroup && o->count() > 0; }))
    out[o->get_name()] = o->as<std::string>();
  return out;
}

void AddEdgeRangeOption(CLI::App* c, NavFaults* f) {
  c->add_option("--edge-echo-range", f->edge_echo_range_m,
                "With --edge-echoes: wall ends are heard up to this far (m; default: the sonar "
                "model's 3)");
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
  c->add_flag("--edge-echoes", f->edge_echoes,
              "Sonar hears wall ends and corners (door jambs, box corners) as point reflectors");
  AddEdgeRangeOption(c, f);
}

// --teacher-set NAME=VALUE,...: the teacher's rules changed for this command.
void AddTeacherOption(CLI::App* c, std::string* text) {
  c->add_option("--teacher-set", *text,
                "Teacher settings to change, NAME=VALUE,... (names as in fusion/teacher.h)");
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

void AddNavCommands(CLI::App& app, Action* action) {
  CLI::App* nav = app.add_subcommand(
      "nav", "Fusion navigation: processors A/B/C, the 37-15-1 controller, experiments");
  nav->require_subcommand(1);

  auto rr = std::make_shared<NavRunRequest>();
  auto json = std::make_shared<bool>(false);
  CLI::App* run = nav->add_subcommand("run", "One run of a controller in one world");
  auto rr_teacher = std::make_shared<std::string>();
  AddTeacherOption(run, rr_teacher.get());
  run->add_option("--world", rr->world,
                  "World: builtin:door, builtin:door-plain, nav-door:SEED, nav-plain:SEED, "
                  "nav-obstacle:SEED, or any world spec")
      ->capture_default_str();
  run->add_option("--controller", rr->controller, "fusion, sonar-only, vision-only or teacher")
      ->capture_default_str();
  run->add_option("--model", rr->model, "Model file (default: data/models/nav-VARIANT.json)");
  run->add_option("--seed", rr->seed, "Seed for every random choice")->capture_default_str();
  run->add_option("--out", rr->out, "Output directory (trajectory.png/.svg, run.json)")
      ->capture_default_str();
  run->add_option("--max-time", rr->max_time_s, "Simulated seconds at most (0: from the world)");
  run->add_flag("--no-safety", rr->no_safety, "Disable the safety layer");
  AddSafetyOptions(run, &rr->fusion);
  run->add_flag("--no-predict", rr->no_predict,
                "Processor A reports only what each frame shows (the paper's A)");
  AddVisionFlags(run, &rr->vision);
  AddFaultOptions(run, &rr->faults);
  run->add_option(
      "--log", rr->log,
      "Record the run as an MCAP log (Foxglove): poses, sonar, camera, A/B/C, commands");
  run->add_flag("--json", *json, "Print the metrics as JSON");
  run->callback([=] {
    *action = [=] {
      NavRunConfig cfg;
      cfg.seed = rr->seed;
      cfg.faults = rr->faults;
      cfg.max_time_s = rr->max_time_s;
      cfg.vision.predict = !rr->no_predict;
      rr->vision.ApplyTo(&cfg.vision);
      cfg.fusion = rr->fusion;
      cfg.record_ticks = true;
      cfg.record_floor_feet = true;
      const NavController ctl =
          MakeNavController(rr->controller, rr->model, ApplyTeacherOverrides(*rr_teacher));
      cfg.fusion = FusionConfigFor(rr->controller, cfg.fusion, !rr->no_safety);
      auto policy = ctl.make();
      std::unique_ptr<RunLog> log;
      if (!rr->log.empty())
        log = std::make_unique<RunLog>(rr->log, LoadWorld(rr->world), WorldYamlFor(rr->world),
                                       RunLogOptions{});
      const NavRunOutput out = RunNavigation(rr->world, *policy, nullptr, cfg, log.get());
      if (log) log->Close();
      const nlohmann::json j = NavMetricsJson(out.metrics);
      std::filesystem::create_directories(rr->out);
      TrajectoryPictureOptions po;
      po.title = rr->world + " - " + rr->controller;
      po.cones_every_s = 4.0;
      po.marks_m = out.floor_feet_world_m;
      WriteTrajectoryPictures(out.world, out.trace, Pioneer3AtFrontRing(), po,
                              rr->out / "trajectory.png", rr->out / "trajectory.svg");
      WriteFileAtomic(rr->out / "run.json", j.dump(2) + "\n");
      WriteFileAtomic(rr->out / "ticks.csv", NavTicksCsv(out.ticks));
      if (*json) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << NavMetricsText(out.metrics) << "wrote "
                  << (rr->out / "trajectory.png").string() << ", "
                  << (rr->out / "run.json").string() << "\n";
      }
      return 0;
    };
  });

  // nav eval
  auto ev = std::make_shared<NavEvalConfig>();
  auto ev_out = std::make_shared<std::filesystem::path>("nav-eval");
  auto ev_scen = std::make_shared<std::string>("all");
  auto ev_no_safety = std::make_shared<bool>(false);
  auto ev_no_predict = std::make_shared<bool>(false);
  auto ev_vision = std::make_shared<VisionFlags>();
  auto ev_json = std::make_shared<bool>(false);
  auto ev_pictures = std::make_shared<int>(3);
  auto ev_teacher = std::make_shared<std::string>();
  CLI::App* eval = nav->add_subcommand(
      "eval", "Evaluate a controller over random navigation worlds (or one world)");
  AddTeacherOption(eval, ev_teacher.get());
  eval->add_option("--world", ev->world, "random (nav-SCENARIO:SEED worlds) or one world spec")
      ->capture_default_str();
  eval->add_option("--scenario", *ev_scen, "door, plain, obstacle (comma list) or all")
      ->capture_default_str();
  eval->add_option("--controller", ev->controller, "fusion, sonar-only, vision-only or teacher")
      ->capture_default_str();
  eval->add_option("--model", ev->model, "Model file (default: data/models/nav-VARIANT.json)");
  eval->add_option("--runs", ev->runs, "Runs per scenario (random) or in all (one world)")
      ->capture_default_str();
  eval->add_option("--seed", ev->seed, "First world seed; run seeds derive from it")
      ->capture_default_str();
  eval->add_option("--jobs", ev->jobs, "Worker threads")->capture_default_str();
  eval->add_option("--log", ev->log,
                   "Log every run as MCAP: FILE.mcap -> FILE-NNNN-WORLD.mcap, one per run");
  eval->add_option("--out", *ev_out, "Output directory (summary.md, summary.json, pictures)")
      ->capture_default_str();
  eval->add_option("--pictures", *ev_pictures,
                   "Trajectory pictures of the first N runs per scenario")
      ->capture_default_str();
  eval->add_flag("--no-safety", *ev_no_safety, "Disable the safety layer");
  eval->add_flag("--no-predict", *ev_no_predict, "Processor A without landmark prediction");
  AddVisionFlags(eval, ev_vision.get());
  AddSafetyOptions(eval, &ev->run.fusion);
  AddFaultOptions(eval, &ev->run.faults);
  eval->add_flag("--json", *ev_json, "Print the summary as JSON");
  eval->callback([=] {
    *action = [=] {
      NavEvalConfig c = *ev;
      c.scenarios = ParseScenarios(*ev_scen);
      c.safety = !*ev_no_safety;
      c.run.vision.predict = !*ev_no_predict;
      ev_vision->ApplyTo(&c.run.vision);
      c.teacher = ApplyTeacherOverrides(*ev_teacher);
      Progress progress("nav eval " + c.controller, !*ev_json);
      const NavEvalResult r =
          EvaluateNavigation(c, [&](int done, int total) { progress.Update(done, total); });
      progress.Finish();
      std::filesystem::create_directories(*ev_out);
      const nlohmann::json j = NavEvalJson(r);
      WriteFileAtomic(*ev_out / "summary.json", j.dump(2) + "\n");
      WriteFileAtomic(*ev_out / "summary.md", NavEvalMarkdown({r}));
      // Pictures of the first runs of each scenario (re-run: runs are reproducible).
      const NavController ctl = MakeNavController(c.controller, c.model, c.teacher);
      NavRunConfig rc = c.run;
      rc.fusion = FusionConfigFor(c.controller, rc.fusion, c.safety);
      const int per = c.world == "random" ? c.runs : static_cast<int>(r.runs.size());
      for (std::size_t i = 0; i < r.runs.size(); ++i) {
        if (static_cast<int>(i % static_cast<std::size_t>(per)) >= *ev_pictures) continue;
        auto policy = ctl.make();
        rc.seed = r.run_seeds[i];
        const NavRunOutput o = RunNavigation(r.worlds[i], *policy, nullptr, rc);
        std::string name = r.worlds[i];
        for (char& ch : name)
          if (ch == ':') ch = '-';
        TrajectoryPictureOptions po;
        po.title = r.worlds[i] + " - " + r.controller + (o.metrics.door_passed ? " - passed" : "");
        po.cones_every_s = 4.0;
        WriteTrajectoryPictures(o.world, o.trace, Pioneer3AtFrontRing(), po,
                                *ev_out / (name + ".png"), {});
      }
      if (*ev_json) {
        nlohmann::json brief = j;
        brief.erase("runs_detail");
        std::cout << brief.dump(2) << "\n";
      } else {
        std::cout << NavEvalMarkdown({r}) << "\n"
                  << r.runs.size() << " runs, " << r.sim_time_s << " s simulated in "
                  << r.wall_time_s << " s; wrote " << (*ev_out / "summary.md").string() << ", "
                  << (*ev_out / "summary.json").string() << "\n";
      }
      return 0;
    };
  });

  // nav collect
  auto co = std::make_shared<NavCollectConfig>();
  auto co_out = std::make_shared<std::string>("nav-data.arff");
  auto co_scen = std::make_shared<std::string>("all");
  CLI::App* collect = nav->add_subcommand(
      "collect", "Drive the teacher in random worlds and record (36 inputs, teacher turn)");
  collect->add_option("--runs", co->runs, "Runs per scenario")->capture_default_str();
  collect->add_option("--seed", co->seed, "First world seed")->capture_default_str();
  collect->add_option("--scenario", *co_scen, "door, plain, obstacle (comma list) or all")
      ->capture_default_str();
  collect
      ->add_option("--perturb", co->perturb_sigma_radps,
                   "Exploration noise on the executed turn (rad/s; labels stay clean)")
      ->capture_default_str();
  collect->add_option("--jobs", co->jobs, "Worker threads")->capture_default_str();
  auto co_teacher = std::make_shared<std::string>();
  AddTeacherOption(collect, co_teacher.get());
  collect
      ->add_option("--fault-mix", co->fault_mix,
                   "Share of runs that meet one random sensor fault (dead transducer, "
                   "dropouts, false echoes, lost or late frames)")
      ->capture_default_str();
  collect->add_flag("--edge-echoes", co->run.faults.edge_echoes,
                    "Sonar hears wall ends and corners (door jambs, box corners) as point "
                    "reflectors");
  AddEdgeRangeOption(collect, &co->run.faults);
  auto co_vision = std::make_shared<VisionFlags>();
  AddVisionFlags(collect, co_vision.get());
  AddSafetyOptions(collect, &co->run.fusion);
  collect->add_option("--out", *co_out, "Output file: .arff or .csv")->capture_default_str();
  collect->callback([=] {
    *action = [=] {
      NavCollectConfig c = *co;
      co_vision->ApplyTo(&c.run.vision);
      c.scenarios = ParseScenarios(*co_scen);
      c.teacher = ApplyTeacherOverrides(*co_teacher);
      Progress progress("nav collect", true);
      const Dataset d =
          CollectNavData(c, nullptr, [&](int done, int total) { progress.Update(done, total); });
      progress.Finish();
      if (EndsWith(*co_out, ".csv")) {
        WriteFileAtomic(*co_out, NavDatasetCsv(d));
      } else {
        WriteArff(d, *co_out);
      }
      std::cout << "wrote " << *co_out << ": " << d.rows.size() << " rows of "
                << d.attributes.size() - 1 << " inputs and the teacher's turn\n";
      return 0;
    };
  });

  // nav train
  auto tr = std::make_shared<NavTrainConfig>();
  auto tr_out = std::make_shared<std::string>("nav-model.json");
  auto tr_data = std::make_shared<std::string>();
  auto tr_save_data = std::make_shared<std::string>();
  CLI::App* train = nav->add_subcommand(
      "train", "Fit the 37-15-1 network (backpropagation with momentum) to the teacher");
  train->add_option("--variant", tr->variant, "fusion, sonar-only or vision-only")
      ->capture_default_str();
  train->add_option("--data", *tr_data,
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
                   "DAgger rounds (the learner drives, the "
                   "teacher labels, the data grows)")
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
  train->add_option("--save-data", *tr_save_data, "Also write the training data (ARFF)");
  auto tr_no_predict = std::make_shared<bool>(false);
  train->add_flag("--no-predict", *tr_no_predict,
                  "Collect with processor A as in the paper (no landmark prediction)");
  train
      ->add_option("--fault-mix", tr->collect.fault_mix,
                   "Share of collection and DAgger runs that meet one random sensor fault "
                   "(dead transducer, dropouts, false echoes, lost or late frames)")
      ->capture_default_str();
  train->add_flag("--edge-echoes", tr->collect.run.faults.edge_echoes,
                  "Collect (and run DAgger) with a sonar that hears wall ends and corners");
  AddEdgeRangeOption(train, &tr->collect.run.faults);
  auto tr_vision = std::make_shared<VisionFlags>();
  AddVisionFlags(train, tr_vision.get());
  AddSafetyOptions(train, &tr->collect.run.fusion);
  train->add_option("--out", *tr_out, "Model file to write")->capture_default_str();
  auto tr_teacher = std::make_shared<std::string>();
  AddTeacherOption(train, tr_teacher.get());
  train->callback([=] {
    *action = [=] {
      NavTrainConfig c = *tr;
      c.collect.run.vision.predict = !*tr_no_predict;
      tr_vision->ApplyTo(&c.collect.run.vision);
      c.collect.teacher = ApplyTeacherOverrides(*tr_teacher);
      NavTrainResult r;
      nlohmann::json prov;
      prov["variant"] = c.variant;
      prov["mlp"] = {{"hidden", c.mlp.hidden},
                     {"lr", c.mlp.learning_rate},
                     {"momentum", c.mlp.momentum},
                     {"epochs", c.mlp.epochs},
                     {"seed", c.mlp.seed}};
      if (!tr_data->empty()) {
        const Dataset d = ReadDataset(*tr_data);
        const Dataset train_set = SelectVariant(d, c.variant);
        r.policy = std::make_unique<MlpPolicy>(Mlp::Train(train_set, c.mlp), c.variant);
        r.rounds.push_back({0, train_set.rows.size(), 0.0});
        prov["data"] = *tr_data;
      } else {
        r = TrainNavModel(c, [](const std::string& line) { std::cerr << line << "\n"; });
        prov["collect"] = {{"runs_per_scenario", c.collect.runs},
                           {"seed", c.collect.seed},
                           {"perturb_radps", c.collect.perturb_sigma_radps},
                           {"dagger_rounds", c.dagger_rounds},
                           {"dagger_runs", c.dagger_runs}};
        if (*tr_no_predict) prov["collect"]["predict"] = false;
        if (tr_vision->square_depth) prov["collect"]["square_depth"] = true;
        if (tr_vision->edge_circles) prov["collect"]["edge_circles"] = true;
        if (c.collect.run.faults.edge_echoes) prov["collect"]["edge_echoes"] = true;
        if (c.collect.run.faults.edge_echoes && c.collect.run.faults.edge_echo_range_m >= 0)
          prov["collect"]["edge_echo_range_m"] = c.collect.run.faults.edge_echo_range_m;
        if (c.collect.fault_mix > 0) prov["collect"]["fault_mix"] = c.collect.fault_mix;
        // The speed rule's and safety layer's options given (DAgger drives with them).
        const nlohmann::json given = SafetyOptionsGiven(*train);
        if (!given.empty()) prov["collect"]["safety"] = given;
        for (const auto& [name, value] : TeacherSettings(c.collect.teacher))
          prov["collect"]["teacher"][name] = value;
        if (!tr_save_data->empty()) WriteArff(r.data, *tr_save_data);
      }
      for (const NavTrainRound& k : r.rounds)
        prov["rounds"].push_back(
            {{"round", k.round}, {"rows", k.rows}, {"train_rmse_radps", k.train_rmse_radps}});
      r.policy->Save(*tr_out, prov.dump());
      std::cout << "wrote " << *tr_out << " (" << c.variant << ", "
                << r.policy->net().layers().front() << "-" << c.mlp.hidden << "-1, "
                << r.rounds.back().rows << " rows)\n";
      return 0;
    };
  });

  // nav figures
  auto fr = std::make_shared<NavFiguresRequest>();
  fr->out = "nav-figures";
  CLI::App* figures = nav->add_subcommand("figures", "Remake the paper's Figs. 8 and 10");
  figures->add_option("--controller", fr->controller, "fusion, sonar-only, vision-only or teacher")
      ->capture_default_str();
  figures->add_option("--model", fr->model, "Model file (default: data/models/nav-VARIANT.json)");
  figures->add_option("--seed", fr->seed, "Seed of the runs")->capture_default_str();
  figures->add_option("--out", fr->out, "Output directory")->capture_default_str();
  figures->callback([=] {
    *action = [=] {
      const nlohmann::json j = MakeNavFigures(*fr);
      for (const auto& p : j["pictures"]) std::cout << "wrote " << p.get<std::string>() << "\n";
      return 0;
    };
  });

  // nav soak
  auto sk = std::make_shared<RealtimeNavConfig>();
  sk->duration_s = 3600;
  sk->time_scale = 30;
  auto sk_world = std::make_shared<std::string>("builtin:office");
  auto sk_controller = std::make_shared<std::string>("fusion");
  auto sk_model = std::make_shared<std::string>();
  auto sk_json = std::make_shared<bool>(false);
  CLI::App* soak = nav->add_subcommand(
      "soak", "Run the real-time mode (a thread per processor) for a long time at top speed");
  soak->add_option("--world", *sk_world, "World spec")->capture_default_str();
  soak->add_option("--controller", *sk_controller, "fusion, sonar-only, vision-only or teacher")
      ->capture_default_str();
  soak->add_option("--model", *sk_model, "Model file (default: data/models/nav-VARIANT.json)");
  soak->add_option("--duration", sk->duration_s, "Robot seconds")->capture_default_str();
  soak->add_option("--time-scale", sk->time_scale, "Robot seconds per wall second")
      ->capture_default_str();
  soak->add_option("--seed", sk->run.seed, "Seed")->capture_default_str();
  AddFaultOptions(soak, &sk->run.faults);
  soak->add_flag("--json", *sk_json, "Print the result as JSON");
  soak->callback([=] {
    *action = [=] {
      RealtimeNavConfig c = *sk;
      const NavController ctl = MakeNavController(*sk_controller, *sk_model);
      c.run.fusion = FusionConfigFor(*sk_controller, c.run.fusion, true);
      auto policy = ctl.make();
      const RealtimeNavResult r = RunNavigationRealtime(*sk_world, *policy, c);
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
      if (*sk_json) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << "soak: " << r.sim_time_s << " s of robot time in " << r.wall_time_s << " s (x"
                  << c.time_scale << "), C " << r.stats.c_cycles << " cycles, "
                  << r.stats.c_deadline_misses << " late, longest " << r.stats.c_max_cycle_s * 1e6
                  << " us; A " << r.stats.a_frames << " frames; B " << r.stats.b_cycles
                  << " cycles; max lag " << r.max_lag_s << " s; memory " << r.rss_start_kb << " -> "
                  << r.rss_end_kb << " KiB; collisions " << r.metrics.collisions << "\n";
      }
      return 0;
    };
  });
}

}  // namespace sv::cli
