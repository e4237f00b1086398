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
