#pragma once
// What Weka's Evaluation computes for a nominal class: percent correct, the confusion matrix,
// MAE / RMSE over the whole probability vector and their relative forms against the
// Laplace-smoothed training priors, kappa, per-class and weighted precision, recall,
// F-measure (0/0 = 0, as Weka 3.6) and ROC area (Mann-Whitney, ties counted 1/2).

#include <string>
#include <vector>

#include "sonarvision/core/dataset.h"

namespace sv {

class Evaluation {
 public:
  explicit Evaluation(int num_classes);
  /// The priors for the predictions that follow: 1 + the class weights of `train`.
  void SetPriors(const Dataset& train);
  /// One prediction: the distribution, the true class and the instance's weight.
  void Add(const std::vector<double>& distribution, int actual, double weight = 1.0);
  /// Everything of another evaluation (pooled cross-validation).
  void Merge(const Evaluation& other);

  double total_weight() const { return total_; }
  double PercentCorrect() const;
  double MeanAbsoluteError() const;
  double RootMeanSquaredError() const;
  double RelativeAbsoluteError() const;     ///< percent
  double RootRelativeSquaredError() const;  ///< percent
  double Kappa() const;
  double Precision(int c) const;
  double Recall(int c) const;  ///< = true-positive rate
  double FalsePositiveRate(int c) const;
  double FMeasure(int c) const;
  double AreaUnderRoc(int c) const;  ///< NaN when class c or its complement is absent
  double WeightedFMeasure() const;
  double WeightedAreaUnderRoc() const;
  double WeightedPrecision() const;
  double WeightedRecall() const;
  /// confusion()[actual][predicted], weights.
  const std::vector<std::vector<double>>& confusion() const { return confusion_; }
  /// ROC points (false-positive rate, true-positive rate) for class c, from (0,0) to (1,1).
  std::vector<std::pair<double, double>> RocCurve(int c) const;
  int num_classes() const { return k_; }

 private:
  struct Prediction {
    std::vector<double> p;
    int actual;
    double weight;
  };
  double ClassCount(int c) const;
  int k_;
  std::vector<double> priors_;
  double prior_sum_ = 0.0;
  std::vector<Prediction> predictions_;
  std::vector<std::vector<double>> confusion_;
  double total_ = 0, correct_ = 0, sum_abs_ = 0, sum_sq_ = 0, prior_abs_ = 0, prior_sq_ = 0;
};

}  // namespace sv
