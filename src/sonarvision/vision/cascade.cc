#include "sonarvision/vision/cascade.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <thread>

#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/core/rng.h"

namespace sv {

std::vector<HaarFeature> TiltedHaarFeatures(int W, int H) {
  std::vector<HaarFeature> out;
  auto add = [&](std::initializer_list<HaarRect> rs) {
    HaarFeature f;
    f.count = 0;
    f.tilted = true;
    for (const HaarRect& r : rs) {
      // The four corners the detector reads: (x, y), (x - h, y + h), (x + w, y + w) and
      // (x + w - h, y + w + h) must lie in the window's tilted integral image.
      if (r.x - r.h < 0 || r.x + r.w > W || r.y + r.w + r.h > H) return;
      f.rects[static_cast<std::size_t>(f.count++)] = r;
    }
    out.push_back(f);
  };
  for (int x = 0; x < W; ++x) {
    for (int y = 0; y < H; ++y) {
      for (int dx = 1; dx <= W; ++dx) {
        for (int dy = 1; dy <= H; ++dy) {
          add({{x, y, dx * 2, dy, -1.f}, {x, y, dx, dy, 2.f}});
          add({{x, y, dx, dy * 2, -1.f}, {x, y, dx, dy, 2.f}});
          add({{x, y, dx * 3, dy, -1.f}, {x + dx, y + dx, dx, dy, 3.f}});
          add({{x, y, dx, dy * 3, -1.f}, {x - dy, y + dy, dx, dy, 3.f}});
        }
      }
    }
  }
  return out;
}

std::vector<HaarFeature> BasicHaarFeatures(int W, int H) {
  std::vector<HaarFeature> out;
  auto add = [&](std::initializer_list<HaarRect> rs) {
    HaarFeature f;
    f.count = 0;
    for (const HaarRect& r : rs) f.rects[static_cast<std::size_t>(f.count++)] = r;
    out.push_back(f);
  };
  for (int x = 0; x < W; ++x) {
    for (int y = 0; y < H; ++y) {
      for (int dx = 1; dx <= W; ++dx) {
        for (int dy = 1; dy <= H; ++dy) {
          if (x + dx * 2 <= W && y + dy <= H)
            add({{x, y, dx * 2, dy, -1.f}, {x + dx, y, dx, dy, 2.f}});
          if (x + dx <= W && y + dy * 2 <= H)
            add({{x, y, dx, dy * 2, -1.f}, {x, y + dy, dx, dy, 2.f}});
          if (x + dx * 3 <= W && y + dy <= H)
            add({{x, y, dx * 3, dy, -1.f}, {x + dx, y, dx, dy, 3.f}});
          if (x + dx <= W && y + dy * 3 <= H)
            add({{x, y, dx, dy * 3, -1.f}, {x, y + dy, dx, dy, 3.f}});
          if (x + dx * 2 <= W && y + dy * 2 <= H)
            add({{x, y, dx * 2, dy * 2, -1.f}, {x, y, dx, dy, 2.f}, {x + dx, y + dy, dx, dy, 2.f}});
        }
      }
    }
  }
  return out;
}

const char* ToString(BoostType b) {
  switch (b) {
    case BoostType::kGentle:
      return "GAB";
    case BoostType::kReal:
      return "RAB";
    case BoostType::kDiscrete:
      return "DAB";
  }
  return "?";
}

void CascadeTrainConfig::Validate() const {
  auto bad = [](const std::string& f, const std::string& rule) {
    throw InputError("cascade: " + f + ": " + rule);
  };
  if (width < 4 || height < 4 || width > 64 || height > 64) bad("window", "each side in [4, 64]");
  if (stages < 1 || stages > 100) bad("stages", "must be in [1, 100]");
  if (!(min_hit_rate > 0 && min_hit_rate <= 1)) bad("min_hit_rate", "must be in (0, 1]");
  if (!(max_false_alarm > 0 && max_false_alarm < 1)) bad("max_false_alarm", "must be in (0, 1)");
  if (!(weight_trim_rate > 0 && weight_trim_rate <= 1))
    bad("weight_trim_rate", "must be in (0, 1]");
  if (max_weak_count < 1 || max_weak_count > 10000) bad("max_weak_count", "must be in [1, 10000]");
  if (max_negatives < 0) bad("max_negatives", "must be >= 0");
  if (threads < 1 || threads > 64) bad("threads", "must be in [1, 64]");
  if (!(negative_step > 0 && negative_step <= 1)) bad("negative_step", "must be in (0, 1]");
  if (!(negative_scale_step > 1.01 && negative_scale_step <= 4))
    bad("negative_scale_step", "must be in (1.01, 4]");
}

namespace {

constexpr double kStageEps = 1e-5;  // the detector compares sum >= threshold - 1e-5

// A view of an integral image: sums of pixels in rectangles of a window at (x0, y0).
struct IntegralView {
  const int* sum = nullptr;
  int stride = 0;  // ints per row
  int x0 = 0, y0 = 0;
  const int* tilted = nullptr;  // the tilted integral, same layout
  int Rect(int x, int y, int w, int h) const {
    const int* p = sum + static_cast<std::ptrdiff_t>(y0 + y) * stride + (x0 + x);
    const int* q = p + static_cast<std::ptrdiff_t>(h) * stride;
    return p[0] - p[w] - q[0] + q[w];
  }
  int TiltedRect(int x, int y, int w, int h) const {
    auto at = [&](int xx, int yy) {
      return tilted[static_cast<std::ptrdiff_t>(y0 + yy) * stride + (x0 + xx)];
    };
    return at(x, y) - at(x - h, y + h) - at(x + w, y + w) + at(x + w - h, y + w + h);
  }
};

float FeatureValue(const HaarFeature& f, const IntegralView& v, float inv_nf) {
  float s = 0.f;
  for (int k = 0; k < f.count; ++k) {
    const HaarRect& r = f.rects[static_cast<std::size_t>(k)];
    const int sum = f.tilted ? v.TiltedRect(r.x, r.y, r.w, r.h) : v.Rect(r.x, r.y, r.w, r.h);
    s += r.weight * static_cast<float>(sum);
  }
  return s * inv_nf;
}

// 1 / sqrt(A * sqsum - sum^2) over the window's inner rectangle, and whether the detector
// would evaluate the window at all (standard deviation above 10 grey levels).
bool NormFactor(const IntegralView& s, const double* sq, int sq_stride, int W, int H,
                float* inv_nf) {
  const int area = (W - 2) * (H - 2);
  const double sum = s.Rect(1, 1, W - 2, H - 2);
  const double* p = sq + static_cast<std::ptrdiff_t>(s.y0 + 1) * sq_stride + (s.x0 + 1);
  const double* q = p + static_cast<std::ptrdiff_t>(H - 2) * sq_stride;
  const double sqsum = p[0] - p[W - 2] - q[0] + q[W - 2];
  const double nf = area * sqsum - sum * sum;
  if (!(nf > 0)) {
    *inv_nf = 1.f;
    return false;
  }
  *inv_nf = static_cast<float>(1.0 / std::sqrt(nf));
  return area * *inv_nf < 0.1;
}

struct Stump {
  int feature = 0;
  float threshold = 0.f;
  float left = 0.f, right = 0.f;
};
struct Stage {
  std::vector<Stump> stumps;
  float threshold = 0.f;
};

// A training sample: its own integral image and norm factor.
struct Sample {
  std::vector<int> sum, tilted;  // (W + 1) x (H + 1) each
  float inv_nf = 1.f;
  IntegralView View(int W) const { return {sum.data(), W + 1, 0, 0, tilted.data()}; }
};

Sample MakeSample(const cv::Mat& win, int W, int H) {
  cv::Mat s, sq, t;
  cv::integral(win, s, sq, t, CV_32S, CV_64F);
  Sample out;
  out.sum.assign(s.ptr<int>(), s.ptr<int>() + s.total());
  out.tilted.assign(t.ptr<int>(), t.ptr<int>() + t.total());
  const IntegralView v{out.sum.data(), W + 1, 0, 0};
  NormFactor(v, sq.ptr<double>(), W + 1, W, H, &out.inv_nf);
  return out;
}

}  // namespace

float HaarFeatureValue(const HaarFeature& f, const cv::Mat& window) {
  if (window.type() != CV_8UC1 || window.cols < 4 || window.rows < 4)
    throw InputError("HaarFeatureValue: need an 8-bit grey window");
  const Sample s = MakeSample(window, window.cols, window.rows);
  return FeatureValue(f, s.View(window.cols), s.inv_nf);
}

namespace {

template <typename F>
void ParallelFor(int n, int threads, F&& f) {
  std::atomic<int> next{0};
  constexpr int kChunk = 256;
  auto work = [&] {
    for (int b = next.fetch_add(kChunk); b < n; b = next.fetch_add(kChunk)) {
      const int e = std::min(n, b + kChunk);
      for (int i = b; i < e; ++i) f(i);
    }
  };
  std::vector<std::thread> ts;
  for (int t = 1; t < threads; ++t) ts.emplace_back(work);
  work();
  for (auto& t : ts) t.join();
}

}  // namespace

struct CascadeTrainer::Impl {
  CascadeTrainConfig cfg;
  std::vector<HaarFeature> features;
  std::vector<Sample> positives;
  std::vector<cv::Mat> negatives;  // equalised grey backgrounds
  std::vector<std::size_t> neg_order;
  std::vector<Stage> stages;
  // Negative-mining cursor: image (in neg_order), scale, window position.
  std::size_t cur_image = 0;
  int cur_scale = 0, cur_x = 0, cur_y = 0;
  std::uint64_t windows_tried = 0;
  // The current image at the current scale.
  cv::Mat cur_img, cur_sum, cur_sq, cur_tilted;
  bool cur_valid = false;

  bool Accepts(const IntegralView& v, float inv_nf) const {
    for (const Stage& st : stages) {
      float s = 0.f;
      for (const Stump& t : st.stumps) {
        s += FeatureValue(features[static_cast<std::size_t>(t.feature)], v, inv_nf) < t.threshold
                 ? t.left
                 : t.right;
      }
      if (s < st.threshold - kStageEps) return false;
    }
    return true;
  }
  bool Accepts(const Sample& s) const { return Accepts(s.View(cfg.width), s.inv_nf); }

  // Loads the cursor's image at its scale; false when the scale is past the last.
  bool LoadScale() {
    const cv::Mat& img = negatives[neg_order[cur_image]];
    const double f = std::pow(1.0 / cfg.negative_scale_step, cur_scale);
    const int w = static_cast<int>(std::lround(img.cols * f)),
              h = static_cast<int>(std::lround(img.rows * f));
    if (w < cfg.width || h < cfg.height) return false;
    cv::Mat scaled;
    if (cur_scale == 0) {
      scaled = img;
    } else {
      cv::resize(img, scaled, {w, h}, 0, 0, cv::INTER_AREA);
    }
    cur_img = scaled;
    cv::integral(scaled, cur_sum, cur_sq, cur_tilted, CV_32S, CV_64F);
    cur_valid = true;
    return true;
  }

  // The next window the current cascade accepts, or false once the images moved through
  // since `images_left` was set are all used up (no window is taken twice in a stage).
  std::size_t images_left = 0;
  bool NextNegative(Sample* out) {
    const int W = cfg.width, H = cfg.height;
    while (true) {
      if (!cur_valid && !LoadScale()) {
        // Past the smallest scale: the next image.
        cur_image = (cur_image + 1) % negatives.size();
        cur_scale = cur_x = cur_y = 0;
        if (images_left == 0) return false;
        --images_left;
        continue;
      }
      const int iw = cur_sum.cols - 1, ih = cur_sum.rows - 1;
      const int step_x = std::max(1, static_cast<int>(std::lround(W * cfg.negative_step)));
      const int step_y = std::max(1, static_cast<int>(std::lround(H * cfg.negative_step)));
      while (cur_y + H <= ih) {
        while (cur_x + W <= iw) {
          const IntegralView v{cur_sum.ptr<int>(), cur_sum.cols, cur_x, cur_y,
                               cur_tilted.ptr<int>()};
          float inv_nf;
          const bool evaluated = NormFactor(v, cur_sq.ptr<double>(), cur_sq.cols, W, H, &inv_nf);
          const int x = cur_x, y = cur_y;
          cur_x += step_x;
          if (!evaluated) continue;  // the detector skips flat windows
          ++windows_tried;
          if (!Accepts(v, inv_nf)) continue;
          *out = MakeSample(cur_img(cv::Rect(x, y, W, H)), W, H);
          out->inv_nf = inv_nf;
          return true;
        }
        cur_x = 0;
        cur_y += step_y;
      }
      cur_valid = false;
      cur_x = cur_y = 0;
      ++cur_scale;
    }
  }

  StageReport TrainStage(int index, std::vector<Sample>* negs_out, double* acceptance,
                         bool* exhausted) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<const Sample*> pos;
    for (const Sample& s : positives) {
      if (Accepts(s)) pos.push_back(&s);
    }
    const int want = cfg.max_negatives > 0 ? cfg.max_negatives : static_cast<int>(pos.size());
    std::vector<Sample>& negs = *negs_out;
    negs.clear();
    const std::uint64_t tried0 = windows_tried;
    Sample s;
    *exhausted = false;
    images_left = negatives.size();
    while (static_cast<int>(negs.size()) < want) {
      if (!NextNegative(&s)) {
        *exhausted = true;
        break;
      }
      negs.push_back(s);
    }
    const std::uint64_t tried = windows_tried - tried0;
    *acceptance = tried ? double(negs.size()) / double(tried) : 0.0;
    StageReport rep;
    rep.stage = index;
    rep.positives = static_cast<int>(pos.size());
    rep.negatives = static_cast<int>(negs.size());
    rep.negative_acceptance = *acceptance;
    if (pos.empty() || negs.empty()) return rep;
    const int np = static_cast<int>(pos.size()), nn = static_cast<int>(negs.size());
    const int n = np + nn;
    auto sample = [&](int i) -> const Sample& {
      return i < np ? *pos[static_cast<std::size_t>(i)] : negs[static_cast<std::size_t>(i - np)];
    };
    std::vector<double> y(static_cast<std::size_t>(n)), w(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      y[static_cast<std::size_t>(i)] = i < np ? 1.0 : -1.0;
      w[static_cast<std::size_t>(i)] = i < np ? 0.5 / np : 0.5 / nn;
    }
    // Every feature's values, binned to 256 levels.
    const std::size_t F = features.size();
    std::vector<std::uint8_t> bins(F * static_cast<std::size_t>(n));
    std::vector<float> lo(F), step(F);
    ParallelFor(static_cast<int>(F), cfg.threads, [&](int f) {
      thread_local std::vector<float> v;
      v.resize(static_cast<std::size_t>(n));
      float mn = std::numeric_limits<float>::infinity(), mx = -mn;
      for (int i = 0; i < n; ++i) {
        const Sample& sm = sample(i);
        const float x =
            FeatureValue(features[static_cast<std::size_t>(f)], sm.View(cfg.width), sm.inv_nf);
        v[static_cast<std::size_t>(i)] = x;
        mn = std::min(mn, x);
        mx = std::max(mx, x);
      }
      const float st = mx > mn ? (mx - mn) / 256.f : 1.f;
      lo[static_cast<std::size_t>(f)] = mn;
      step[static_cast<std::size_t>(f)] = st;
      std::uint8_t* b = bins.data() + static_cast<std::size_t>(f) * static_cast<std::size_t>(n);
      for (int i = 0; i < n; ++i) {
        b[i] = static_cast<std::uint8_t>(
            std::clamp(static_cast<int>((v[static_cast<std::size_t>(i)] - mn) / st), 0, 255));
      }
    });
    Stage stage;
    std::vector<double> score(static_cast<std::size_t>(n), 0.0);
    std::vector<float> exact(static_cast<std::size_t>(n));
    while (static_cast<int>(stage.stumps.size()) < cfg.max_weak_count) {
      // Weight trimming: the heaviest samples that hold weight_trim_rate of the weight.
      std::vector<int> order(static_cast<std::size_t>(n));
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return w[static_cast<std::size_t>(a)] > w[static_cast<std::size_t>(b)];
      });
      std::vector<int> trimmed;
      double acc = 0.0;
      for (int i : order) {
        trimmed.push_back(i);
        acc += w[static_cast<std::size_t>(i)];
        if (acc >= cfg.weight_trim_rate) break;
      }
      std::sort(trimmed.begin(), trimmed.end());
      std::vector<double> wy(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i)
        wy[static_cast<std::size_t>(i)] =
            w[static_cast<std::size_t>(i)] * y[static_cast<std::size_t>(i)];
      // The best split of every feature (Gentle AdaBoost: the stump whose leaf means reduce
      // the weighted squared error most).
      std::vector<double> best_score(F, -std::numeric_limits<double>::infinity());
      std::vector<int> best_bin(F, 0);
      ParallelFor(static_cast<int>(F), cfg.threads, [&](int f) {
        std::array<double, 256> hw{}, hs{};
        const std::uint8_t* b =
            bins.data() + static_cast<std::size_t>(f) * static_cast<std::size_t>(n);
        for (int i : trimmed) {
          hw[b[i]] += w[static_cast<std::size_t>(i)];
          hs[b[i]] += wy[static_cast<std::size_t>(i)];
        }
        double tw = 0, ts = 0;
        for (int k = 0; k < 256; ++k) {
          tw += hw[static_cast<std::size_t>(k)];
          ts += hs[static_cast<std::size_t>(k)];
        }
        double lw = 0, ls = 0, bs = -std::numeric_limits<double>::infinity();
        int bb = 0;
        for (int k = 1; k < 256; ++k) {
          lw += hw[static_cast<std::size_t>(k - 1)];
          ls += hs[static_cast<std::size_t>(k - 1)];
          const double rw = tw - lw, rs = ts - ls;
          if (lw <= 0 || rw <= 0) continue;
          double sc;
          if (cfg.boost == BoostType::kGentle) {
            sc = ls * ls / lw + rs * rs / rw;  // the squared error removed
          } else {
            // Each leaf's positive and negative weight.
            const double lp = std::max(0.0, (lw + ls) / 2), ln = std::max(0.0, (lw - ls) / 2);
            const double rp = std::max(0.0, (rw + rs) / 2), rn = std::max(0.0, (rw - rs) / 2);
            sc = cfg.boost == BoostType::kReal ? -2.0 * (std::sqrt(lp * ln) + std::sqrt(rp * rn))
                                               : -(std::min(lp, ln) + std::min(rp, rn));
          }
          if (sc > bs) {
            bs = sc;
            bb = k;
          }
        }
        best_score[static_cast<std::size_t>(f)] = bs;
        best_bin[static_cast<std::size_t>(f)] = bb;
      });
      std::size_t bf = 0;
      for (std::size_t f = 1; f < F; ++f) {
        if (best_score[f] > best_score[bf]) bf = f;
      }
      if (!std::isfinite(best_score[bf])) break;  // nothing separates anything
      Stump t;
      t.feature = static_cast<int>(bf);
      t.threshold = lo[bf] + step[bf] * static_cast<float>(best_bin[bf]);
      // Leaves from the exact values over all samples.
      double lw = 0, ls = 0, rw = 0, rs = 0;
      for (int i = 0; i < n; ++i) {
        const Sample& sm = sample(i);
        const float x = FeatureValue(features[bf], sm.View(cfg.width), sm.inv_nf);
        exact[static_cast<std::size_t>(i)] = x;
        if (x < t.threshold) {
          lw += w[static_cast<std::size_t>(i)];
          ls += wy[static_cast<std::size_t>(i)];
        } else {
          rw += w[static_cast<std::size_t>(i)];
          rs += wy[static_cast<std::size_t>(i)];
        }
      }
      if (cfg.boost == BoostType::kGentle) {
        t.left = static_cast<float>(lw > 0 ? ls / lw : 0.0);
        t.right = static_cast<float>(rw > 0 ? rs / rw : 0.0);
      } else {
        const double lp = std::max(0.0, (lw + ls) / 2), ln = std::max(0.0, (lw - ls) / 2);
        const double rp = std::max(0.0, (rw + rs) / 2), rn = std::max(0.0, (rw - rs) / 2);
        const double eps = 1e-10;
        if (cfg.boost == BoostType::kReal) {
          t.left = static_cast<float>(0.5 * std::log((lp + eps) / (ln + eps)));
          t.right = static_cast<float>(0.5 * std::log((rp + eps) / (rn + eps)));
        } else {
          const double err =
              std::clamp((std::min(lp, ln) + std::min(rp, rn)) / (lw + rw), eps, 1 - eps);
          const double alpha = 0.5 * std::log((1 - err) / err);
          t.left = static_cast<float>(lp >= ln ? alpha : -alpha);
          t.right = static_cast<float>(rp >= rn ? alpha : -alpha);
        }
      }
      stage.stumps.push_back(t);
      double total = 0;
      for (int i = 0; i < n; ++i) {
        const double fx = exact[static_cast<std::size_t>(i)] < t.threshold ? t.left : t.right;
        score[static_cast<std::size_t>(i)] += static_cast<float>(fx);
        w[static_cast<std::size_t>(i)] *= std::exp(-y[static_cast<std::size_t>(i)] * fx);
        total += w[static_cast<std::size_t>(i)];
      }
      for (double& x : w) x /= total;
      // The stage threshold that keeps min_hit_rate of the positives.
      std::vector<float> ps;
      for (int i = 0; i < np; ++i)
        ps.push_back(static_cast<float>(score[static_cast<std::size_t>(i)]));
      std::sort(ps.begin(), ps.end());
      const int k = std::clamp(static_cast<int>((1.0 - cfg.min_hit_rate) * np), 0, np - 1);
      stage.threshold = ps[static_cast<std::size_t>(k)];
      int hits = 0, fas = 0;
      for (int i = 0; i < n; ++i) {
        const bool pass =
            static_cast<float>(score[static_cast<std::size_t>(i)]) >= stage.threshold - kStageEps;
        (i < np ? hits : fas) += pass ? 1 : 0;
      }
      rep.hit_rate = double(hits) / np;
      rep.false_alarm = double(fas) / nn;
      if (rep.false_alarm <= cfg.max_false_alarm) break;
    }
    rep.weak_count = static_cast<int>(stage.stumps.size());
    stages.push_back(std::move(stage));
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return rep;
  }

  std::string Xml() const {
    // The features the stumps use, renumbered.
    std::vector<int> used;
    for (const Stage& st : stages)
      for (const Stump& t : st.stumps) used.push_back(t.feature);
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    auto index_of = [&](int f) {
      return static_cast<int>(std::lower_bound(used.begin(), used.end(), f) - used.begin());
    };
    cv::FileStorage fs(".xml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    fs << "cascade"
       << "{";
    fs << "stageType"
       << "BOOST"
       << "featureType"
       << "HAAR";
    fs << "height" << cfg.height << "width" << cfg.width;
    fs << "stageParams"
       << "{"
       << "boostType"
       << "GAB"
       << "minHitRate" << cfg.min_hit_rate << "maxFalseAlarm" << cfg.max_false_alarm
       << "weightTrimRate" << cfg.weight_trim_rate << "maxDepth" << 1 << "maxWeakCount"
       << cfg.max_weak_count << "}";
    fs << "featureParams"
       << "{"
       << "maxCatCount" << 0 << "featSize" << 1 << "mode" << (cfg.extended ? "ALL" : "BASIC")
       << "}";
    fs << "stageNum" << static_cast<int>(stages.size());
    fs << "stages"
       << "[";
    for (const Stage& st : stages) {
      fs << "{"
         << "maxWeakCount" << static_cast<int>(st.stumps.size()) << "stageThreshold" << st.threshold
         << "weakClassifiers"
         << "[";
      for (const Stump& t : st.stumps) {
        fs << "{"
           << "internalNodes"
           << "[:" << 0 << -1 << index_of(t.feature) << t.threshold << "]"
           << "leafValues"
           << "[:" << t.left << t.right << "]"
           << "}";
      }
      fs << "]"
         << "}";
    }
    fs << "]";
    fs << "features"
       << "[";
    for (int f : used) {
      const HaarFeature& hf = features[static_cast<std::size_t>(f)];
      fs << "{"
         << "rects"
         << "[";
      for (int k = 0; k < hf.count; ++k) {
        const HaarRect& r = hf.rects[static_cast<std::size_t>(k)];
        fs << "[:" << r.x << r.y << r.w << r.h << r.weight << "]";
      }
      fs << "]"
         << "tilted" << 0 << "}";
    }
    fs << "]";
    fs << "}";
    return fs.releaseAndGetString();
  }

  void LoadStages(const std::filesystem::path& xml) {
    cv::FileStorage fs(xml.string(), cv::FileStorage::READ);
    const cv::FileNode root = fs["cascade"];
    if (root.empty()) throw InputError(xml.string() + ": not a cascade file");
    if (static_cast<int>(root["width"]) != cfg.width ||
        static_cast<int>(root["height"]) != cfg.height)
      throw InputError(xml.string() + ": its window is not " + std::to_string(cfg.width) + "x" +
                       std::to_string(cfg.height));
    // Map the stored features back to ours by their rectangles.
    std::vector<int> feature_ids;
    for (const cv::FileNode& fn : root["features"]) {
      HaarFeature hf;
      hf.count = 0;
      hf.tilted = !fn["tilted"].empty() && static_cast<int>(fn["tilted"]) != 0;
      for (const cv::FileNode& r : fn["rects"]) {
        std::vector<float> v;
        r >> v;
        if (v.size() != 5 || hf.count >= 3) throw InputError(xml.string() + ": bad feature rect");
        hf.rects[static_cast<std::size_t>(hf.count++)] = {int(v[0]), int(v[1]), int(v[2]),
                                                          int(v[3]), v[4]};
      }
      int found = -1;
      for (std::size_t i = 0; i < features.size() && found < 0; ++i) {
        const HaarFeature& g = features[i];
        if (g.count != hf.count || g.tilted != hf.tilted) continue;
        bool same = true;
        for (int k = 0; k < g.count; ++k) {
          const HaarRect &a = g.rects[static_cast<std::size_t>(k)],
                         &b = hf.rects[static_cast<std::size_t>(k)];
          same =
              same && a.x == b.x && a.y == b.y && a.w == b.w && a.h == b.h && a.weight == b.weight;
        }
        if (same) found = static_cast<int>(i);
      }
      if (found < 0) throw InputError(xml.string() + ": a feature outside the basic set");
      feature_ids.push_back(found);
    }
    stages.clear();
    for (const cv::FileNode& sn : root["stages"]) {
      Stage st;
      st.threshold = static_cast<float>(sn["stageThreshold"]);
      for (const cv::FileNode& wn : sn["weakClassifiers"]) {
        std::vector<float> nodes, leaves;
        wn["internalNodes"] >> nodes;
        wn["leafValues"] >> leaves;
        if (nodes.size() != 4 || leaves.size() != 2)
          throw InputError(xml.string() + ": only stumps can be resumed");
        const int idx = static_cast<int>(nodes[2]);
        if (idx < 0 || idx >= static_cast<int>(feature_ids.size()))
          throw InputError(xml.string() + ": feature index out of range");
        st.stumps.push_back(
            {feature_ids[static_cast<std::size_t>(idx)], nodes[3], leaves[0], leaves[1]});
      }
      stages.push_back(std::move(st));
    }
  }
};

CascadeTrainer::CascadeTrainer(CascadeTrainConfig config, std::vector<cv::Mat> positives,
                               std::vector<cv::Mat> negatives)
    : impl_(std::make_unique<Impl>()) {
  config.Validate();
  impl_->cfg = config;
  impl_->features = BasicHaarFeatures(config.width, config.height);
  if (config.extended) {
    const auto t = TiltedHaarFeatures(config.width, config.height);
    impl_->features.insert(impl_->features.end(), t.begin(), t.end());
  }
  if (positives.empty()) throw InputError("cascade: no positive samples");
  if (negatives.empty()) throw InputError("cascade: no negative images");
  for (std::size_t i = 0; i < positives.size(); ++i) {
    const cv::Mat& p = positives[i];
    if (p.type() != CV_8UC1 || p.cols != config.width || p.rows != config.height) {
      throw InputError("cascade: positive sample " + std::to_string(i) + " is not " +
                       std::to_string(config.width) + "x" + std::to_string(config.height) +
                       " 8-bit grey");
    }
    impl_->positives.push_back(MakeSample(p, config.width, config.height));
  }
  for (std::size_t i = 0; i < negatives.size(); ++i) {
    const cv::Mat& n = negatives[i];
    if (n.type() != CV_8UC1 || n.cols < config.width || n.rows < config.height)
      throw InputError("cascade: negative image " + std::to_string(i) +
                       " is not 8-bit grey at least the window's size");
    impl_->negatives.push_back(n);
  }
  impl_->neg_order.resize(impl_->negatives.size());
  std::iota(impl_->neg_order.begin(), impl_->neg_order.end(), 0);
  Rng rng(config.seed);
  for (std::size_t i = impl_->neg_order.size(); i > 1; --i) {
    std::swap(impl_->neg_order[i - 1], impl_->neg_order[rng.UniformInt(i)]);
  }
}

CascadeTrainer::~CascadeTrainer() = default;

std::size_t CascadeTrainer::feature_count() const { return impl_->features.size(); }

TrainSummary CascadeTrainer::Train(const std::filesystem::path& out, bool resume,
                                   const std::function<void(const StageReport&)>& on_stage) {
  Impl& m = *impl_;
  const std::filesystem::path state = out.string() + ".state.json";
  TrainSummary sum;
  if (resume && std::filesystem::exists(out) && std::filesystem::exists(state)) {
    m.LoadStages(out);
    std::ifstream in(state);
    nlohmann::json j;
    try {
      in >> j;
      m.cur_image = j.at("cursor").at("image").get<std::size_t>() % m.negatives.size();
      m.cur_scale = j.at("cursor").at("scale").get<int>();
      m.cur_x = j.at("cursor").at("x").get<int>();
      m.cur_y = j.at("cursor").at("y").get<int>();
      if (j.at("stages").get<int>() != static_cast<int>(m.stages.size()))
        throw InputError("stage count differs from the cascade's");
    } catch (const std::exception& e) {
      throw InputError(state.string() + ": " + e.what());
    }
  }
  std::vector<Sample> negs;
  const double required = std::pow(m.cfg.max_false_alarm, m.cfg.stages);
  while (static_cast<int>(m.stages.size()) < m.cfg.stages) {
    double acceptance = 1.0;
    bool exhausted = false;
    const int index = static_cast<int>(m.stages.size());
    const StageReport rep = m.TrainStage(index, &negs, &acceptance, &exhausted);
    if (rep.positives == 0 || rep.negatives == 0 || (index > 0 && acceptance <= required)) {
      sum.reached_false_alarm = rep.negatives == 0 || acceptance <= required;
      if (static_cast<int>(m.stages.size()) > index) m.stages.pop_back();
      break;
    }
    sum.reports.push_back(rep);
    WriteFileAtomic(out, m.Xml());
    nlohmann::json j = {
        {"stages", static_cast<int>(m.stages.size())},
        {"cursor",
         {{"image", m.cur_image}, {"scale", m.cur_scale}, {"x", m.cur_x}, {"y", m.cur_y}}}};
    WriteFileAtomic(state, j.dump(2) + "\n");
    if (on_stage) on_stage(rep);
  }
  sum.stages = static_cast<int>(m.stages.size());
  if (sum.stages > 0 && !std::filesystem::exists(out)) WriteFileAtomic(out, m.Xml());
  return sum;
}

cv::Mat PrepareSample(const cv::Mat& img, cv::Rect box, int width, int height) {
  if (img.empty()) throw InputError("sample: empty image");
  cv::Mat gray;
  if (img.channels() == 3) {
    cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = img;
  }
  box &= cv::Rect(0, 0, gray.cols, gray.rows);
  if (box.width < 2 || box.height < 2) throw InputError("sample: box outside the image");
  cv::Mat crop, out;
  cv::resize(gray(box), crop, {width, height}, 0, 0, cv::INTER_AREA);
  cv::equalizeHist(crop, out);
  return out;
}

std::vector<std::pair<std::filesystem::path, std::vector<cv::Rect>>> ReadAnnotations(
    const std::filesystem::path& info) {
  std::ifstream in(info);
  if (!in) throw InputError(info.string() + ": cannot open");
  std::vector<std::pair<std::filesystem::path, std::vector<cv::Rect>>> out;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::string file;
    int count = -1;
    auto where = [&] { return info.string() + ":" + std::to_string(no) + ": "; };
    if (!(ss >> file >> count) || count < 0 || count > 10000)
      throw InputError(where() + "expected 'image count x y w h ...'");
    std::vector<cv::Rect> boxes;
    for (int k = 0; k < count; ++k) {
      cv::Rect r;
      if (!(ss >> r.x >> r.y >> r.width >> r.height) || r.width <= 0 || r.height <= 0 || r.x < 0 ||
          r.y < 0)
        throw InputError(where() + "box " + std::to_string(k + 1) + ": expected x y w h > 0");
      boxes.push_back(r);
    }
    std::string extra;
    if (ss >> extra)
      throw InputError(where() + "more numbers than " + std::to_string(count) + " boxes");
    out.push_back({info.parent_path() / file, boxes});
  }
  return out;
}

}  // namespace sv
