#include "sonarvision/eval/weka_report.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace sv {
namespace {

// Weka's Utils.doubleToString(v, digits) for the figures it prints: v * 10^digits rounded half
// away from zero as floor(|x| + 0.5) (75.78125 prints 75.7813, where printf's rounding of the
// binary value would give 75.7812), then divided back.
std::string WekaFixed(double v, int digits) {
  const double scale = std::pow(10.0, digits);
  const double x = v * scale;
  if (std::isfinite(x) && std::abs(x) < 9.2e18) {
    const double r = std::floor(std::abs(x) + 0.5);
    v = r == 0.0 ? 0.0 : std::copysign(r, x) / scale;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

void Summary(std::ostream& o, const Evaluation& e) {
  const double n = e.total_weight();
  const double correct = e.PercentCorrect() * n / 100.0;
  o << "=== Stratified cross-validation ===\n\n"
    << "Correctly Classified Instances      " << correct << "    "
    << WekaFixed(e.PercentCorrect(), 4) << " %\n"
    << "Incorrectly Classified Instances    " << n - correct << "    "
    << WekaFixed(100.0 - e.PercentCorrect(), 4) << " %\n"
    << "Kappa statistic                     " << WekaFixed(e.Kappa(), 4) << "\n"
    << "Mean absolute error                 " << WekaFixed(e.MeanAbsoluteError(), 4) << "\n"
    << "Root mean squared error             " << WekaFixed(e.RootMeanSquaredError(), 4) << "\n"
    << "Relative absolute error            " << WekaFixed(e.RelativeAbsoluteError(), 4) << " %\n"
    << "Root relative squared error        " << WekaFixed(e.RootRelativeSquaredError(), 4) << " %\n"
    << "Total Number of Instances           " << n << "\n\n";
}

void DetailedAccuracy(std::ostream& o, const Evaluation& e,
                      const std::vector<std::string>& class_names) {
  o << "=== Detailed Accuracy By Class ===\n\n"
    << "               TP Rate   FP Rate   Precision   Recall  F-Measure   ROC Area  Class\n";
  for (int c = 0; c < e.num_classes(); ++c) {
    o << "                 " << WekaFixed(e.Recall(c), 3) << "     "
      << WekaFixed(e.FalsePositiveRate(c), 3) << "      " << WekaFixed(e.Precision(c), 3) << "     "
      << WekaFixed(e.Recall(c), 3) << "     " << WekaFixed(e.FMeasure(c), 3) << "      "
      << WekaFixed(e.AreaUnderRoc(c), 3) << "    " << class_names[static_cast<std::size_t>(c)]
      << "\n";
  }
  o << "Weighted Avg.                                " << WekaFixed(e.WeightedPrecision(), 3)
    << "     " << WekaFixed(e.WeightedRecall(), 3) << "     " << WekaFixed(e.WeightedFMeasure(), 3)
    << "      " << WekaFixed(e.WeightedAreaUnderRoc(), 3) << "\n\n";
}

void ConfusionMatrix(std::ostream& o, const Evaluation& e,
                     const std::vector<std::string>& class_names) {
  o << "=== Confusion Matrix ===\n\n";
  for (int a = 0; a < e.num_classes(); ++a) {
    for (int b = 0; b < e.num_classes(); ++b) o << " " << e.confusion()[a][b];
    o << " | " << class_names[static_cast<std::size_t>(a)] << "\n";
  }
}

}  // namespace

std::string WekaCvReport(const Evaluation& e, const std::vector<std::string>& class_names) {
  std::ostringstream o;
  Summary(o, e);
  DetailedAccuracy(o, e, class_names);
  ConfusionMatrix(o, e, class_names);
  return o.str();
}

std::string CvReportJson(const Evaluation& e, const std::vector<std::string>& class_names) {
  nlohmann::json per_class = nlohmann::json::array();
  for (int c = 0; c < e.num_classes(); ++c) {
    per_class.push_back({{"class", class_names[static_cast<std::size_t>(c)]},
                         {"tp_rate", e.Recall(c)},
                         {"fp_rate", e.FalsePositiveRate(c)},
                         {"precision", e.Precision(c)},
                         {"recall", e.Recall(c)},
                         {"f_measure", e.FMeasure(c)},
                         {"roc_area", e.AreaUnderRoc(c)}});
  }
  const nlohmann::json j = {{"percent_correct", e.PercentCorrect()},
                            {"kappa", e.Kappa()},
                            {"mean_absolute_error", e.MeanAbsoluteError()},
                            {"root_mean_squared_error", e.RootMeanSquaredError()},
                            {"relative_absolute_error", e.RelativeAbsoluteError()},
                            {"root_relative_squared_error", e.RootRelativeSquaredError()},
                            {"weighted_precision", e.WeightedPrecision()},
                            {"weighted_recall", e.WeightedRecall()},
                            {"weighted_f_measure", e.WeightedFMeasure()},
                            {"weighted_auc", e.WeightedAreaUnderRoc()},
                            {"instances", e.total_weight()},
                            {"confusion_matrix", e.confusion()},
                            {"per_class", per_class}};
  return j.dump(2) + "\n";
}

}  // namespace sv
