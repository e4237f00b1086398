#include <chrono>
#include <iomanip>
#include <iostream>

#include "commands.h"
#include "nav_commands.h"
#include "profile_options.h"
#include "sonarvision/nav/nav_outputs.h"

namespace sv::cli {

void AddNavFiguresCommand(CLI::App* nav, Action* action) {
  auto fr = std::make_shared<NavFiguresRequest>();
  auto profile = std::make_shared<ProfileOptions>();
  fr->out = "nav-figures";
  CLI::App* figures = nav->add_subcommand("figures", "Remake the paper's Figs. 8 and 10");
  figures->add_option("--controller", fr->controller, "fusion, sonar-only, vision-only or teacher")
      ->capture_default_str();
  figures->add_option("--model", fr->model, "Model file (default: data/models/nav-VARIANT.json)");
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

void AddDemoCommand(CLI::App& app, Action* action) {
  auto req = std::make_shared<NavFiguresRequest>();
  auto json = std::make_shared<bool>(false);
  auto profile = std::make_shared<ProfileOptions>();
  CLI::App* demo = app.add_subcommand(
      "demo",
      "The main job on built-in defaults: the fusion controller passes the landmark's door, "
      "keeps to the corridor centre without it, and avoids a box (Figs. 8 and 10)");
  demo->add_option("--out", req->out, "Output directory")->capture_default_str();
  demo->add_option("--controller", req->controller, "fusion, sonar-only, vision-only or teacher")
      ->capture_default_str();
  demo->add_option("--model", req->model, "Model file (default: data/models/nav-VARIANT.json)");
  AddProfileOptions(demo, profile.get());
  demo->add_option("--seed", req->seed, "Seed of the runs")->capture_default_str();
  demo->add_flag("--json", *json, "Print the summary as JSON");
  demo->callback([=] {
    *action = [=] {
      const auto t0 = std::chrono::steady_clock::now();
      NavFiguresRequest r = *req;
      r.profile = profile->Resolve();
      const nlohmann::json j = MakeNavFigures(r);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (*json) {
        nlohmann::json out = j;
        out["wall_time_s"] = wall;
        std::cout << out.dump(2) << "\n";
        return 0;
      }
      const auto& door = j["runs"]["builtin:door"];
      const auto& plain = j["runs"]["builtin:door-plain"];
      const auto& fig8 = j["runs"]["builtin:door-fig8"];
      std::cout << std::fixed << std::setprecision(2) << "sonarvision demo: the " << req->controller
                << " controller (37-15-1 MLP over sonar + camera) on a Pioneer 3-AT\n"
                << "  corridor with a 0.75 m door marked by the landmark (builtin:door):\n"
                << "    door            "
                << (door["door_passed"].get<bool>() ? "passed" : "NOT passed") << " after "
                << door["time_s"].get<double>() << " s\n"
                << "    landmark seen   " << door["first_detection_m"].get<double>()
                << " m ahead (the paper: 3-4 m)\n"
                << "    collisions      " << door["collisions"].get<int>() << "\n"
                << "    safety acted    " << door["safety_interventions"].get<int>() << " times\n"
                << "    min clearance   " << door["min_clearance_m"].get<double>() << " m\n"
                << "  the same corridor without the landmark (builtin:door-plain):\n"
                << "    off centre      " << plain["centre_offset_mean_m"].get<double>()
                << " m on average\n"
                << "    collisions      " << plain["collisions"].get<int>() << "\n"
                << "  two landmarks and a box (builtin:door-fig8):\n"
                << "    door            "
                << (fig8["door_passed"].get<bool>() ? "passed" : "NOT passed") << ", collisions "
                << fig8["collisions"].get<int>() << "\n"
                << "  pictures          " << (req->out / "fig8.png").string() << ", "
                << (req->out / "fig10.png").string() << " (and .svg)\n"
                << "  summary           " << (req->out / "summary.json").string() << "\n"
                << "  wall time         " << wall << " s\n";
      return 0;
    };
  });
}

}  // namespace sv::cli
