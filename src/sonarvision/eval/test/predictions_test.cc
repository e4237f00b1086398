#include "sonarvision/eval/predictions.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sonarvision/nn/test/xor_data.h"

namespace sv {
namespace {

TEST(Predictions, EveryRowWithItsClassAndTheCountOfRightOnes) {
  Dataset d = test::Xor(4);
  MlpConfig c;
  c.hidden = "4";
  c.epochs = 2000;
  const Mlp net = Mlp::Train(d, c);
  d.rows[0][2] = Dataset::Missing();  // an unlabelled row: predicted, not counted
  const Predictions p = PredictRows(net, d);
  ASSERT_EQ(p.rows.size(), 16u);
  EXPECT_EQ(p.labelled, 15);
  EXPECT_EQ(p.correct, 15);
  EXPECT_EQ(p.rows[1].row, 1u);
  EXPECT_EQ(p.rows[1].distribution, net.Distribution(d.rows[1]));
  EXPECT_EQ(p.rows[1].predicted, "one");

  const auto j = nlohmann::json::parse(PredictionsJson(p));
  EXPECT_EQ(j["correct"], 15);
  EXPECT_EQ(j["labelled"], 15);
  EXPECT_EQ(j["predictions"][1]["predicted"], "one");

  const std::string text = PredictionsText(p);
  EXPECT_EQ(text.substr(0, text.find('\n')), j["predictions"][0].dump());
  EXPECT_EQ(text.substr(text.rfind('\n', text.size() - 2) + 1), "15 of 15 correct\n");
}

TEST(Predictions, ANumericClassHasNoPredictedClass) {
  Dataset d;
  d.attributes = {{"x", false, {}}, {"y", false, {}}};
  d.class_index = 1;
  for (int i = 0; i < 8; ++i) d.Add({double(i), 2.0 * i});
  MlpConfig c;
  c.epochs = 10;
  const Predictions p = PredictRows(Mlp::Train(d, c), d);
  ASSERT_EQ(p.rows.size(), 8u);
  EXPECT_FALSE(p.rows[0].predicted);
  EXPECT_EQ(p.rows[0].distribution.size(), 1u);
  EXPECT_EQ(p.labelled, 0);
  EXPECT_EQ(PredictionsText(p).find("correct"), std::string::npos);
  EXPECT_FALSE(nlohmann::json::parse(PredictionsJson(p))["predictions"][0].contains("predicted"));
}

}  // namespace
}  // namespace sv
