#pragma once
// Paired t-tests over repeated cross-validation, as Weka's Experimenter does them.

#include <vector>

namespace sv {

struct TTestResult {
  double mean_difference = 0.0;  ///< mean of (a - b)
  double t = 0.0;
  double p_value = 1.0;  ///< two-sided
  int df = 0;
};

/// Corrected resampled t-test (Nadeau and Bengio; Weka's PairedCorrectedTTester):
/// t = mean(d) / sqrt((1/n + test/train) s^2). `test_train_ratio` = sum of test sizes / sum of
/// training sizes (1/9 for 10-fold CV).
TTestResult CorrectedPairedTTest(const std::vector<double>& a, const std::vector<double>& b,
                                 double test_train_ratio);
/// The standard paired t-test: t = mean(d) sqrt(n) / s.
TTestResult PairedTTest(const std::vector<double>& a, const std::vector<double>& b);

/// Regularised incomplete beta function I_x(a, b).
double IncompleteBeta(double a, double b, double x);
/// Two-sided p-value of Student's t with df degrees of freedom.
double StudentTwoSidedP(double t, int df);

}  // namespace sv
