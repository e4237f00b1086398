#include "sonarvision/eval/stats.h"

#include <cmath>
#include <limits>

#include "sonarvision/core/error.h"

namespace sv {
namespace {
// Continued fraction for the incomplete beta (modified Lentz).
double BetaContinuedFraction(double a, double b, double x) {
  const double tiny = 1e-300, eps = 1e-16;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < eps) break;
  }
  return h;
}

TTestResult Finish(double mean, double t, int n, bool all_zero, bool zero_sd) {
  TTestResult r;
  r.mean_difference = mean;
  r.df = n - 1;
  if (zero_sd) {
    r.t = all_zero ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), mean);
    r.p_value = all_zero ? 1.0 : 0.0;
    return r;
  }
  r.t = t;
  r.p_value = StudentTwoSidedP(t, r.df);
  return r;
}

void Differences(const std::vector<double>& a, const std::vector<double>& b, double* mean,
                 double* var, bool* all_zero) {
  if (a.size() != b.size() || a.size() < 2) {
    throw InputError("t-test: need two paired samples of the same size, at least 2");
  }
  const double n = static_cast<double>(a.size());
  double s = 0, s2 = 0;
  *all_zero = true;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = a[i] - b[i];
    s += d;
    if (d != 0) *all_zero = false;
  }
  *mean = s / n;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = a[i] - b[i] - *mean;
    s2 += d * d;
  }
  *var = s2 / (n - 1);
}
}  // namespace

double IncompleteBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double lbeta = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b);
  const double front = std::exp(lbeta + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

double StudentTwoSidedP(double t, int df) {
  if (!std::isfinite(t)) return 0.0;
  const double v = df;
  return IncompleteBeta(v / 2.0, 0.5, v / (v + t * t));
}

TTestResult CorrectedPairedTTest(const std::vector<double>& a, const std::vector<double>& b,
                                 double ratio) {
  double mean, var;
  bool zero;
  Differences(a, b, &mean, &var, &zero);
  const int n = static_cast<int>(a.size());
  const double t = mean / std::sqrt((1.0 / n + ratio) * var);
  return Finish(mean, t, n, zero, var == 0.0);
}

TTestResult PairedTTest(const std::vector<double>& a, const std::vector<double>& b) {
  double mean, var;
  bool zero;
  Differences(a, b, &mean, &var, &zero);
  const int n = static_cast<int>(a.size());
  const double t = mean * std::sqrt(static_cast<double>(n)) / std::sqrt(var);
  return Finish(mean, t, n, zero, var == 0.0);
}

}  // namespace sv
