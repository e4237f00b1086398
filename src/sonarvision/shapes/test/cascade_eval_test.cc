#include "sonarvision/shapes/cascade_eval.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sonarvision/core/data_dir.h"
#include "sonarvision/core/error.h"

namespace sv {
namespace {

namespace fs = std::filesystem;

TEST(CascadeEval, AMatchHasItsCentreInsideAndASimilarSize) {
  const cv::Rect truth(100, 100, 40, 30);
  EXPECT_TRUE(DetectionMatches(truth, truth));
  EXPECT_TRUE(DetectionMatches({105, 95, 44, 33}, truth));
  EXPECT_FALSE(DetectionMatches({130, 100, 40, 30}, truth));  // centre at x = 150: outside
  EXPECT_FALSE(DetectionMatches({110, 105, 20, 15}, truth));  // a quarter of the area: ratio 0.5
  EXPECT_TRUE(DetectionMatches({110, 105, 21, 16}, truth));
  EXPECT_FALSE(DetectionMatches({80, 85, 80, 60}, truth));  // four times the area: ratio 2
  EXPECT_FALSE(DetectionMatches({100, 100, 40, 30}, {0, 0, 0, 0}));
}

TEST(CascadeEval, ScoresCountFoundObjectsAndFalsePositives) {
  const std::vector<cv::Rect> truth{{10, 10, 40, 30}, {100, 10, 40, 30}};
  // Two detections of the first object, one false positive; the second object missed.
  const ViewScore s =
      ScoreDetections({{12, 11, 40, 30}, {9, 9, 42, 31}, {200, 200, 40, 30}}, truth);
  EXPECT_EQ(s.objects, 2);
  EXPECT_EQ(s.found, 1);
  EXPECT_EQ(s.false_positives, 1);
  const ViewScore none = ScoreDetections({}, {});
  EXPECT_EQ(none.objects + none.found + none.false_positives, 0);
}

TEST(CascadeEval, TheShippedCascadeGivesACurveAndItsFiles) {
  CascadeEvalConfig c;
  c.cascade = (DataDir() / "cascades" / "shapes.xml").string();
  c.scenes = 3;
  const CascadeEvaluation e = EvaluateCascade(c);
  ASSERT_EQ(e.curve.size(), 11u);
  for (int mn = 0; mn <= 10; ++mn) {
    const CascadeCurvePoint& p = e.curve[static_cast<std::size_t>(mn)];
    EXPECT_EQ(p.min_neighbors, mn);
    EXPECT_EQ(p.objects, e.curve[0].objects);
    EXPECT_GE(p.detection_rate, 0.0);
    EXPECT_LE(p.detection_rate, 1.0);
    EXPECT_GE(p.false_positives_per_image, 0.0);
  }
  EXPECT_GT(e.curve[0].objects, 0);
  const nlohmann::json j = ToJson(e);
  EXPECT_EQ(j["operating_point"]["min_neighbors"], 3);
  EXPECT_EQ(j["curve"].size(), 11u);
  EXPECT_EQ(j["seed"], 5000);
  const fs::path out = fs::temp_directory_path() / "sv_cascade_eval";
  fs::remove_all(out);
  WriteCascadeEvaluation(e, out);
  EXPECT_TRUE(fs::exists(out / "detection_rate.png"));
  std::ifstream in(out / "eval.json");
  EXPECT_EQ(nlohmann::json::parse(in), j);
  // An operating point off the curve is null.
  CascadeEvaluation off = e;
  off.config.operating = 11;
  EXPECT_TRUE(ToJson(off)["operating_point"].is_null());
}

TEST(CascadeEval, AnUnloadableCascadeIsOneLine) {
  CascadeEvalConfig c;
  c.cascade = (fs::temp_directory_path() / "sv_no_such_cascade.xml").string();
  try {
    EvaluateCascade(c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), c.cascade + ": not a loadable cascade");
  }
}

}  // namespace
}  // namespace sv
