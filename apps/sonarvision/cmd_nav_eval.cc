// `sonarvision nav eval`: a controller over random navigation worlds, whole, as one shard of
// N (--shard I/N: a partial result) or joined from the shards' partials (--merge).

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "log_options.h"
#include "nav_commands.h"
#include "profile_options.h"
#include "shard_options.h"
#include "sim_session.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/nav/nav_eval.h"
#include "sonarvision/nav/nav_outputs.h"
#include "sonarvision/nav/nav_shard.h"

namespace sv::cli {
namespace {

struct NavEvalRequest {
  NavEvalConfig config;
  std::filesystem::path out = "nav-eval";
  std::string scenarios = "all";
  ProfileOptions profile;
  ShardOptions shard;
  nlohmann::json settings;  ///< the flags, for a partial's header
  bool json = false;
};

void PrintEval(const NavEvalRequest& req, const NavEvalResult& r, const nlohmann::json& j) {
  if (req.json) {
    nlohmann::json brief = j;
    brief.erase("runs_detail");
    brief["wall_time_s"] = r.wall_time_s;  // printed only: summary.json holds results alone
    std::cout << brief.dump(2) << "\n";
  } else {
    std::cout << NavEvalMarkdown({r}) << "\n"
              << r.runs.size() << " runs, " << r.sim_time_s << " s simulated in " << r.wall_time_s
              << " s; wrote " << (req.out / "summary.md").string() << ", "
              << (req.out / "summary.json").string() << "\n";
  }
}

int EvalNavCommand(const NavEvalRequest& req) {
  NavEvalConfig c = req.config;
  c.scenarios = ParseScenarios(req.scenarios);
  c.profile = req.profile.Resolve();
  NoteInputMismatches(MakeNavController(c.controller, c.model, c.profile), c.profile);
  Progress progress("nav eval " + c.controller, !req.json);
  auto update = [&](int done, int total) { progress.Update(done, total); };
  if (!req.shard.shard.empty()) {
    const PartialHeader h = NavEvalPartialHeader(c, req.settings, req.shard.Spec());
    RemoveAbandonedTemps(req.out);  // what a killed run left
    RemoveAbandonedTemps(req.out / "units");
    const int computed = RunNavEvalShard(c, h, req.out, update);
    progress.Finish();
    std::cout << "shard " << h.shard.Text() << ": computed " << computed
              << " runs (the rest were already on disk); partial in " << req.out.string() << "\n";
    return 0;
  }
  NavEvalResult r;
  if (!req.shard.merge.empty()) {
    r = MergeNavEvalShards(c, NavEvalPartialHeader(c, req.settings, {}), req.shard.Dirs());
  } else {
    r = EvaluateNavigation(c, update);
  }
  progress.Finish();
  PrintEval(req, r, WriteNavEvalFiles(c, r, req.out, kPicturesPerScenario));
  return 0;
}

}  // namespace

void AddEvalCommand(CLI::App* nav, Action* action) {
  auto req = std::make_shared<NavEvalRequest>();
  NavEvalConfig* ev = &req->config;
  CLI::App* eval = nav->add_subcommand(
      "eval", "Evaluate a controller over random navigation worlds (or one world)");
  eval->add_option("--world", ev->world, "random (nav-SCENARIO:SEED worlds) or one world spec")
      ->capture_default_str();
  eval->add_option("--scenario", req->scenarios,
                   "door, plain, obstacle, trap (comma list) or all (the first three)")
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
  AddLogProfileOption(eval, &ev->log_profile);
  eval->add_option("--out", req->out,
                   "Output directory (summary.md, summary.json, the first 3 runs' pictures; "
                   "with --shard, the partial result)")
      ->capture_default_str();
  AddFaultOptions(eval, &ev->run.faults);
  eval->add_flag("--webcam", ev->run.faults.webcam,
                 "The camera as a cheap webcam in every run (as nav run --webcam, with "
                 "--profile webcam for a visual sonar that learns the floor; "
                 "docs/camera-model.md)");
  AddShardOptions(eval, &req->shard);
  eval->add_flag("--json", req->json, "Print the summary as JSON");
  eval->callback([=] {
    req->settings = ShardSettings(eval);
    *action = [=] { return EvalNavCommand(*req); };
  });
}

}  // namespace sv::cli
