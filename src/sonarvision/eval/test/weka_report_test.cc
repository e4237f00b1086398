#include "sonarvision/eval/weka_report.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "sonarvision/eval/arff.h"
#include "sonarvision/eval/mlp_cv.h"

namespace sv {
namespace {

// Two instances, both right: every figure at its best.
Evaluation Perfect() {
  Dataset train;
  train.attributes = {{"c", true, {"a", "b"}}};
  train.class_index = 0;
  train.Add({0});
  train.Add({1});
  Evaluation e(2);
  e.SetPriors(train);
  e.Add({1.0, 0.0}, 0);
  e.Add({0.0, 1.0}, 1);
  return e;
}

TEST(WekaReport, TheLayoutOfWekasText) {
  EXPECT_EQ(WekaCvReport(Perfect(), {"a", "b"}),
            "=== Stratified cross-validation ===\n"
            "\n"
            "Correctly Classified Instances      2    100.0000 %\n"
            "Incorrectly Classified Instances    0    0.0000 %\n"
            "Kappa statistic                     1.0000\n"
            "Mean absolute error                 0.0000\n"
            "Root mean squared error             0.0000\n"
            "Relative absolute error            0.0000 %\n"
            "Root relative squared error        0.0000 %\n"
            "Total Number of Instances           2\n"
            "\n"
            "=== Detailed Accuracy By Class ===\n"
            "\n"
            "               TP Rate   FP Rate   Precision   Recall  F-Measure   ROC Area  Class\n"
            "                 1.000     0.000      1.000     1.000     1.000      1.000    a\n"
            "                 1.000     0.000      1.000     1.000     1.000      1.000    b\n"
            "Weighted Avg.                                1.000     1.000     1.000      1.000\n"
            "\n"
            "=== Confusion Matrix ===\n"
            "\n"
            " 1 0 | a\n"
            " 0 1 | b\n");
}

// 582 of 768 right is 75.78125 %: Weka rounds half away from zero and prints 75.7813 (printf's
// rounding of the binary value gives 75.7812).
TEST(WekaReport, RoundsHalfwayFiguresAsWekaDoes) {
  Dataset train;
  train.attributes = {{"c", true, {"a", "b"}}};
  train.class_index = 0;
  train.Add({0});
  train.Add({1});
  Evaluation e(2);
  e.SetPriors(train);
  for (int i = 0; i < 768; ++i) e.Add({1.0, 0.0}, i < 582 ? 0 : 1);
  const std::string text = WekaCvReport(e, {"a", "b"});
  EXPECT_NE(text.find("Correctly Classified Instances      582    75.7813 %"), std::string::npos)
      << text;
  EXPECT_NE(text.find("Incorrectly Classified Instances    186    24.2188 %"), std::string::npos)
      << text;
}

TEST(WekaReport, JsonHoldsTheSameFigures) {
  const Evaluation e = Perfect();
  const auto j = nlohmann::json::parse(CvReportJson(e, {"a", "b"}));
  EXPECT_EQ(j["percent_correct"].get<double>(), 100.0);
  EXPECT_EQ(j["instances"].get<double>(), 2.0);
  EXPECT_EQ(j["confusion_matrix"], nlohmann::json::parse("[[1.0, 0.0], [0.0, 1.0]]"));
  ASSERT_EQ(j["per_class"].size(), 2u);
  EXPECT_EQ(j["per_class"][1]["class"], "b");
  EXPECT_EQ(j["per_class"][1]["roc_area"].get<double>(), 1.0);
}

// Weka 3.6 on us60.arff, -L 0.9 -M 0.2 -N 25 -H a -x 10 -s 1 (data/weka/golden.tsv).
TEST(WekaReport, PrintsWekasDigitsForAWekaRun) {
  const char* dir = std::getenv("SV_DATA_DIR");
  const Dataset d = ReadDataset(std::filesystem::path(dir ? dir : "data") / "weka" / "us60.arff");
  MlpConfig c;
  c.learning_rate = 0.9;
  c.epochs = 25;
  const auto cv = CrossValidateMlp(d, c, {25}, 10, 1);
  const std::string text = WekaCvReport(cv.at(25).pooled, d.class_attribute().values);
  EXPECT_NE(text.find("Correctly Classified Instances      42    70.0000 %\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("Mean absolute error                 0.3198\n"), std::string::npos);
  EXPECT_NE(text.find("Relative absolute error            63.9566 %\n"), std::string::npos);
  EXPECT_NE(text.find("Weighted Avg.                                "), std::string::npos);
}

}  // namespace
}  // namespace sv
