// Controller profiles through the CLI: `nav profile show|diff`, --profile and --set on the
// commands that build a controller, their located errors, and the default results kept bit for
// bit (tests/golden/README.md).

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "e2e_util.h"

namespace {

namespace fs = std::filesystem;
using sv::e2e::Result;
using sv::e2e::RunCli;
using sv::e2e::Slurp;
using sv::e2e::TempDir;

nlohmann::json Golden(const std::string& name) {
  return nlohmann::json::parse(Slurp(fs::path(SV_GOLDEN) / name));
}

nlohmann::json Summary(const fs::path& dir) {
  nlohmann::json j = nlohmann::json::parse(Slurp(dir / "summary.json"));
  j.erase("wall_time_s");
  return j;
}

TEST(Profiles, ShowDiffAndTheShippedOnes) {
  Result r = RunCli("nav profile show");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, Slurp(fs::path(SV_DATA) / "profiles" / "default.yaml"));
  r = RunCli("nav profile show --profile paper --set speed.max_mps=0.3 --set teacher.avoid_m=2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\n  max_mps: 0.3  #"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n  avoid_m: 2  #"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n  predict: false  #"), std::string::npos) << r.out;
  r = RunCli("nav profile diff default paper");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out,
            "vision.predict: true -> false  (network input)\n"
            "vision.floor_scan.enabled: true -> false\n"
            "safety.enabled: true -> false\n"
            "safety.door_guard_m: 0.35 -> 0\n"
            "safety.floor_memory_m: 4 -> 0\n");
  r = RunCli("nav profile diff default webcam");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, "vision.floor_scan.learn_floor: false -> true\n");
  r = RunCli("nav profile diff default default");
  EXPECT_EQ(r.out, "the profiles are the same\n");
}

TEST(Profiles, BadProfilesAndSettingsAreLocatedOneLineErrors) {
  const fs::path d = TempDir("profile_bad");
  { std::ofstream(d / "p.yaml") << "# a wider door guard\nsafety:\n  door_gard_m: 0.4\n"; }
  const std::string out = " --out " + (d / "out").string();
  for (const std::string& cmd :
       {"nav eval --runs 1" + out, "nav run" + out,
        "nav collect --runs 1 --out " + (d / "x.arff").string(),
        "nav train --runs 1 --out " + (d / "m.json").string(), std::string("nav soak --duration 1"),
        "demo" + out, "nav figures" + out, "robot run --connect tcp:127.0.0.1:1" + out,
        std::string("nav profile show")}) {
    SCOPED_TRACE(cmd);
    Result r = RunCli(cmd + " --profile " + (d / "p.yaml").string());
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find((d / "p.yaml").string() +
                         ":3:3: safety.door_gard_m: unknown key (did you mean door_guard_m?)\n"),
              std::string::npos)
        << r.out;
    r = RunCli(cmd + " --set safety.door_guard_m=nan");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("--set safety.door_guard_m: must be a finite number, got 'nan'"),
              std::string::npos)
        << r.out;
  }
  const Result r = RunCli("nav eval --profile nowhere");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--profile: 'nowhere' is neither a shipped profile"), std::string::npos)
      << r.out;
}

// The experiments that were measured and not kept have no option; nav eval stays short.
TEST(Profiles, TheRemovedExperimentsHaveNoOptions) {
  const Result help = RunCli("nav eval --help");
  ASSERT_EQ(help.code, 0);
  const std::regex option("\n  -");
  const auto n = std::distance(std::sregex_iterator(help.out.begin(), help.out.end(), option),
                               std::sregex_iterator());
  // 20 controller and run options, --shard, --merge, --log-profile and --webcam.
  EXPECT_LE(n, 24) << help.out;
  for (const char* flag :
       {"--beside-clear",   "--echo-memory",  "--echo-memory-range", "--echo-memory-front",
        "--jamb-echo-near", "--echo-arc",     "--echo-arc-range",    "--escape-stall",
        "--dead-end-hold",  "--dead-end",     "--dead-end-circle",   "--dead-end-circle-range",
        "--square-depth",   "--edge-circles", "--sweep-echoes",      "--fault-mix",
        "--teacher-set",    "--door-guard",   "--no-safety",         "--no-predict"}) {
    EXPECT_EQ(help.out.find(std::string(flag) + " "), std::string::npos) << flag;
    // (Each command would also fail fast on its own if the flag were taken.)
    for (const char* cmd : {"nav eval --runs 0", "nav train --runs 0"}) {
      const Result r = RunCli(std::string(cmd) + " " + flag + " 1");
      EXPECT_NE(r.code, 0) << cmd << " " << flag;
      EXPECT_NE(r.out.find("The following arguments were not expected: 1 " + std::string(flag)),
                std::string::npos)
          << cmd << ": " << r.out;
    }
  }
}

// The default profile (and the paper's) give the results recorded before profiles existed,
// bit for bit: nav eval for every controller, under faults, a training run's weights, demo.
TEST(Profiles, DefaultResultsAreTheGoldenOnes) {
  const fs::path d = TempDir("profile_golden");
  auto eval = [&](const std::string& name, const std::string& args) {
    SCOPED_TRACE(name);
    const Result r = RunCli("nav eval --seed 1 --jobs 2 " + args + " --out " + (d / name).string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(Summary(d / name), Golden("nav-eval-" + name + ".json"));
  };
  for (const std::string c : {"fusion", "sonar-only", "vision-only", "teacher"})
    eval(c, "--controller " + c + " --runs 3");
  eval("fusion-hide-both", "--controller fusion --runs 2 --hide both");
  eval("fusion-dead-transducer-3", "--controller fusion --runs 2 --dead-transducer 3");
  eval("paper", "--controller fusion --runs 3 --profile paper");
  Result r = RunCli(
      "nav train --variant fusion --runs 2 --seed 1000 --dagger 1 --dagger-runs 1 --epochs 5 "
      "--jobs 2 --out " +
      (d / "m.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(Slurp(d / "m.json"))["mlp"], Golden("nav-train-fusion-mlp.json"));
  r = RunCli("demo --profile default --out " + (d / "demo").string());
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json demo = Summary(d / "demo");
  demo.erase("pictures");
  EXPECT_EQ(demo, Golden("demo-summary.json"));
}

}  // namespace
