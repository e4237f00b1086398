#include "sonarvision/nav/nav_outputs.h"

#include "sonarvision/core/atomic_file.h"
#include "sonarvision/sonar/ring.h"
#include "sonarvision/viz/trajectory.h"

namespace sv {
namespace {

std::string FileName(std::string world) {
  for (char& ch : world)
    if (ch == ':') ch = '-';
  return world;
}

}  // namespace

nlohmann::json WriteNavRunFiles(const NavRunOutput& out, const std::string& title,
                                const std::filesystem::path& dir) {
  const nlohmann::json j = NavMetricsJson(out.metrics);
  std::filesystem::create_directories(dir);
  TrajectoryPictureOptions po;
  po.title = title;
  po.cones_every_s = 4.0;
  po.marks_m = out.floor_feet_world_m;
  WriteTrajectoryPictures(out.world, out.trace, Pioneer3AtFrontRing(), po, dir / "trajectory.png",
                          dir / "trajectory.svg");
  WriteFileAtomic(dir / "run.json", j.dump(2) + "\n");
  WriteFileAtomic(dir / "ticks.csv", NavTicksCsv(out.ticks));
  return j;
}

nlohmann::json WriteNavEvalFiles(const NavEvalConfig& c, const NavEvalResult& r,
                                 const std::filesystem::path& dir, int pictures_per_scenario) {
  std::filesystem::create_directories(dir);
  const nlohmann::json j = NavEvalJson(r);
  WriteFileAtomic(dir / "summary.json", j.dump(2) + "\n");
  WriteFileAtomic(dir / "summary.md", NavEvalMarkdown({r}));
  const NavController ctl = MakeNavController(c.controller, c.model, c.profile);
  NavRunConfig rc = c.run;
  ApplyProfile(c.profile, c.controller, &rc);
  const int per = c.world == "random" ? c.runs : static_cast<int>(r.runs.size());
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(per)) >= pictures_per_scenario) continue;
    auto policy = ctl.make();
    rc.seed = r.run_seeds[i];
    const NavRunOutput o = RunNavigation(r.worlds[i], *policy, nullptr, rc);
    TrajectoryPictureOptions po;
    po.title = r.worlds[i] + " - " + r.controller + (o.metrics.door_passed ? " - passed" : "");
    po.cones_every_s = 4.0;
    WriteTrajectoryPictures(o.world, o.trace, Pioneer3AtFrontRing(), po,
                            dir / (FileName(r.worlds[i]) + ".png"), {});
  }
  return j;
}

nlohmann::json NavTrainProvenance(const NavTrainConfig& c, const std::string& data,
                                  const std::vector<NavTrainRound>& rounds) {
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
  for (const NavTrainRound& k : rounds)
    prov["rounds"].push_back(
        {{"round", k.round}, {"rows", k.rows}, {"train_rmse_radps", k.train_rmse_radps}});
  return prov;
}

nlohmann::json RealtimeNavJson(const RealtimeNavConfig& c, const RealtimeNavResult& r) {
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

nlohmann::json MakeNavFigures(const NavFiguresRequest& req) {
  const NavController ctl = MakeNavController(req.controller, req.model, req.profile);
  NavRunConfig cfg;
  cfg.seed = req.seed;
  ApplyProfile(req.profile, req.controller, &cfg);
  std::filesystem::create_directories(req.out);
  nlohmann::json j;
  j["controller"] = req.controller;
  auto run = [&](const std::string& world) {
    auto policy = ctl.make();
    NavRunOutput o = RunNavigation(world, *policy, nullptr, cfg);
    j["runs"][world] = NavMetricsJson(o.metrics);
    return o;
  };
  // Fig. 8.
  const NavRunOutput f8 = run("builtin:door-fig8");
  TrajectoryPictureOptions p8;
  p8.title = "Fig. 8: " + req.controller +
             " controller; the landmark at two places (the door, and a side wall where it is"
             " seen edge-on), a box on the way";
  p8.cones_every_s = 2.5;
  WriteTrajectoryPictures(f8.world, f8.trace, Pioneer3AtFrontRing(), p8, req.out / "fig8.png",
                          req.out / "fig8.svg");
  // Fig. 10: both runs on one picture (the landmark world is drawn).
  const NavRunOutput with = run("builtin:door");
  const NavRunOutput without = run("builtin:door-plain");
  RunResult both = with.trace;
  both.robots[0].name = "with the landmark";
  both.robots.push_back(without.trace.robots[0]);
  both.robots[1].name = "without the landmark";
  TrajectoryPictureOptions p10;
  p10.title = "Fig. 10: " + req.controller +
              " controller, the same corridor with the landmark (toward the door) and without "
              "(along the centre)";
  p10.cones_every_s = 0;
  WriteTrajectoryPictures(with.world, both, Pioneer3AtFrontRing(), p10, req.out / "fig10.png",
                          req.out / "fig10.svg");
  j["pictures"] = {(req.out / "fig8.png").string(), (req.out / "fig10.png").string()};
  WriteFileAtomic(req.out / "summary.json", j.dump(2) + "\n");
  return j;
}

}  // namespace sv
