#pragma once
// The report of a cross-validation (`mlp cv`): the pooled evaluation as Weka 3.6's command line
// prints it (the summary of "=== Stratified cross-validation ===", "=== Detailed Accuracy By
// Class ===" and "=== Confusion Matrix ==="), digit for digit, or the same figures as JSON.
//
// @code
//   const Evaluation& e = CrossValidateMlp(d, c, {c.epochs}, 10, 1).at(c.epochs).pooled;
//   std::cout << WekaCvReport(e, d.class_attribute().values);
// @endcode

#include <string>
#include <vector>

#include "sonarvision/eval/evaluation.h"

namespace sv {

/// Weka's text, class_names[c] naming class c; ends with a newline.
std::string WekaCvReport(const Evaluation& e, const std::vector<std::string>& class_names);

/// The same figures as indented JSON (percent_correct, kappa, the errors, the weighted means,
/// instances, confusion_matrix and per_class); ends with a newline.
std::string CvReportJson(const Evaluation& e, const std::vector<std::string>& class_names);

}  // namespace sv
