#include "sonarvision/eval/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sonarvision/core/rng.h"
#include "sonarvision/eval/cv.h"
#include "sonarvision/eval/stats.h"

namespace sv {
namespace {

TEST(Evaluation, MetricsOfASmallHandCase) {
  Evaluation e(2);
  Dataset train;
  train.attributes = {{"c", true, {"a", "b"}}};
  train.class_index = 0;
  train.Add({0});
  train.Add({0});
  train.Add({1});
  e.SetPriors(train);  // priors (1+2, 1+1) / 5 = 0.6, 0.4
  e.Add({0.9, 0.1}, 0);
  e.Add({0.4, 0.6}, 0);
  e.Add({0.2, 0.8}, 1);
  e.Add({0.7, 0.3}, 1);
  EXPECT_DOUBLE_EQ(e.PercentCorrect(), 50.0);
  // MAE over both classes: |p - y| averaged: (0.1 + 0.6 + 0.2 + 0.7) / 4.
  EXPECT_NEAR(e.MeanAbsoluteError(), 0.4, 1e-12);
  const double prior_mae = (0.4 + 0.4 + 0.6 + 0.6) / 4;
  EXPECT_NEAR(e.RelativeAbsoluteError(), 100 * 0.4 / prior_mae, 1e-9);
  EXPECT_DOUBLE_EQ(e.confusion()[0][1], 1.0);
  EXPECT_DOUBLE_EQ(e.Precision(0), 0.5);
  EXPECT_DOUBLE_EQ(e.Recall(1), 0.5);
  EXPECT_DOUBLE_EQ(e.FMeasure(0), 0.5);
  // AUC for class a: positives score 0.9, 0.4; negatives 0.2, 0.7 -> (2 + 1) / 4.
  EXPECT_DOUBLE_EQ(e.AreaUnderRoc(0), 0.75);
  EXPECT_DOUBLE_EQ(e.WeightedAreaUnderRoc(), 0.75);
  EXPECT_DOUBLE_EQ(e.Kappa(), 0.0);
}

TEST(Evaluation, TiesCountHalfInTheRocArea) {
  Evaluation e(2);
  e.Add({0.5, 0.5}, 0);
  e.Add({0.5, 0.5}, 1);
  EXPECT_DOUBLE_EQ(e.AreaUnderRoc(0), 0.5);
  EXPECT_DOUBLE_EQ(e.Precision(1), 0.0);  // nothing predicted as b: 0/0 = 0 as Weka 3.6
  const auto roc = e.RocCurve(0);
  EXPECT_EQ(roc.front(), (std::pair<double, double>{0, 0}));
  EXPECT_EQ(roc.back(), (std::pair<double, double>{1, 1}));
}

TEST(Cv, FoldsPartitionTheDataAndAreStratified) {
  Dataset d;
  d.attributes = {{"x", false, {}}, {"c", true, {"p", "q"}}};
  d.class_index = 1;
  for (int i = 0; i < 60; ++i) d.Add({double(i), double(i < 20 ? 0 : 1)});
  const auto folds = WekaCvFolds(d, 10, 1);
  ASSERT_EQ(folds.size(), 10u);
  std::vector<int> seen(60, 0);
  for (const auto& f : folds) {
    EXPECT_EQ(f.test.size(), 6u);
    EXPECT_EQ(f.train.size(), 54u);
    int p = 0;
    for (std::size_t i : f.test) {
      ++seen[i];
      p += d.ClassValue(i) == 0;
    }
    EXPECT_EQ(p, 2);  // 20 of 60 are p: two per fold
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  EXPECT_EQ(WekaCvFolds(d, 10, 1)[3].train, folds[3].train);
  EXPECT_NE(WekaCvFolds(d, 10, 2)[3].test, folds[3].test);
}

TEST(Stats, StudentPValuesAndTests) {
  EXPECT_NEAR(StudentTwoSidedP(2.0, 10), 0.07339, 1e-4);
  EXPECT_NEAR(StudentTwoSidedP(1.984, 99), 0.05, 1e-3);
  EXPECT_NEAR(IncompleteBeta(2, 3, 0.4), 0.5248, 1e-4);
  std::vector<double> a, b;
  Rng r(1);
  for (int i = 0; i < 100; ++i) {
    a.push_back(0.9 + 0.05 * r.Normal());
    b.push_back(a.back() - 0.01 + 0.02 * r.Normal());
  }
  const auto standard = PairedTTest(a, b), corrected = CorrectedPairedTTest(a, b, 1.0 / 9);
  EXPECT_GT(corrected.p_value, standard.p_value);  // the correction is more conservative
  EXPECT_EQ(standard.df, 99);
  EXPECT_DOUBLE_EQ(PairedTTest(a, a).p_value, 1.0);
}

}  // namespace
}  // namespace sv
