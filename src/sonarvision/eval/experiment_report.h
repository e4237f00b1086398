#pragma once
// The experiment grid's written outputs, shared by `experiment`, `experiment merge` and
// `shapes tables`: tables.md (the paper's tables: success rate and its SD per learning rate and
// epoch count, with the t-test marks; F-measure, ROC area, MAE and RAE), cells.csv and
// results.json (every cell's means, SDs and t-test), and one ROC picture per data set. The
// pictures are drawn by a function the caller passes, so that eval does not depend on the
// plotting library.
//
// @code
//   const ExperimentReport rep = WriteExperimentReport(config, {dir}, dir, WriteRocPicture);
//   std::cout << ExperimentReportNote(rep, dir);
// @endcode

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "sonarvision/eval/experiment.h"

namespace sv {

/// Named curves of (false-positive rate, true-positive rate) points.
using RocCurves = std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>>;
/// Draws one ROC picture with its title into a PNG and an SVG file.
using RocPictureWriter =
    std::function<void(const std::string& title, const RocCurves& curves,
                       const std::filesystem::path& png, const std::filesystem::path& svg)>;

/// Writes tables.md, cells.csv and results.json into out_dir (atomically).
void WriteExperimentTables(const ExperimentConfig& config, const ExperimentReport& report,
                           const std::filesystem::path& out_dir);

/// Summarises the cells in `dirs`, writes the tables and one ROC picture per data set
/// (roc_NAME.png and .svg, with `draw_roc`) into `out`, and returns the summary.
ExperimentReport WriteExperimentReport(const ExperimentConfig& config,
                                       const std::vector<std::filesystem::path>& dirs,
                                       const std::filesystem::path& out,
                                       const RocPictureWriter& draw_roc);

/// One line saying what WriteExperimentReport wrote, or how many units are still missing.
std::string ExperimentReportNote(const ExperimentReport& report, const std::filesystem::path& out);

}  // namespace sv
