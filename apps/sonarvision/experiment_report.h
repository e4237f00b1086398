#pragma once
// The experiment grid's outputs, shared by `experiment` and `shapes tables`.

#include <filesystem>
#include <vector>

#include "sonarvision/eval/experiment.h"

namespace sv::cli {

/// Summarises the cells in `dirs`, writes tables.md, cells.csv, results.json and one ROC
/// picture per data set into `out`, and says so on stdout. Returns the summary.
ExperimentReport WriteExperimentReport(const ExperimentConfig& c,
                                       const std::vector<std::filesystem::path>& dirs,
                                       const std::filesystem::path& out);

}  // namespace sv::cli
