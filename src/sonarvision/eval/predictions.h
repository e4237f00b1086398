#pragma once
// A trained network applied to every row of a data file (`mlp predict`): each row's class
// distribution and, for a nominal class, the predicted class and how many labelled rows it
// gets right; printed as JSON or as one JSON line per row.

#include <optional>
#include <string>
#include <vector>

#include "sonarvision/core/dataset.h"
#include "sonarvision/nn/mlp.h"

namespace sv {

struct RowPrediction {
  std::size_t row = 0;
  std::vector<double> distribution;      ///< Mlp::Distribution of the row
  std::optional<std::string> predicted;  ///< the most probable class (nominal class only)
};

struct Predictions {
  std::vector<RowPrediction> rows;
  int correct = 0;   ///< labelled rows predicted right
  int labelled = 0;  ///< rows with a class value (nominal class only)
};

/// Predicts every row of `data` (the training header) with `net`.
Predictions PredictRows(const Mlp& net, const Dataset& data);

/// {"predictions": [...], "correct": C, "labelled": N}, indented; ends with a newline.
std::string PredictionsJson(const Predictions& p);
/// One compact JSON object per row, then "C of N correct" when rows were labelled.
std::string PredictionsText(const Predictions& p);

}  // namespace sv
