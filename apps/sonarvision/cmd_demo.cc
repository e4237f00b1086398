#include <iostream>

#include "commands.h"
#include "sim_session.h"

namespace sv::cli {

void AddDemoCommand(CLI::App& app, Action* action) {
  auto out = std::make_shared<std::string>("demo-out");
  auto json = std::make_shared<bool>(false);
  CLI::App* demo = app.add_subcommand(
      "demo", "The main job on built-in defaults: the corridor world with its door and landmark");
  demo->add_option("--out", *out, "Output directory")->capture_default_str();
  demo->add_flag("--json", *json, "Print the summary as JSON");
  demo->callback([=] {
    *action = [=] {
      SimRunRequest req;
      req.world = "builtin:corridor";
      req.controller = "wander";
      req.duration_s = 60;
      req.seed = 1;
      req.out = *out;
      const auto j = RunSimulation(req);
      if (*json) {
        std::cout << j.dump(2) << "\n";
        return 0;
      }
      std::cout << "sonarvision demo: a Pioneer 3-AT wandering the built-in corridor for 60 s\n"
                << "  (the fusion controller replaces the wanderer once navigation lands)\n"
                << "  distance        " << j["distance_m"].get<double>() << " m\n"
                << "  collisions      " << j["collisions"].get<int>() << "\n"
                << "  min clearance   " << j["min_clearance_m"].get<double>() << " m\n"
                << "  simulated       " << j["sim_time_s"].get<double>() << " s in "
                << j["wall_time_s"].get<double>() << " s wall time\n"
                << "  pictures        " << *out << "/trajectory.png, " << *out
                << "/trajectory.svg\n"
                << "  summary         " << *out << "/run.json\n";
      return 0;
    };
  });
}

}  // namespace sv::cli
