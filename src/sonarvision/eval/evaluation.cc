#include "sonarvision/eval/evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sonarvision/core/error.h"

namespace sv {

Evaluation::Evaluation(int k)
    : k_(k),
      priors_(static_cast<std::size_t>(k), 1.0),
      prior_sum_(k),
      confusion_(static_cast<std::size_t>(k),
                 std::vector<double>(static_cast<std::size_t>(k), 0.0)) {
  if (k < 1) throw InputError("evaluation: need at least one class");
}

void Evaluation::SetPriors(const Dataset& train) {
  std::fill(priors_.begin(), priors_.end(), 1.0);
  prior_sum_ = k_;
  for (std::size_t i = 0; i < train.size(); ++i) {
    const double c = train.ClassValue(i);
    if (Dataset::IsMissing(c)) continue;
    priors_[static_cast<std::size_t>(c)] += train.weights[i];
    prior_sum_ += train.weights[i];
  }
}

void Evaluation::Add(const std::vector<double>& p, int actual, double w) {
  if (static_cast<int>(p.size()) != k_ || actual < 0 || actual >= k_) {
    throw InputError("evaluation: prediction does not match the number of classes");
  }
  // Predicted class: the first with the highest probability.
  int pred = 0;
  for (int c = 1; c < k_; ++c) {
    if (p[static_cast<std::size_t>(c)] > p[static_cast<std::size_t>(pred)]) pred = c;
  }
  confusion_[static_cast<std::size_t>(actual)][static_cast<std::size_t>(pred)] += w;
  total_ += w;
  if (pred == actual) correct_ += w;
  double abs = 0, sq = 0, pabs = 0, psq = 0;
  for (int c = 0; c < k_; ++c) {
    const double y = c == actual ? 1.0 : 0.0;
    const double d = p[static_cast<std::size_t>(c)] - y;
    abs += std::abs(d);
    sq += d * d;
    const double pd = priors_[static_cast<std::size_t>(c)] / prior_sum_ - y;
    pabs += std::abs(pd);
    psq += pd * pd;
  }
  sum_abs_ += w * abs / k_;
  sum_sq_ += w * sq / k_;
  prior_abs_ += w * pabs / k_;
  prior_sq_ += w * psq / k_;
  predictions_.push_back({p, actual, w});
}

void Evaluation::Merge(const Evaluation& o) {
  if (o.k_ != k_) throw InputError("evaluation: cannot merge different class counts");
  for (int a = 0; a < k_; ++a) {
    for (int b = 0; b < k_; ++b) confusion_[a][b] += o.confusion_[a][b];
  }
  total_ += o.total_;
  correct_ += o.correct_;
  sum_abs_ += o.sum_abs_;
  sum_sq_ += o.sum_sq_;
  prior_abs_ += o.prior_abs_;
  prior_sq_ += o.prior_sq_;
  predictions_.insert(predictions_.end(), o.predictions_.begin(), o.predictions_.end());
}

double Evaluation::PercentCorrect() const { return total_ > 0 ? 100.0 * correct_ / total_ : 0.0; }
double Evaluation::MeanAbsoluteError() const { return total_ > 0 ? sum_abs_ / total_ : 0.0; }
double Evaluation::RootMeanSquaredError() const {
  return total_ > 0 ? std::sqrt(sum_sq_ / total_) : 0.0;
}
double Evaluation::RelativeAbsoluteError() const {
  return prior_abs_ > 0 ? 100.0 * sum_abs_ / prior_abs_ : std::numeric_limits<double>::quiet_NaN();
}
double Evaluation::RootRelativeSquaredError() const {
  return prior_sq_ > 0 ? 100.0 * std::sqrt(sum_sq_ / prior_sq_)
                       : std::numeric_limits<double>::quiet_NaN();
}

double Evaluation::Kappa() const {
  std::vector<double> row(static_cast<std::size_t>(k_), 0), col(static_cast<std::size_t>(k_), 0);
  double diag = 0, sum = 0;
  for (int a = 0; a < k_; ++a) {
    for (int b = 0; b < k_; ++b) {
      row[static_cast<std::size_t>(a)] += confusion_[a][b];
      col[static_cast<std::size_t>(b)] += confusion_[a][b];
      sum += confusion_[a][b];
    }
    diag += confusion_[a][a];
  }
  double chance = 0;
  for (int c = 0; c < k_; ++c)
    chance += row[static_cast<std::size_t>(c)] * col[static_cast<std::size_t>(c)];
  chance /= sum * sum;
  diag /= sum;
  return chance < 1 ? (diag - chance) / (1 - chance) : 1.0;
}

double Evaluation::ClassCount(int c) const {
  double n = 0;
  for (int b = 0; b < k_; ++b)
    n += confusion_[static_cast<std::size_t>(c)][static_cast<std::size_t>(b)];
  return n;
}

double Evaluation::Precision(int c) const {
  double tp = confusion_[c][c], all = 0;
  for (int a = 0; a < k_; ++a) all += confusion_[a][c];
  return all > 0 ? tp / all : 0.0;  // Weka 3.6: 0/0 = 0
}
double Evaluation::Recall(int c) const {
  const double n = ClassCount(c);
  return n > 0 ? confusion_[c][c] / n : 0.0;
}
double Evaluation::FalsePositiveRate(int c) const {
  double fp = 0, neg = 0;
  for (int a = 0; a < k_; ++a) {
    if (a == c) continue;
    for (int b = 0; b < k_; ++b) neg += confusion_[a][b];
    fp += confusion_[a][c];
  }
  return neg > 0 ? fp / neg : 0.0;
}
double Evaluation::FMeasure(int c) const {
  const double p = Precision(c), r = Recall(c);
  return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
}

double Evaluation::AreaUnderRoc(int c) const {
  // Mann-Whitney: every (positive, negative) pair, the positive scoring higher counts 1, a tie 1/2.
  std::vector<std::pair<double, const Prediction*>> s;
  double P = 0, N = 0;
  for (const auto& pr : predictions_) {
    s.push_back({pr.p[static_cast<std::size_t>(c)], &pr});
    (pr.actual == c ? P : N) += pr.weight;
  }
  if (P <= 0 || N <= 0) return std::numeric_limits<double>::quiet_NaN();
  std::sort(s.begin(), s.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  double area = 0, neg_below = 0;
  for (std::size_t i = 0; i < s.size();) {
    std::size_t j = i;
    double pos_g = 0, neg_g = 0;
    while (j < s.size() && s[j].first == s[i].first) {
      (s[j].second->actual == c ? pos_g : neg_g) += s[j].second->weight;
      ++j;
    }
    area += pos_g * (neg_below + 0.5 * neg_g);
    neg_below += neg_g;
    i = j;
  }
  return area / (P * N);
}

std::vector<std::pair<double, double>> Evaluation::RocCurve(int c) const {
  std::vector<std::pair<double, const Prediction*>> s;
  double P = 0, N = 0;
  for (const auto& pr : predictions_) {
    s.push_back({pr.p[static_cast<std::size_t>(c)], &pr});
    (pr.actual == c ? P : N) += pr.weight;
  }
  std::sort(s.begin(), s.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::pair<double, double>> pts{{0.0, 0.0}};
  double tp = 0, fp = 0;
  for (std::size_t i = 0; i < s.size();) {
    std::size_t j = i;
    while (j < s.size() && s[j].first == s[i].first) {
      (s[j].second->actual == c ? tp : fp) += s[j].second->weight;
      ++j;
    }
    pts.push_back({N > 0 ? fp / N : 0.0, P > 0 ? tp / P : 0.0});
    i = j;
  }
  return pts;
}

namespace {
template <typename F>
double Weighted(const Evaluation& e, F&& per_class, bool skip_nan) {
  double sum = 0, n = 0;
  for (int c = 0; c < e.num_classes(); ++c) {
    double count = 0;
    for (double v : e.confusion()[static_cast<std::size_t>(c)]) count += v;
    if (count <= 0) continue;
    const double v = per_class(c);
    if (skip_nan && std::isnan(v)) continue;
    sum += v * count;
    n += count;
  }
  return n > 0 ? sum / e.total_weight() : 0.0;
}
}  // namespace

double Evaluation::WeightedFMeasure() const {
  return Weighted(
      *this, [&](int c) { return FMeasure(c); }, false);
}
double Evaluation::WeightedAreaUnderRoc() const {
  return Weighted(
      *this, [&](int c) { return AreaUnderRoc(c); }, true);
}
double Evaluation::WeightedPrecision() const {
  return Weighted(
      *this, [&](int c) { return Precision(c); }, false);
}
double Evaluation::WeightedRecall() const {
  return Weighted(
      *this, [&](int c) { return Recall(c); }, false);
}

}  // namespace sv
