#include "experiment_report.h"

#include <iostream>

#include "sonarvision/viz/plot.h"

namespace sv::cli {

ExperimentReport WriteExperimentReport(const ExperimentConfig& c,
                                       const std::vector<std::filesystem::path>& dirs,
                                       const std::filesystem::path& out) {
  const ExperimentReport rep = SummariseExperiment(c, dirs);
  std::filesystem::create_directories(out);
  WriteExperimentTables(c, rep, out);
  for (const auto& [dataset, classes] : rep.roc) {
    std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>> curves(
        classes.begin(), classes.end());
    WriteRocPicture("ROC, " + dataset + " (run 1, lr " +
                        std::to_string(c.baseline_lr).substr(0, 4) + ", " +
                        std::to_string(c.baseline_epochs) + " epochs)",
                    curves, out / ("roc_" + dataset + ".png"), out / ("roc_" + dataset + ".svg"));
  }
  if (rep.missing_units.empty()) {
    std::cout << "wrote " << (out / "tables.md").string()
              << ", cells.csv, results.json and ROC pictures\n";
  } else {
    std::cout << rep.missing_units.size()
              << " units still missing (other shards?); partial tables in "
              << (out / "tables.md").string() << "\n";
  }
  return rep;
}

}  // namespace sv::cli
