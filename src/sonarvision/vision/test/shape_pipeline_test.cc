#include "sonarvision/vision/shape_pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "sonarvision/core/error.h"
#include "sonarvision/core/rng.h"
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

// A test frame: a triangle or a rectangle on a background, with the variety the pipeline
// must survive: any colours (white floors whose cluster sums pass 2^24 included), a lighting
// gradient, noise, tiny or huge objects, flat and two-level frames.
cv::Mat Frame(std::uint64_t seed) {
  Rng rng(seed);
  const auto u8 = [&](double lo, double hi) { return std::floor(rng.Uniform(lo, hi)); };
  const int kind = static_cast<int>(seed % 8);
  cv::Scalar bg(u8(0, 256), u8(0, 256), u8(0, 256));
  if (kind == 1 || kind == 5) bg = cv::Scalar(u8(235, 256), u8(235, 256), u8(235, 256));
  cv::Mat img(240, 320, CV_8UC3, bg);
  if (kind == 7) return img;  // flat: one level
  const cv::Scalar fg(u8(0, 256), u8(0, 256), u8(0, 256));
  const double cx = rng.Uniform(40, 280), cy = rng.Uniform(40, 200);
  const double size = kind == 3 ? rng.Uniform(2, 8) : rng.Uniform(20, 140);
  if (rng.Bernoulli(0.5)) {
    std::vector<cv::Point> tri{{int(cx), int(cy - size)},
                               {int(cx - size), int(cy + size * 0.8)},
                               {int(cx + size), int(cy + size * 0.8)}};
    cv::fillConvexPoly(img, tri, fg);
  } else {
    cv::rectangle(img, cv::Point(int(cx - size), int(cy - size * 0.7)),
                  cv::Point(int(cx + size), int(cy + size * 0.7)), fg, cv::FILLED);
  }
  if (kind == 6) return img;  // two levels exactly
  if (kind != 1) {
    // Lighting gradient and sensor noise.
    const double gx = rng.Uniform(-0.3, 0.3), gy = rng.Uniform(-0.3, 0.3);
    const double sigma = rng.Uniform(0, 12);
    for (int y = 0; y < img.rows; ++y) {
      for (int x = 0; x < img.cols; ++x) {
        cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
        const double gain = 1.0 + gx * (x - 160) / 160.0 + gy * (y - 120) / 120.0;
        for (int ch = 0; ch < 3; ++ch) {
          p[ch] = cv::saturate_cast<unsigned char>(p[ch] * gain + sigma * rng.Normal());
        }
      }
    }
  }
  return img;
}

void ExpectSameMat(const cv::Mat& a, const cv::Mat& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  ASSERT_EQ(a.type(), b.type()) << what;
  EXPECT_EQ(cv::countNonZero(a != b), 0) << what;
}

TEST(ShapePipeline, FastEqualsTheOpenCvCompositionOnEveryStage) {
  int repaired = 0, beyond_2p24 = 0, inverted = 0;
  for (std::uint64_t seed = 0; seed < 240; ++seed) {
    SCOPED_TRACE("frame " + std::to_string(seed));
    ShapePipelineConfig cfg;
    cfg.kmeans_seed = seed < 120 ? 0xffffffffULL : 1000 + seed;
    const cv::Mat img = Frame(seed);
    const ShapeStages ref = ReferenceShapePipeline(cfg).Run(img);
    const ShapeStages fast = FastShapePipeline(cfg).Run(img);
    EXPECT_EQ(ref.centres[0], fast.centres[0]);
    EXPECT_EQ(ref.centres[1], fast.centres[1]);
    EXPECT_EQ(ref.threshold, fast.threshold);
    EXPECT_EQ(ref.inverted, fast.inverted);
    ExpectSameMat(ref.gray, fast.gray, "gray");
    ExpectSameMat(ref.clustered, fast.clustered, "clustered");
    ExpectSameMat(ref.binary, fast.binary, "binary");
    ExpectSameMat(ref.object, fast.object, "object");
    ExpectSameMat(ref.dilated, fast.dilated, "dilated");
    ExpectSameMat(ref.cells, fast.cells, "cells");
    EXPECT_EQ(ImageShapeFeatures(ref.cells), ImageShapeFeatures(fast.cells));
    const ShapeStages cells_only = FastShapePipeline(cfg).RunCells(img);
    ExpectSameMat(cells_only.cells, fast.cells, "cells only");
    EXPECT_TRUE(cells_only.gray.empty());
    inverted += fast.inverted ? 1 : 0;
    repaired += fast.kmeans_repairs > 0 ? 1 : 0;
    beyond_2p24 += fast.kmeans_ordered_sums > 0 ? 1 : 0;
  }
  // The order-dependent rules of cv::kmeans were exercised, not just the easy path.
  EXPECT_GT(repaired, 20);
  EXPECT_GT(beyond_2p24, 10);  // white floors
  EXPECT_GT(inverted, 20);     // dark objects on light floors
}

TEST(ShapePipeline, RectangleAndTriangleGiveThePapersFeatureShapes) {
  // A dark rectangle on white: equal rows, so the row differences are 0 inside it.
  cv::Mat rect(240, 320, CV_8UC3, cv::Scalar(245, 245, 245));
  cv::rectangle(rect, cv::Point(100, 60), cv::Point(219, 179), cv::Scalar(30, 30, 30), cv::FILLED);
  const ShapeStages r = FastShapePipeline().Run(rect);
  EXPECT_TRUE(r.inverted);
  const std::vector<int> fr = ImageShapeFeatures(r.cells);
  ASSERT_EQ(fr.size(), 13u);
  EXPECT_GE(fr[11], 8);  // zeros: all but the rows where the rectangle starts and ends
  // A triangle, apex up: each row has at least as many ones as the one above.
  cv::Mat tri(240, 320, CV_8UC3, cv::Scalar(245, 245, 245));
  std::vector<cv::Point> pts{{160, 20}, {40, 220}, {280, 220}};
  cv::fillConvexPoly(tri, pts, cv::Scalar(30, 30, 30));
  const std::vector<int> ft = ImageShapeFeatures(FastShapePipeline().Run(tri).cells);
  ASSERT_EQ(ft.size(), 13u);
  EXPECT_GT(ft[12] + (11 - ft[11] - ft[12]), fr[12] + (11 - fr[11] - fr[12]));
  for (int i = 1; i < 10; ++i) EXPECT_GE(ft[static_cast<std::size_t>(i)], 0) << i;
  EXPECT_LT(ft[11], fr[11]);
}

TEST(ShapePipeline, MaxEntropyFollowsImageJ) {
  std::array<std::uint64_t, 256> h{};
  EXPECT_EQ(MaxEntropyThreshold(h), -1);
  h[90] = 10;
  EXPECT_EQ(MaxEntropyThreshold(h), 89);  // one level: everything foreground
  h[200] = 5;
  EXPECT_EQ(MaxEntropyThreshold(h), 199);  // bilevel rule
  // Two well separated flat modes: the threshold falls between them, lowest t on ties.
  std::array<std::uint64_t, 256> m{};
  for (int i = 20; i < 40; ++i) m[static_cast<std::size_t>(i)] = 100;
  for (int i = 180; i < 200; ++i) m[static_cast<std::size_t>(i)] = 100;
  const int t = MaxEntropyThreshold(m);
  EXPECT_GE(t, 39);
  EXPECT_LT(t, 180);
  EXPECT_EQ(t, 39);  // every t in [39, 179] scores the same; the lowest wins
}

TEST(ShapePipeline, CvRngMatchesOpenCv) {
  for (std::uint64_t seed : {0xffffffffULL, 1ULL, 123456789ULL, 0x123456789abcdefULL}) {
    cv::RNG cv_rng(seed);
    CvRng ours(seed);
    for (int i = 0; i < 100; ++i) {
      if (i % 2 == 0) {
        EXPECT_EQ(static_cast<unsigned>(cv_rng), ours.Next());
      } else {
        EXPECT_EQ(static_cast<float>(cv_rng), ours.Float());
      }
    }
  }
}

TEST(ShapePipeline, RowDifferenceFeaturesCountZerosAndOnes) {
  const std::vector<std::vector<int>> rows{{0, 1, 0}, {1, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 0, 0}};
  EXPECT_EQ(RowDifferenceFeatures(rows), (std::vector<int>{1, 0, 1, -3, 1, 2}));
}

TEST(ShapePipeline, BadFramesAndConfigsAreClearErrors) {
  const FastShapePipeline fast;
  EXPECT_THROW_WITH(fast.Run(cv::Mat()), InputError, "shape pipeline: empty frame");
  EXPECT_THROW_WITH(fast.Run(cv::Mat(240, 320, CV_8UC1, cv::Scalar(0))), InputError,
                    "frame must be 8-bit BGR");
  try {
    fast.Run(cv::Mat(241, 320, CV_8UC3, cv::Scalar(0, 0, 0)));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("320x241"), std::string::npos) << e.what();
  }
  ShapePipelineConfig bad;
  bad.dilate_size = 8;
  EXPECT_THROW_WITH(FastShapePipeline{bad}, InputError, "dilate_size: must be odd, in [1, 63]");
  EXPECT_THROW_WITH(ImageShapeFeatures(cv::Mat(12, 16, CV_8UC1, cv::Scalar(2))), InputError,
                    "features: cell values must be 0 or 1");
}

}  // namespace
}  // namespace sv
