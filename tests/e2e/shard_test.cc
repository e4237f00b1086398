// Batch commands split over machines: `--shard I/N` partials, resumed where they stopped, and
// `--merge`, which writes exactly the files of the unsharded run (summary.json but for its
// wall-clock "wall_time_s" line), or refuses partials that do not belong together.

#include <gtest/gtest.h>

#include <set>

#include "e2e_util.h"

namespace sv::e2e {
namespace {

// The file's text without its lines that name a wall-clock figure.
std::string WithoutWallLines(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (line.find("\"wall_") == std::string::npos) out += line + "\n";
  return out;
}

// Every file of `a` is in `b` with the same bytes (JSON: but the wall-clock lines), and the
// reverse; returns the number of files.
int ExpectSameTree(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::set<std::string> fa, fb;
  for (const auto& e : std::filesystem::recursive_directory_iterator(a))
    if (e.is_regular_file()) fa.insert(std::filesystem::relative(e.path(), a).string());
  for (const auto& e : std::filesystem::recursive_directory_iterator(b))
    if (e.is_regular_file()) fb.insert(std::filesystem::relative(e.path(), b).string());
  EXPECT_EQ(fa, fb);
  for (const std::string& f : fa) {
    std::string x = Slurp(a / f), y = Slurp(b / f);
    if (std::filesystem::path(f).extension() == ".json") {
      x = WithoutWallLines(x);
      y = WithoutWallLines(y);
    }
    EXPECT_TRUE(x == y) << f << " differs";
  }
  return static_cast<int>(fa.size());
}

const std::string kEval = "nav eval --runs 2 --seed 1 --scenario door,plain";

TEST(Shards, NavEvalShardsMergeToTheUnshardedOutput) {
  const auto d = TempDir("shard_nav_eval");
  ASSERT_EQ(RunCli(kEval + " --out " + (d / "one").string()).code, 0);
  for (int i = 0; i < 3; ++i) {
    const Result r = RunCli(kEval + " --jobs 2 --shard " + std::to_string(i) + "/3 --out " +
                            (d / ("p" + std::to_string(i))).string());
    ASSERT_EQ(r.code, 0) << r.out;
  }
  const Result m = RunCli(kEval + " --merge " + (d / "p2").string() + " " + (d / "p0").string() +
                          " " + (d / "p1").string() + " --out " + (d / "merged").string());
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_GE(ExpectSameTree(d / "one", d / "merged"), 4);  // summary.json/.md, 2+ pictures
}

TEST(Shards, NavCollectShardsMergeToTheUnshardedDataset) {
  const auto d = TempDir("shard_nav_collect");
  const std::string collect = "nav collect --runs 2 --seed 5 --scenario door,obstacle";
  for (const char* ext : {".arff", ".csv"}) {
    const std::string one = (d / (std::string("one") + ext)).string();
    const std::string merged = (d / (std::string("merged") + ext)).string();
    ASSERT_EQ(RunCli(collect + " --out " + one).code, 0);
    for (int i = 0; i < 2; ++i) {
      const Result r = RunCli(collect + " --shard " + std::to_string(i) + "/2 --out " +
                              (d / ("p" + std::to_string(i))).string());
      ASSERT_EQ(r.code, 0) << r.out;
    }
    const Result m = RunCli(collect + " --merge " + (d / "p0").string() + " " +
                            (d / "p1").string() + " --out " + merged);
    ASSERT_EQ(m.code, 0) << m.out;
    EXPECT_GT(Slurp(one).size(), 1000u);
    EXPECT_TRUE(Slurp(one) == Slurp(merged)) << ext;
  }
  const Result other =
      RunCli("nav collect --runs 2 --seed 5 --scenario door,obstacle --perturb 0 --merge " +
             (d / "p0").string() + " " + (d / "p1").string() + " --out " + (d / "x.arff").string());
  EXPECT_NE(other.out.find("setting '--perturb'"), std::string::npos) << other.out;
}

// `nav train --dagger 2` as a job chain runs it: each round's collection in two shards, merged,
// the round's model trained on the data so far and driving the next round's collection.
TEST(Shards, DaggerRoundsAsAChainGiveTheOneMachineModel) {
  const auto d = TempDir("shard_dagger");
  const std::string train = "nav train --runs 2 --dagger-runs 1 --epochs 20";
  auto p = [&](const std::string& name) { return (d / name).string(); };
  ASSERT_EQ(RunCli(train + " --dagger 2 --out " + p("one.json")).code, 0);
  std::string data;
  for (int round = 0; round <= 2; ++round) {
    const std::string r = std::to_string(round);
    const std::string flags =
        round == 0 ? "--runs 2"
                   : "--runs 1 --perturb 0 --seed " + std::to_string(1000 + 100000 * round) +
                         " --driver " + p("m" + std::to_string(round - 1) + ".json");
    for (int i = 0; i < 2; ++i) {
      const Result c = RunCli("nav collect " + flags + " --shard " + std::to_string(i) +
                              "/2 --out " + p("c" + r + "-" + std::to_string(i)));
      ASSERT_EQ(c.code, 0) << c.out;
    }
    const Result m = RunCli("nav collect " + flags + " --merge " + p("c" + r + "-0") + " " +
                            p("c" + r + "-1") + " --out " + p("d" + r + ".arff"));
    ASSERT_EQ(m.code, 0) << m.out;
    data += " " + p("d" + r + ".arff");
    const Result t = RunCli(train + " --dagger " + r + " --round-data" + data + " --out " +
                            p("m" + r + ".json"));
    ASSERT_EQ(t.code, 0) << t.out;
  }
  EXPECT_GT(Slurp(d / "one.json").size(), 1000u);
  EXPECT_TRUE(Slurp(d / "one.json") == Slurp(d / "m2.json"));
  const Result bad = RunCli(train + " --dagger 2 --round-data" + data.substr(0, data.rfind(' ')) +
                            " --out " + p("x.json"));
  EXPECT_NE(bad.out.find("--round-data: 2 data sets for --dagger 2 (give 3"), std::string::npos)
      << bad.out;
}

TEST(Shards, AShardStartedAgainDoesOnlyWhatItLacks) {
  const auto d = TempDir("shard_resume");
  const std::string cmd = kEval + " --shard 1/2 --out " + (d / "p1").string();
  Result r = RunCli(cmd);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("computed 2 runs"), std::string::npos) << r.out;
  std::filesystem::remove(d / "p1" / "units" / "00000003.json");
  r = RunCli(cmd);
  EXPECT_NE(r.out.find("computed 1 runs"), std::string::npos) << r.out;
  r = RunCli(cmd);
  EXPECT_NE(r.out.find("computed 0 runs"), std::string::npos) << r.out;
}

TEST(Shards, MergeRefusesPartialsThatDoNotBelongTogether) {
  const auto d = TempDir("shard_refuse");
  auto shard = [&](const std::string& flags, const std::string& spec, const std::string& dir) {
    const Result r = RunCli(flags + " --shard " + spec + " --out " + (d / dir).string());
    ASSERT_EQ(r.code, 0) << r.out;
  };
  shard(kEval, "0/2", "a");
  shard(kEval, "1/2", "b");
  shard("nav eval --runs 2 --seed 7 --scenario door,plain", "1/2", "c");
  auto merge = [&](const std::string& flags, const std::string& dirs) {
    std::string paths;
    std::istringstream in(dirs);
    for (std::string x; in >> x;) paths += " " + (d / x).string();
    return RunCli(flags + " --merge" + paths + " --out " + (d / "m").string());
  };
  Result r = merge(kEval, "a c");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find((d / "c").string() + ": does not belong to this merge (seed is 7, not 1)"),
            std::string::npos)
      << r.out;
  r = merge(kEval, "a");
  EXPECT_NE(r.out.find("shard(s) 1/2 missing"), std::string::npos) << r.out;
  r = merge(kEval, "a b a");
  EXPECT_NE(r.out.find("both are shard 0/2"), std::string::npos) << r.out;
  r = merge("nav eval --runs 2 --seed 1 --scenario door,plain --sonar-dropout 0.2", "a b");
  EXPECT_NE(r.out.find("setting '--sonar-dropout'"), std::string::npos) << r.out;
  r = RunCli(kEval + " --shard 2/2 --out " + (d / "x").string());
  EXPECT_NE(r.out.find("--shard: expected I/N with 0 <= I < N"), std::string::npos) << r.out;
  r = merge(kEval, "a b");
  EXPECT_EQ(r.code, 0) << r.out;
}

}  // namespace
}  // namespace sv::e2e
