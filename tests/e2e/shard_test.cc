// Batch commands split over machines: `--shard I/N` partials, resumed where they stopped, and
// `--merge` (`experiment merge`), which writes exactly the files of the unsharded run, byte for
// byte, or refuses partials that do not belong together.

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "e2e_util.h"

namespace sv::e2e {
namespace {

std::set<std::string> Files(const std::filesystem::path& d) {
  std::set<std::string> f;
  for (const auto& e : std::filesystem::recursive_directory_iterator(d))
    if (e.is_regular_file()) f.insert(std::filesystem::relative(e.path(), d).string());
  return f;
}

// Every file of `a` is in `b` with the same bytes, and the reverse; returns the number of files.
int ExpectSameTree(const std::filesystem::path& a, const std::filesystem::path& b) {
  const std::set<std::string> fa = Files(a);
  EXPECT_EQ(fa, Files(b));
  for (const std::string& f : fa) EXPECT_TRUE(Slurp(a / f) == Slurp(b / f)) << f << " differs";
  return static_cast<int>(fa.size());
}

// `flags` run as shards 0..n-1 into d/p0, d/p1, ...; the directories as merge arguments.
std::string RunShards(const std::string& flags, int n, const std::filesystem::path& d) {
  std::string dirs;
  for (int i = 0; i < n; ++i) {
    const std::string p = (d / ("p" + std::to_string(i))).string();
    const Result r =
        RunCli(flags + " --shard " + std::to_string(i) + "/" + std::to_string(n) + " --out " + p);
    EXPECT_EQ(r.code, 0) << r.out;
    dirs += " " + p;
  }
  return dirs;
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
  EXPECT_EQ(Slurp(d / "one" / "summary.json").find("wall_"), std::string::npos);
}

const std::string kLandmark = "landmark eval --world random --runs 2 --seed 2";

TEST(Shards, LandmarkEvalShardsMergeToTheUnshardedOutput) {
  const auto d = TempDir("shard_landmark");
  ASSERT_EQ(RunCli(kLandmark + " --out " + (d / "one").string()).code, 0);
  const std::string dirs = RunShards(kLandmark + " --jobs 2", 2, d);
  const Result m = RunCli(kLandmark + " --merge" + dirs + " --out " + (d / "merged").string());
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_EQ(ExpectSameTree(d / "one", d / "merged"), 2);  // landmark_eval.json, the picture
  EXPECT_GT(Slurp(d / "one" / "landmark_eval.json").size(), 500u);
  // Resume: a lost run is computed again alone.
  std::filesystem::remove(d / "p1" / "units" / "00000001.json");
  const std::string again = kLandmark + " --shard 1/2 --out " + (d / "p1").string();
  Result r = RunCli(again);
  EXPECT_NE(r.out.find("computed 1 runs"), std::string::npos) << r.out;
  r = RunCli(again);
  EXPECT_NE(r.out.find("computed 0 runs"), std::string::npos) << r.out;
  // Partials of another seed, or a missing shard, are refused.
  const Result other = RunCli("landmark eval --world random --runs 2 --seed 3 --merge" + dirs +
                              " --out " + (d / "x").string());
  EXPECT_NE(other.code, 0);
  EXPECT_NE(
      other.out.find((d / "p0").string() + ": does not belong to this merge (seed is 2, not 3)"),
      std::string::npos)
      << other.out;
  const Result one =
      RunCli(kLandmark + " --merge " + (d / "p0").string() + " --out " + (d / "x").string());
  EXPECT_NE(one.out.find("merge: shard(s) 1/2 missing"), std::string::npos) << one.out;
  EXPECT_FALSE(std::filesystem::exists(d / "x"));
}

TEST(Shards, ShapesScenarioShardsMergeToTheUnshardedOutput) {
  const auto d = TempDir("shard_shapes_scenario");
  const std::string sc = "shapes scenario ru --runs 3 --seed 1";
  ASSERT_EQ(RunCli(sc + " --out " + (d / "one").string()).code, 0);
  const std::string dirs = RunShards(sc + " --jobs 2", 2, d);
  const Result m = RunCli(sc + " --merge" + dirs + " --out " + (d / "merged").string());
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_EQ(ExpectSameTree(d / "one", d / "merged"), 4);  // summary.json, a picture per run
  std::filesystem::remove(d / "p0" / "units" / "00000002.json");
  const Result again = RunCli(sc + " --shard 0/2 --out " + (d / "p0").string());
  EXPECT_NE(again.out.find("computed 1 runs"), std::string::npos) << again.out;
  const Result other = RunCli(sc + " --pictures 1 --merge" + dirs + " --out " + (d / "x").string());
  EXPECT_NE(other.out.find("setting '--pictures' is"), std::string::npos) << other.out;
}

// `shapes dataset` stops when it holds its samples: the shards share out the first --runs
// arenas, and the merge takes their runs in seed order until the dataset is full.
TEST(Shards, ShapesDatasetShardsMergeToTheUnshardedDataset) {
  const auto d = TempDir("shard_shapes_dataset");
  auto p = [&](const std::string& name) { return (d / name).string(); };
  const std::string ds = "shapes dataset --scenario ru --samples 6 --seed 1000";
  const Result whole = RunCli(ds + " --out " + p("one.arff"));
  ASSERT_EQ(whole.code, 0) << whole.out;
  const std::size_t at = whole.out.find("(from the first ");
  ASSERT_NE(at, std::string::npos) << whole.out;
  const int used = std::stoi(whole.out.substr(at + 16));
  EXPECT_GT(used, 6);
  // Too few runs: the merge says which run it lacks and how to get it; nothing is written.
  const std::string dirs = RunShards(ds + " --jobs 1 --runs " + std::to_string(used - 1), 2, d);
  Result m = RunCli(ds + " --merge" + dirs + " --out " + p("merged.arff"));
  EXPECT_EQ(m.code, 2);
  EXPECT_NE(m.out.find(": unit " + std::to_string(used - 1) + " is missing (shard "),
            std::string::npos)
      << m.out;
  EXPECT_NE(m.out.find("samples before it: run the shards again with --runs " +
                       std::to_string(used) + " or more"),
            std::string::npos)
      << m.out;
  EXPECT_FALSE(std::filesystem::exists(d / "merged.arff"));
  // Started again with more runs, each shard does only the runs it lacks.
  const int more = used + 3;
  int computed = 0;
  for (int i = 0; i < 2; ++i) {
    const Result r = RunCli(ds + " --runs " + std::to_string(more) + " --shard " +
                            std::to_string(i) + "/2 --out " + p("p" + std::to_string(i)));
    ASSERT_EQ(r.code, 0) << r.out;
    const std::size_t c = r.out.find("computed ");
    ASSERT_NE(c, std::string::npos) << r.out;
    computed += std::stoi(r.out.substr(c + 9));
  }
  EXPECT_EQ(computed, more - (used - 1));
  m = RunCli(ds + " --merge" + dirs + " --out " + p("merged.arff"));
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_GT(Slurp(d / "one.arff").size(), 300u);
  EXPECT_TRUE(Slurp(d / "one.arff") == Slurp(d / "merged.arff"));
  EXPECT_NE(m.out.find("(from the first " + std::to_string(used) + " runs)"), std::string::npos);
  // A lost run is computed again alone.
  std::filesystem::remove(d / "p1" / "units" / "00000003.json");
  const Result again =
      RunCli(ds + " --runs " + std::to_string(more) + " --shard 1/2 --out " + p("p1"));
  EXPECT_NE(again.out.find("computed 1 runs"), std::string::npos) << again.out;
  // Partials of other settings, and a shard without its share, are refused.
  Result r = RunCli("shapes dataset --scenario ru --samples 6 --seed 1001 --merge" + dirs +
                    " --out " + p("x.arff"));
  EXPECT_NE(r.out.find(p("p0") + ": does not belong to this merge (seed is 1000, not 1001)"),
            std::string::npos)
      << r.out;
  r = RunCli(ds + " --unbalanced --merge" + dirs + " --out " + p("x.arff"));
  EXPECT_NE(r.out.find("setting '--unbalanced' is"), std::string::npos) << r.out;
  r = RunCli(ds + " --shard 0/2 --out " + p("p9"));
  EXPECT_NE(r.out.find("--shard needs --runs"), std::string::npos) << r.out;
  r = RunCli(ds + " --shard 0/2 --runs 241 --out " + p("p9"));
  EXPECT_NE(r.out.find("--runs: must be 1 to 240 (40 x --samples) with --shard, not 241"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(std::filesystem::exists(d / "x.arff"));
}

const std::string kGrid = "experiment " + std::string(SV_DATA) +
                          "/weka/us60.arff --lr 0.3,0.9 --epochs 5,10 --runs 3 --folds 3 "
                          "--baseline 0.3,5";

TEST(Shards, ExperimentShardsMergeToTheUnshardedTables) {
  const auto d = TempDir("shard_experiment");
  const Result whole = RunCli(kGrid + " --out " + (d / "one").string());
  ASSERT_EQ(whole.code, 0) << whole.out;
  EXPECT_FALSE(std::filesystem::exists(d / "one" / "partial-0.json"));  // unsharded: as before
  std::filesystem::remove_all(d / "one" / "cells");
  std::filesystem::remove(d / "one" / "experiment.json");
  const std::string dirs = RunShards(kGrid, 3, d);
  const Result m = RunCli("experiment merge" + dirs + " --out " + (d / "merged").string());
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_GE(ExpectSameTree(d / "one", d / "merged"), 5);  // tables.md, cells.csv, results.json, ROC
  const std::string partial = Slurp(d / "p1" / "partial-1.json");
  EXPECT_NE(partial.find("\"shard\": \"1/3\""), std::string::npos) << partial;
  EXPECT_NE(partial.find("\"version\""), std::string::npos) << partial;
}

TEST(Shards, ExperimentMergeRefusesMissingUnitsAndForeignShards) {
  const auto d = TempDir("shard_experiment_refuse");
  const std::string dirs = RunShards(kGrid, 2, d);
  auto merge = [&](const std::string& args) {
    return RunCli("experiment merge " + args + " --out " + (d / "m").string());
  };
  Result r = merge((d / "p0").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("experiment merge: shard(s) 1/2 missing"), std::string::npos) << r.out;
  r = merge((d / "p0").string() + " " + (d / "p0").string() + " " + (d / "p1").string());
  EXPECT_NE(r.out.find("both are shard 0/2"), std::string::npos) << r.out;
  // A unit lost from shard 1: named, with the shard to run again.
  std::filesystem::path lost;
  for (const auto& e : std::filesystem::directory_iterator(d / "p1" / "cells")) lost = e.path();
  ASSERT_FALSE(lost.empty());
  std::filesystem::rename(lost, d / "lost.json");
  r = merge(dirs.substr(1));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("experiment merge: unit " + lost.filename().string() + " is missing from " +
                       (d / "p1").string() + " (shard 1/2"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(std::filesystem::exists(d / "m" / "tables.md"));
  std::filesystem::rename(d / "lost.json", lost);
  // A shard of another version of the code.
  std::string text = Slurp(d / "p1" / "partial-1.json");
  const std::size_t at = text.find("\"version\": \"") + 12;
  text.insert(at, "0.0-other-");
  std::ofstream(d / "p1" / "partial-1.json") << text;
  r = merge(dirs.substr(1));
  EXPECT_NE(
      r.out.find((d / "p1").string() + ": does not belong to this merge (version is 0.0-other-"),
      std::string::npos)
      << r.out;
  // ... which its shard, started again, will not resume either.
  r = RunCli(kGrid + " --shard 1/2 --out " + (d / "p1").string());
  EXPECT_NE(r.out.find(": holds a partial of other work (version is"), std::string::npos) << r.out;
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
