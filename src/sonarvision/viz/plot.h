#pragma once
// Small charts for reports: bars with values in [0, 1] (rates), written as PNG atomically.

#include <filesystem>
#include <string>
#include <vector>

namespace sv {

struct BarChart {
  std::string title;
  std::string x_label, y_label;
  std::vector<std::string> labels;
  std::vector<double> values;  ///< 0..1; a negative value draws no bar ("no data")
};

void WriteBarChartPng(const BarChart& chart, const std::filesystem::path& path);

}  // namespace sv

namespace sv {

/// ROC curves (false-positive rate, true-positive rate), one per named class, as the
/// recognition paper's Fig. 5. Writes PNG and/or SVG (either path may be empty).
void WriteRocPicture(
    const std::string& title,
    const std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>>& curves,
    const std::filesystem::path& png, const std::filesystem::path& svg);

}  // namespace sv
