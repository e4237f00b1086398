#include "nav_figures.h"

#include "sonarvision/core/atomic_file.h"
#include "sonarvision/nav/nav_eval.h"
#include "sonarvision/sonar/ring.h"
#include "sonarvision/viz/trajectory.h"

namespace sv::cli {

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

}  // namespace sv::cli
