#include <iostream>

#include "commands.h"
#include "sim_session.h"
#include "sonarvision/core/error.h"
#include "sonarvision/sim/world_io.h"

namespace sv::cli {

void AddSimCommands(CLI::App& app, Action* action) {
  CLI::App* sim = app.add_subcommand("sim", "Run the simulator");
  sim->require_subcommand(1);

  auto req = std::make_shared<SimRunRequest>();
  auto json = std::make_shared<bool>(false);
  CLI::App* run =
      sim->add_subcommand("run", "Run a controller in a world (virtual time by default)");
  run->add_option(
         "--world", req->world,
         "World: builtin:NAME (corridor, corridor-plain, office), random:SEED or a YAML file")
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
  run->add_flag("--realtime", req->realtime, "Pace virtual time against the wall clock");
  run->add_flag("--json", *json, "Print the run summary as JSON on stdout");
  run->callback([=] {
    *action = [=] {
      SimRunRequest r = *req;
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

  auto world = std::make_shared<std::string>();
  auto yaml = std::make_shared<bool>(false);
  auto wjson = std::make_shared<bool>(false);
  CLI::App* w = sim->add_subcommand("world", "Check a world and print what it holds");
  w->add_option("world", *world, "builtin:NAME, random:SEED or a YAML file")->required();
  w->add_flag("--yaml", *yaml, "Print the world's YAML (for built-in and random worlds)");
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

}  // namespace sv::cli
