#pragma once
// The fusion paper's navigation figures, remade in the simulator, and what `demo` prints.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "sonarvision/fusion/profile.h"

namespace sv::cli {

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

}  // namespace sv::cli
