#include "sonarvision/vision/haar_features.h"

#include <initializer_list>
#include <opencv2/imgproc.hpp>

#include "sonarvision/core/error.h"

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

HaarSample MakeHaarSample(const cv::Mat& win, int W, int H) {
  cv::Mat s, sq, t;
  cv::integral(win, s, sq, t, CV_32S, CV_64F);
  HaarSample out;
  out.sum.assign(s.ptr<int>(), s.ptr<int>() + s.total());
  out.tilted.assign(t.ptr<int>(), t.ptr<int>() + t.total());
  const IntegralView v{out.sum.data(), W + 1, 0, 0};
  NormFactor(v, sq.ptr<double>(), W + 1, W, H, &out.inv_nf);
  return out;
}

float HaarFeatureValue(const HaarFeature& f, const cv::Mat& window) {
  if (window.type() != CV_8UC1 || window.cols < 4 || window.rows < 4)
    throw InputError("HaarFeatureValue: need an 8-bit grey window");
  const HaarSample s = MakeHaarSample(window, window.cols, window.rows);
  return FeatureValue(f, s.View(window.cols), s.inv_nf);
}

}  // namespace sv
