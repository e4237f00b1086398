#include "sonarvision/fusion/mlp_policy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sonarvision/core/error.h"
#include "sonarvision/core/rng.h"
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

// A small "fusion" dataset whose label is a smooth function of two inputs.
Dataset Toy(const std::string& variant, int n) {
  Dataset d = NavDatasetHeader(variant);
  const std::vector<int> subset = InputSubset(variant);
  Rng rng(3);
  for (int i = 0; i < n; ++i) {
    FusionInputs x{};
    for (double& v : x) v = rng.Uniform(-1.0, 1.0);
    d.rows.push_back(NavDatasetRow(subset, x, 0.5 * x[0] - 0.3 * x[8]));
    d.weights.push_back(1.0);
  }
  return d;
}

MlpConfig Small() {
  MlpConfig c;
  c.hidden = "4";
  c.epochs = 20;
  return c;
}

TEST(MlpPolicy, TurnsAsTheNetworkPredictsAndRoundTripsThroughItsFile) {
  const Dataset d = Toy("fusion", 200);
  MlpPolicy p(Mlp::Train(d, Small()), "fusion");
  FusionInputs x{};
  x[0] = 0.4;
  x[8] = -0.2;
  std::vector<double> row(x.begin(), x.end());
  row.push_back(0.0);
  const double expect = p.net().Distribution(row)[0];
  EXPECT_DOUBLE_EQ(p.TurnRadps(x, nullptr, nullptr), expect);
  const auto path = std::filesystem::temp_directory_path() / "sv_mlp_policy_test.json";
  p.Save(path, R"({"seed": 1})");
  MlpPolicy q = MlpPolicy::Load(path);
  EXPECT_EQ(q.variant(), "fusion");
  EXPECT_DOUBLE_EQ(q.TurnRadps(x, nullptr, nullptr), expect);
  std::filesystem::remove(path);
}

TEST(MlpPolicy, VariantsReadOnlyTheirInputs) {
  MlpPolicy v(Mlp::Train(Toy("vision-only", 100), Small()), "vision-only");
  FusionInputs a{}, b{};
  b[0] = 0.9;  // a range: the camera-only network does not see it
  EXPECT_DOUBLE_EQ(v.TurnRadps(a, nullptr, nullptr), v.TurnRadps(b, nullptr, nullptr));
  EXPECT_EQ(v.net().layers().front(), 12);
}

TEST(MlpPolicy, BadModelFilesAreClearErrors) {
  auto expect_error = [](const std::string& text, const std::string& part) {
    try {
      MlpPolicy::FromJson(text, "m.json");
      FAIL() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_error("{", "m.json: not JSON");
  expect_error(R"({"format": "other"})", "m.json: format: not a sonarvision navigation model");
  expect_error(R"({"format": "sonarvision-nav-model", "version": 2})", "version");
  const std::string good = MlpPolicy(Mlp::Train(Toy("fusion", 50), Small()), "fusion").ToJson();
  std::string wrong = good;
  wrong.replace(wrong.find("\"fusion\""), 8, "\"sonar-only\"");
  expect_error(wrong, "inputs");
  EXPECT_THROW_WITH(MlpPolicy::Load("/nonexistent/model.json"), InputError,
                    "/nonexistent/model.json: cannot open model file");
  // A network of the wrong shape for the variant.
  EXPECT_THROW_WITH(MlpPolicy(Mlp::Train(Toy("vision-only", 50), Small()), "fusion"), InputError,
                    "the 'fusion' variant needs");
}

}  // namespace
}  // namespace sv
