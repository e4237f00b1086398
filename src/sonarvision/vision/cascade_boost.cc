#include "sonarvision/vision/cascade_boost.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "sonarvision/core/parallel.h"

namespace sv {

bool StagesAccept(const std::vector<CascadeStage>& stages, const std::vector<HaarFeature>& features,
                  const IntegralView& v, float inv_nf) {
  for (const CascadeStage& st : stages) {
    float s = 0.f;
    for (const CascadeStump& t : st.stumps) {
      s += FeatureValue(features[static_cast<std::size_t>(t.feature)], v, inv_nf) < t.threshold
               ? t.left
               : t.right;
    }
    if (s < st.threshold - kStageEps) return false;
  }
  return true;
}

namespace {

// The stage's samples: the positives first, then the negatives.
struct StageSamples {
  const std::vector<HaarFeature>& features;
  const std::vector<const HaarSample*>& samples;
  int width = 0;
  int positives = 0;
  int size() const { return static_cast<int>(samples.size()); }
  float Value(std::size_t feature, int i) const {
    const HaarSample& s = *samples[static_cast<std::size_t>(i)];
    return FeatureValue(features[feature], s.View(width), s.inv_nf);
  }
};

// Every feature's values over the samples, binned to 256 levels between their extremes.
struct BinnedFeatures {
  std::vector<std::uint8_t> bins;  // feature-major: n per feature
  std::vector<float> lo, step;
  int n = 0;
  const std::uint8_t* Of(std::size_t f) const {
    return bins.data() + f * static_cast<std::size_t>(n);
  }
  float Threshold(std::size_t f, int bin) const {
    return lo[f] + step[f] * static_cast<float>(bin);
  }
};

BinnedFeatures BinFeatures(const StageSamples& s, int threads) {
  const int n = s.size();
  const std::size_t F = s.features.size();
  BinnedFeatures b;
  b.n = n;
  b.bins.resize(F * static_cast<std::size_t>(n));
  b.lo.resize(F);
  b.step.resize(F);
  ParallelFor(static_cast<int>(F), threads, [&](int fi) {
    const auto f = static_cast<std::size_t>(fi);
    thread_local std::vector<float> v;
    v.resize(static_cast<std::size_t>(n));
    float mn = std::numeric_limits<float>::infinity(), mx = -mn;
    for (int i = 0; i < n; ++i) {
      const float x = s.Value(f, i);
      v[static_cast<std::size_t>(i)] = x;
      mn = std::min(mn, x);
      mx = std::max(mx, x);
    }
    const float st = mx > mn ? (mx - mn) / 256.f : 1.f;
    b.lo[f] = mn;
    b.step[f] = st;
    std::uint8_t* out = b.bins.data() + f * static_cast<std::size_t>(n);
    for (int i = 0; i < n; ++i) {
      out[i] = static_cast<std::uint8_t>(
          std::clamp(static_cast<int>((v[static_cast<std::size_t>(i)] - mn) / st), 0, 255));
    }
  });
  return b;
}

// Weight trimming: the heaviest samples that hold `rate` of the weight, in index order.
std::vector<int> TrimmedSamples(const std::vector<double>& w, double rate) {
  std::vector<int> order(w.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return w[static_cast<std::size_t>(a)] > w[static_cast<std::size_t>(b)];
  });
  std::vector<int> trimmed;
  double acc = 0.0;
  for (int i : order) {
    trimmed.push_back(i);
    acc += w[static_cast<std::size_t>(i)];
    if (acc >= rate) break;
  }
  std::sort(trimmed.begin(), trimmed.end());
  return trimmed;
}

// How good a split is whose leaves hold weights lw, rw and weighted labels ls, rs (higher is
// better). Gentle AdaBoost: the squared error removed; Real and Discrete: from each leaf's
// positive and negative weight.
double SplitScore(BoostType boost, double lw, double ls, double rw, double rs) {
  if (boost == BoostType::kGentle) return ls * ls / lw + rs * rs / rw;
  const double lp = std::max(0.0, (lw + ls) / 2), ln = std::max(0.0, (lw - ls) / 2);
  const double rp = std::max(0.0, (rw + rs) / 2), rn = std::max(0.0, (rw - rs) / 2);
  return boost == BoostType::kReal ? -2.0 * (std::sqrt(lp * ln) + std::sqrt(rp * rn))
                                   : -(std::min(lp, ln) + std::min(rp, rn));
}

struct Split {
  std::size_t feature = 0;
  int bin = 0;
  double score = -std::numeric_limits<double>::infinity();
};

// The best split of one feature's bins over the trimmed samples.
Split BestSplitOf(const std::uint8_t* b, const std::vector<int>& trimmed,
                  const std::vector<double>& w, const std::vector<double>& wy, BoostType boost) {
  std::array<double, 256> hw{}, hs{};
  for (int i : trimmed) {
    hw[b[i]] += w[static_cast<std::size_t>(i)];
    hs[b[i]] += wy[static_cast<std::size_t>(i)];
  }
  double tw = 0, ts = 0;
  for (int k = 0; k < 256; ++k) {
    tw += hw[static_cast<std::size_t>(k)];
    ts += hs[static_cast<std::size_t>(k)];
  }
  Split best;
  double lw = 0, ls = 0;
  for (int k = 1; k < 256; ++k) {
    lw += hw[static_cast<std::size_t>(k - 1)];
    ls += hs[static_cast<std::size_t>(k - 1)];
    const double rw = tw - lw, rs = ts - ls;
    if (lw <= 0 || rw <= 0) continue;
    const double sc = SplitScore(boost, lw, ls, rw, rs);
    if (sc > best.score) {
      best.score = sc;
      best.bin = k;
    }
  }
  return best;
}

// The best split over every feature (the lowest feature index among equals).
Split BestSplit(const BinnedFeatures& binned, const std::vector<int>& trimmed,
                const std::vector<double>& w, const std::vector<double>& wy, BoostType boost,
                int threads) {
  const std::size_t F = binned.lo.size();
  std::vector<Split> best(F);
  ParallelFor(static_cast<int>(F), threads, [&](int f) {
    const auto fi = static_cast<std::size_t>(f);
    best[fi] = BestSplitOf(binned.Of(fi), trimmed, w, wy, boost);
    best[fi].feature = fi;
  });
  std::size_t bf = 0;
  for (std::size_t f = 1; f < F; ++f) {
    if (best[f].score > best[bf].score) bf = f;
  }
  return best[bf];
}

// The leaf values of a stump whose leaves hold weights lw, rw and weighted labels ls, rs.
void SetLeaves(BoostType boost, double lw, double ls, double rw, double rs, CascadeStump* t) {
  if (boost == BoostType::kGentle) {
    t->left = static_cast<float>(lw > 0 ? ls / lw : 0.0);
    t->right = static_cast<float>(rw > 0 ? rs / rw : 0.0);
    return;
  }
  const double lp = std::max(0.0, (lw + ls) / 2), ln = std::max(0.0, (lw - ls) / 2);
  const double rp = std::max(0.0, (rw + rs) / 2), rn = std::max(0.0, (rw - rs) / 2);
  const double eps = 1e-10;
  if (boost == BoostType::kReal) {
    t->left = static_cast<float>(0.5 * std::log((lp + eps) / (ln + eps)));
    t->right = static_cast<float>(0.5 * std::log((rp + eps) / (rn + eps)));
  } else {
    const double err = std::clamp((std::min(lp, ln) + std::min(rp, rn)) / (lw + rw), eps, 1 - eps);
    const double alpha = 0.5 * std::log((1 - err) / err);
    t->left = static_cast<float>(lp >= ln ? alpha : -alpha);
    t->right = static_cast<float>(rp >= rn ? alpha : -alpha);
  }
}

// The boosting state of a stage: labels, weights, stump sums and the chosen feature's exact
// values.
struct StageWeights {
  std::vector<double> y, w, score;
  std::vector<float> exact;
  StageWeights(int np, int nn) {
    const int n = np + nn;
    y.resize(static_cast<std::size_t>(n));
    w.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      y[static_cast<std::size_t>(i)] = i < np ? 1.0 : -1.0;
      w[static_cast<std::size_t>(i)] = i < np ? 0.5 / np : 0.5 / nn;
    }
    score.assign(static_cast<std::size_t>(n), 0.0);
    exact.resize(static_cast<std::size_t>(n));
  }
  std::vector<double> WeightedLabels() const {
    std::vector<double> wy(w.size());
    for (std::size_t i = 0; i < w.size(); ++i) wy[i] = w[i] * y[i];
    return wy;
  }
};

// The stump at `split`, its leaves from the exact feature values over all samples (kept in
// sw->exact).
CascadeStump FitStump(const StageSamples& s, const BinnedFeatures& binned, const Split& split,
                      const std::vector<double>& wy, BoostType boost, StageWeights* sw) {
  CascadeStump t;
  t.feature = static_cast<int>(split.feature);
  t.threshold = binned.Threshold(split.feature, split.bin);
  double lw = 0, ls = 0, rw = 0, rs = 0;
  for (int i = 0; i < s.size(); ++i) {
    const auto ii = static_cast<std::size_t>(i);
    const float x = s.Value(split.feature, i);
    sw->exact[ii] = x;
    if (x < t.threshold) {
      lw += sw->w[ii];
      ls += wy[ii];
    } else {
      rw += sw->w[ii];
      rs += wy[ii];
    }
  }
  SetLeaves(boost, lw, ls, rw, rs, &t);
  return t;
}

// Adds the stump to every sample's sum and reweights (AdaBoost's exp(-y f(x))), normalised.
void Reweight(const CascadeStump& t, StageWeights* sw) {
  double total = 0;
  for (std::size_t i = 0; i < sw->w.size(); ++i) {
    const double fx = sw->exact[i] < t.threshold ? t.left : t.right;
    sw->score[i] += static_cast<float>(fx);
    sw->w[i] *= std::exp(-sw->y[i] * fx);
    total += sw->w[i];
  }
  for (double& x : sw->w) x /= total;
}

// The stage threshold that keeps min_hit_rate of the positives.
float StageThreshold(const std::vector<double>& score, int np, double min_hit_rate) {
  std::vector<float> ps;
  for (int i = 0; i < np; ++i) ps.push_back(static_cast<float>(score[static_cast<std::size_t>(i)]));
  std::sort(ps.begin(), ps.end());
  const int k = std::clamp(static_cast<int>((1.0 - min_hit_rate) * np), 0, np - 1);
  return ps[static_cast<std::size_t>(k)];
}

// The fractions of the positives and of the negatives the stage passes.
void PassRates(const std::vector<double>& score, int np, float threshold, BoostedStage* b) {
  const int n = static_cast<int>(score.size());
  int hits = 0, fas = 0;
  for (int i = 0; i < n; ++i) {
    const bool pass =
        static_cast<float>(score[static_cast<std::size_t>(i)]) >= threshold - kStageEps;
    (i < np ? hits : fas) += pass ? 1 : 0;
  }
  b->hit_rate = double(hits) / np;
  b->false_alarm = double(fas) / (n - np);
}

}  // namespace

BoostedStage BoostStage(const CascadeTrainConfig& cfg, const std::vector<HaarFeature>& features,
                        const std::vector<const HaarSample*>& samples, int positives) {
  const StageSamples s{features, samples, cfg.width, positives};
  const int np = positives;
  StageWeights sw(np, s.size() - np);
  const BinnedFeatures binned = BinFeatures(s, cfg.threads);
  BoostedStage b;
  while (static_cast<int>(b.stage.stumps.size()) < cfg.max_weak_count) {
    const std::vector<int> trimmed = TrimmedSamples(sw.w, cfg.weight_trim_rate);
    const std::vector<double> wy = sw.WeightedLabels();
    const Split split = BestSplit(binned, trimmed, sw.w, wy, cfg.boost, cfg.threads);
    if (!std::isfinite(split.score)) break;  // nothing separates anything
    const CascadeStump t = FitStump(s, binned, split, wy, cfg.boost, &sw);
    b.stage.stumps.push_back(t);
    Reweight(t, &sw);
    b.stage.threshold = StageThreshold(sw.score, np, cfg.min_hit_rate);
    PassRates(sw.score, np, b.stage.threshold, &b);
    if (b.false_alarm <= cfg.max_false_alarm) break;
  }
  return b;
}

}  // namespace sv
