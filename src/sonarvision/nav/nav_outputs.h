#pragma once
// What the navigation commands write: a run's pictures and files, an evaluation's summary and
// pictures, a trained model's provenance, a soak's summary, and the fusion paper's Figs. 8 and
// 10 (what `demo` prints). All files are written atomically.
//
// @code
//   const NavRunOutput out = RunNavigation("builtin:door", policy, nullptr, cfg);
//   WriteNavRunFiles(out, "builtin:door - fusion", "run-out");  // trajectory.png/.svg, run.json
// @endcode

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "sonarvision/fusion/profile.h"
#include "sonarvision/nav/nav_eval.h"
#include "sonarvision/nav/nav_run.h"
#include "sonarvision/nav/realtime_run.h"

namespace sv {

/// trajectory.png and .svg (with A's visual-sonar feet), run.json (the metrics) and ticks.csv
/// in `dir`, created if needed. Returns the metrics' JSON.
nlohmann::json WriteNavRunFiles(const NavRunOutput& out, const std::string& title,
                                const std::filesystem::path& dir);

/// summary.json and summary.md in `dir`, and the trajectory pictures of the first
/// `pictures_per_scenario` runs of each scenario (re-run: runs are reproducible). Returns the
/// summary's JSON.
nlohmann::json WriteNavEvalFiles(const NavEvalConfig& config, const NavEvalResult& result,
                                 const std::filesystem::path& dir, int pictures_per_scenario = 3);

/// A model file's provenance: the network's settings, the collection (or `data`, the dataset
/// trained on), the rounds, and the whole profile under "profile".
nlohmann::json NavTrainProvenance(const NavTrainConfig& config, const std::string& data,
                                  const std::vector<NavTrainRound>& rounds);

/// A soak's summary: the run's metrics, the real-time counters and the memory.
nlohmann::json RealtimeNavJson(const RealtimeNavConfig& config, const RealtimeNavResult& r);

struct NavFiguresRequest {
  std::string controller = "fusion";
  ControllerProfile profile;
  std::filesystem::path model;  ///< empty: the default model of the controller
  std::filesystem::path out = "demo-out";
  std::uint64_t seed = 1;
};

/// Runs the controller in builtin:door-fig8 (Fig. 8: the landmark at two places, one where it
/// cannot be seen; the eight sonar beams drawn) and in builtin:door / builtin:door-plain
/// (Fig. 10: toward the door with the landmark, along the centre without), writes
/// fig8.png/.svg, fig10.png/.svg and summary.json in `out`, and returns the summary.
nlohmann::json MakeNavFigures(const NavFiguresRequest& req);

}  // namespace sv
