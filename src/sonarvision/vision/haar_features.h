#pragma once
// Haar-like features of a detection window, as OpenCV's traincascade enumerates them and as
// cv::CascadeClassifier evaluates them: rectangle sums read from an integral image (upright or
// 45-degree tilted), weighted, and divided by the window's normalisation factor. The
// detector's arithmetic is set out in docs/opencv-arithmetic.md.
//
// @code
//   const std::vector<HaarFeature> fs = BasicHaarFeatures(32, 24);  // 287772 features
//   float v = HaarFeatureValue(fs[0], window);                      // CV_8U, 32 x 24
// @endcode

#include <array>
#include <cmath>
#include <cstddef>
#include <opencv2/core.hpp>
#include <vector>

namespace sv {

struct HaarRect {
  int x = 0, y = 0, w = 0, h = 0;
  float weight = 0.f;
};
struct HaarFeature {
  std::array<HaarRect, 3> rects{};
  int count = 2;
  /// Rectangles turned by 45 degrees (OpenCV's tilted features): a rect (x, y, w, h) runs w
  /// pixels down-right and h pixels down-left from (x, y), summed through the tilted integral
  /// image.
  bool tilted = false;
};
/// The basic upright Haar-like features of a w x h window, as traincascade's BASIC mode
/// enumerates them (two- and three-rectangle edges and lines, the four-rectangle diagonal).
std::vector<HaarFeature> BasicHaarFeatures(int width, int height);
/// The 45-degree two- and three-rectangle edges and lines whose corners lie in the window
/// (the tilted half of traincascade's ALL mode).
std::vector<HaarFeature> TiltedHaarFeatures(int width, int height);
/// A feature's value on a width x height grey window, normalised as the detector does.
float HaarFeatureValue(const HaarFeature& f, const cv::Mat& window);

/// A view of an integral image (and its tilted twin): sums of pixels in rectangles of the
/// window whose corner is at (x0, y0).
struct IntegralView {
  const int* sum = nullptr;
  int stride = 0;  ///< ints per row
  int x0 = 0, y0 = 0;
  const int* tilted = nullptr;  ///< the tilted integral, same layout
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

/// A feature's value in a window: the weighted rectangle sums times 1 / the norm factor.
inline float FeatureValue(const HaarFeature& f, const IntegralView& v, float inv_nf) {
  float s = 0.f;
  for (int k = 0; k < f.count; ++k) {
    const HaarRect& r = f.rects[static_cast<std::size_t>(k)];
    const int sum = f.tilted ? v.TiltedRect(r.x, r.y, r.w, r.h) : v.Rect(r.x, r.y, r.w, r.h);
    s += r.weight * static_cast<float>(sum);
  }
  return s * inv_nf;
}

/// Sets *inv_nf to 1 / sqrt(A * sqsum - sum^2) over the W x H window's inner rectangle (1 when
/// that is not positive) and says whether the detector would evaluate the window at all
/// (standard deviation above 10 grey levels). `sq` is the squared integral image.
bool NormFactor(const IntegralView& s, const double* sq, int sq_stride, int W, int H,
                float* inv_nf);

/// A training sample: its own integral images and norm factor.
struct HaarSample {
  std::vector<int> sum, tilted;  ///< (W + 1) x (H + 1) each
  float inv_nf = 1.f;
  IntegralView View(int W) const { return {sum.data(), W + 1, 0, 0, tilted.data()}; }
};

/// The sample of a W x H CV_8U window.
HaarSample MakeHaarSample(const cv::Mat& window, int W, int H);

}  // namespace sv
