#include "sonarvision/nn/mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sonarvision/core/error.h"
#include "sonarvision/core/rng.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/nn/java_random.h"
#include "xor_data.h"

namespace sv {
namespace {

TEST(JavaRandom, MatchesJavaUtilRandom) {
  // Values printed by java.util.Random (OpenJDK 17): Random(42).nextInt(), .nextInt(10);
  // Random(0).nextDouble(); Random(1).nextInt(1000000007).
  JavaRandom r(42);
  EXPECT_EQ(r.Next(32), -1170105035);
  EXPECT_EQ(r.NextInt(10), 3);
  JavaRandom d(0);
  EXPECT_DOUBLE_EQ(d.NextDouble(), 0.730967787376657);
  JavaRandom big(1);
  EXPECT_EQ(big.NextInt(1000000007), 569548978);  // the non-power-of-two path
}

using test::Xor;

TEST(Mlp, WekaTopologyForHiddenA) {
  EXPECT_EQ(Mlp::HiddenSizes("a", 13, 2), std::vector<int>{7});
  EXPECT_EQ(Mlp::HiddenSizes("a", 8, 2), std::vector<int>{5});
  EXPECT_EQ(Mlp::HiddenSizes("i,o,t,3", 4, 2), (std::vector<int>{4, 2, 6, 3}));
  EXPECT_EQ(Mlp::HiddenSizes("0", 4, 2), std::vector<int>{});
  EXPECT_THROW_WITH(Mlp::HiddenSizes("x", 4, 2), InputError, "--hidden: 'x'");
}

TEST(Mlp, LearnsXorAndIsDeterministic) {
  MlpConfig c;
  c.hidden = "4";
  c.learning_rate = 0.3;
  c.epochs = 3000;
  const Dataset d = Xor(4);
  const Mlp a = Mlp::Train(d, c), b = Mlp::Train(d, c);
  for (const auto& row : d.rows) {
    const auto p = a.Distribution(row);
    EXPECT_EQ(p, b.Distribution(row));
    EXPECT_NEAR(p[0] + p[1], 1.0, 1e-12);
    EXPECT_GT(p[static_cast<std::size_t>(row[2])], 0.8) << row[0] << row[1];
  }
  EXPECT_EQ(a.layers(), (std::vector<int>{2, 4, 2}));
}

TEST(Mlp, EpochSnapshotsEqualShorterRuns) {
  MlpConfig c;
  c.epochs = 50;
  const Dataset d = Xor(3);
  std::vector<double> at25;
  Mlp::Train(d, c, [&](int epoch, const Mlp& m) {
    if (epoch == 25) at25 = m.Distribution(d.rows[1]);
  });
  c.epochs = 25;
  EXPECT_EQ(Mlp::Train(d, c).Distribution(d.rows[1]), at25);
}

TEST(Mlp, NominalAttributesBecomeBinaryColumns) {
  Dataset d;
  d.attributes = {{"colour", true, {"r", "g", "b"}},
                  {"flag", true, {"n", "y"}},
                  {"x", false, {}},
                  {"class", true, {"p", "q"}}};
  d.class_index = 3;
  Rng rng(1);
  for (int i = 0; i < 40; ++i) {
    const int col = static_cast<int>(rng.UniformInt(3));
    d.Add({double(col), double(i % 2), rng.Uniform(0, 1), double(col == 2 ? 1 : 0)});
  }
  MlpConfig c;
  c.epochs = 300;
  const Mlp m = Mlp::Train(d, c);
  EXPECT_EQ(m.layers().front(), 5);  // 3 + 1 + 1 inputs
  EXPECT_EQ(m.layers()[1], (5 + 2) / 2);
  EXPECT_GT(m.Distribution({2, 0, 0.5, Dataset::Missing()})[1], 0.7);
  EXPECT_GT(m.Distribution({0, 0, 0.5, Dataset::Missing()})[0], 0.7);
  // A missing attribute is input 0, never NaN out.
  const auto p = m.Distribution({Dataset::Missing(), Dataset::Missing(), Dataset::Missing(), 0});
  EXPECT_TRUE(std::isfinite(p[0]));
}

TEST(Mlp, NumericClassHasALinearOutput) {
  Dataset d;
  d.attributes = {{"x", false, {}}, {"y", false, {}}};
  d.class_index = 1;
  for (int i = 0; i <= 40; ++i) {
    const double x = i / 20.0 - 1.0;
    d.Add({x, 3.0 * x + 5.0});
  }
  MlpConfig c;
  c.hidden = "3";
  c.epochs = 2000;
  c.learning_rate = 0.1;
  const Mlp m = Mlp::Train(d, c);
  EXPECT_NEAR(m.Distribution({0.5, 0})[0], 6.5, 0.15);
  EXPECT_NEAR(m.Distribution({-0.5, 0})[0], 3.5, 0.15);
}

TEST(Mlp, ModelFilesRoundTripAndRejectCorruption) {
  MlpConfig c;
  c.epochs = 20;
  const Dataset d = Xor(2);
  const Mlp m = Mlp::Train(d, c);
  const Mlp back = Mlp::FromJson(m.ToJson(), "m.json");
  for (const auto& row : d.rows) EXPECT_EQ(m.Distribution(row), back.Distribution(row));
  EXPECT_THROW_WITH(Mlp::FromJson("{", "m.json"), InputError, "m.json: not valid JSON");
  try {
    Mlp::FromJson(R"({"format": "sonarvision-mlp", "version": 2})", "m.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "m.json: unsupported model version (field 'version')");
  }
  std::string text = m.ToJson();
  text.replace(text.find("\"layers\""), 8, "\"layerz\"");
  EXPECT_THROW_WITH(Mlp::FromJson(text, "m.json"), InputError, "key 'layers' not found");
  EXPECT_THROW_WITH(m.Distribution({1.0}), InputError, "mlp: a row has 1 values");
}

TEST(Mlp, LoadsAModelFileAndNamesOneItCannotOpen) {
  MlpConfig c;
  c.epochs = 5;
  const Dataset d = Xor(1);
  const Mlp m = Mlp::Train(d, c);
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "sv_mlp_load.json";
  std::ofstream(file) << m.ToJson();
  EXPECT_EQ(Mlp::Load(file.string()).Distribution(d.rows[1]), m.Distribution(d.rows[1]));
  std::filesystem::remove(file);
  try {
    Mlp::Load(file.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": cannot open model file");
  }
}

TEST(Mlp, ValidatesItsConfig) {
  MlpConfig c;
  c.learning_rate = 0;
  EXPECT_THROW_WITH(Mlp::Train(Xor(1), c), InputError, "--lr: must be in (0, 1]");
}

}  // namespace
}  // namespace sv
