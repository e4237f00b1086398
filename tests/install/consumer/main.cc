// Uses the installed sonarvision: the shipped profiles and fusion model (found through
// sv::DataDir()), and a wandering robot in a built-in world.

#include <cstring>
#include <exception>
#include <iostream>

#include "sonarvision/core/data_dir.h"
#include "sonarvision/core/version.h"
#include "sonarvision/fusion/mlp_policy.h"
#include "sonarvision/fusion/profile.h"
#include "sonarvision/fusion/wander.h"
#include "sonarvision/sim/runner.h"
#include "sonarvision/sim/simulator.h"
#include "sonarvision/sim/world_io.h"

int main() {
  try {
    if (std::strcmp(sv::kVersion, SV_PACKAGE_VERSION) != 0) {
      std::cerr << "version.h says " << sv::kVersion << ", the package " << SV_PACKAGE_VERSION
                << "\n";
      return 1;
    }
    const sv::ControllerProfile standard = sv::LoadProfile("default");
    const sv::ControllerProfile paper = sv::LoadProfile("paper");
    const auto differences = sv::DiffProfiles(standard, paper);
    const sv::MlpPolicy model = sv::MlpPolicy::Load(sv::DataDir() / "models" / "nav-fusion.json");

    sv::Simulator sim(sv::LoadWorld("builtin:corridor"), sv::SimConfig{}, /*seed=*/1);
    sv::WanderController wander(sv::WanderConfig{}, sv::Rng(1));
    sv::RunOptions options;
    options.duration = std::chrono::seconds(20);
    const sv::RunResult run = sv::RunClosedLoop(sim, {&wander}, options);

    std::cout << "sonarvision " << sv::kVersion << "\n"
              << "data " << sv::DataDir().string() << "\n"
              << "profiles default and paper differ in " << differences.size() << " keys\n"
              << "model nav-fusion.json: the " << model.variant() << " variant\n"
              << "wandered " << run.robots.at(0).distance_m << " m in " << run.sim_time_s << " s, "
              << run.steps << " steps\n";
    if (differences.empty() || model.variant() != "fusion" || run.steps == 0 ||
        run.robots.at(0).distance_m <= 0.5)
      return 1;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "consumer: " << e.what() << "\n";
    return 1;
  }
}
