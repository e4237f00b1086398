#include "sonarvision/vision/cascade_detect.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <tuple>

#include "sonarvision/core/data_dir.h"
#include "sonarvision/core/rng.h"

namespace sv {
namespace {

// A 320 x 240 colour frame: a lit floor with a dark box and a triangle, and noise.
cv::Mat Frame(std::uint64_t seed) {
  Rng rng(seed);
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(rng.Uniform(120, 220), rng.Uniform(120, 220), 200));
  cv::rectangle(img, cv::Rect(60, 90, 70, 50), cv::Scalar(30, 40, 50), cv::FILLED);
  const std::vector<cv::Point> tri{{220, 80}, {180, 160}, {260, 160}};
  cv::fillConvexPoly(img, tri, cv::Scalar(20, 20, 160));
  cv::Mat noise(img.size(), CV_8UC3);
  cv::randu(noise, 0, 12);
  img += noise;
  return img;
}

TEST(CascadeDetect, InputIsTheEqualisedGrey) {
  const cv::Mat bgr = Frame(1);
  cv::Mat g, e;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  cv::equalizeHist(g, e);
  const cv::Mat in = CascadeInput(bgr);
  ASSERT_EQ(in.type(), CV_8UC1);
  ASSERT_EQ(in.size(), bgr.size());
  EXPECT_EQ(cv::countNonZero(in != e), 0);
}

// The boxes in a fixed order: OpenCV's threads may list raw detections in any order.
std::vector<cv::Rect> Sorted(std::vector<cv::Rect> r) {
  std::sort(r.begin(), r.end(), [](const cv::Rect& a, const cv::Rect& b) {
    return std::tie(a.x, a.y, a.width, a.height) < std::tie(b.x, b.y, b.width, b.height);
  });
  return r;
}

TEST(CascadeDetect, DetectionsAreTheClassifiersOnTheInput) {
  cv::CascadeClassifier c;
  ASSERT_TRUE(c.load((DataDir() / "cascades" / "shapes.xml").string()));
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const cv::Mat bgr = Frame(seed);
    for (int mn : {0, 3}) {
      std::vector<cv::Rect> expected;
      c.detectMultiScale(CascadeInput(bgr), expected, 1.1, mn);
      EXPECT_EQ(Sorted(DetectObjects(c, bgr, mn, 1.1)), Sorted(expected))
          << "seed " << seed << " mn " << mn;
    }
  }
}

}  // namespace
}  // namespace sv
