#pragma once
// The experiment report as the CLI writes it (eval/experiment_report.h with the plotting
// library's ROC pictures), saying on stdout what it wrote.

#include <filesystem>
#include <iostream>
#include <vector>

#include "sonarvision/eval/experiment_report.h"
#include "sonarvision/viz/plot.h"

namespace sv::cli {

/// Summarises the cells in `dirs`, writes tables.md, cells.csv, results.json and one ROC
/// picture per data set into `out`, and says so on stdout. Returns the summary.
inline ExperimentReport WriteExperimentReport(const ExperimentConfig& c,
                                              const std::vector<std::filesystem::path>& dirs,
                                              const std::filesystem::path& out) {
  const ExperimentReport rep = sv::WriteExperimentReport(c, dirs, out, WriteRocPicture);
  std::cout << ExperimentReportNote(rep, out);
  return rep;
}

}  // namespace sv::cli
