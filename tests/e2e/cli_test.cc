// Runs the real CLI binary and checks what a user sees: files, JSON keys, errors, exit codes.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include "e2e_util.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using sv::e2e::Result;
using sv::e2e::RunCli;
using sv::e2e::Shell;
using sv::e2e::Slurp;
using sv::e2e::TempDir;

nlohmann::json WithoutWallKeys(nlohmann::json j) {
  for (auto it = j.begin(); it != j.end();) {
    it = it.key().find("wall") != std::string::npos ? j.erase(it) : std::next(it);
  }
  return j;
}

TEST(Cli, HelpEverywhere) {
  for (const char* sub : {"",
                          "sim",
                          "sim run",
                          "sim world",
                          "sim render",
                          "sim serve",
                          "robot",
                          "robot run",
                          "landmark",
                          "landmark detect",
                          "landmark floor",
                          "landmark eval",
                          "demo",
                          "nav",
                          "nav run",
                          "nav eval",
                          "nav collect",
                          "nav train",
                          "nav figures",
                          "nav soak",
                          "nav profile",
                          "nav profile show",
                          "nav profile diff",
                          "shapes",
                          "shapes features",
                          "shapes scenario",
                          "shapes dataset",
                          "shapes tables"}) {
    const Result r = RunCli(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub << r.out;
  }
}

TEST(Cli, SimRunWritesPicturesAndJsonForEveryBuiltinWorld) {
  for (const std::string world :
       {"builtin:corridor", "builtin:corridor-plain", "builtin:office", "random:3"}) {
    const fs::path out = TempDir("run_" + world.substr(world.find(':') + 1));
    const Result r =
        RunCli("sim run --world " + world + " --controller wander --duration 20 --seed 1 --out " +
               out.string() + " --json");
    ASSERT_EQ(r.code, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    for (const char* key :
         {"distance_m", "collisions", "min_clearance_m", "sim_time_s", "wall_time_s"}) {
      EXPECT_TRUE(j.contains(key)) << key;
    }
    EXPECT_DOUBLE_EQ(j["sim_time_s"].get<double>(), 20.0);
    EXPECT_GT(j["distance_m"].get<double>(), 1.0) << world;
    EXPECT_EQ(Slurp(out / "run.json"), j.dump(2) + "\n");
    EXPECT_EQ(Slurp(out / "trajectory.png").substr(1, 3), "PNG");
    EXPECT_NE(Slurp(out / "trajectory.svg").find("<svg"), std::string::npos);
  }
}

TEST(Cli, SameSeedGivesByteIdenticalOutputs) {
  const fs::path a = TempDir("det_a"), b = TempDir("det_b"), c = TempDir("det_c");
  for (const auto& [dir, seed] : {std::pair{a, 5}, std::pair{b, 5}, std::pair{c, 6}}) {
    ASSERT_EQ(RunCli("sim run --world random:9 --duration 30 --seed " + std::to_string(seed) +
                     " --robots 2 --out " + dir.string())
                  .code,
              0);
  }
  const auto ja = nlohmann::json::parse(Slurp(a / "run.json"));
  const auto jb = nlohmann::json::parse(Slurp(b / "run.json"));
  const auto jc = nlohmann::json::parse(Slurp(c / "run.json"));
  EXPECT_EQ(WithoutWallKeys(ja).dump(), WithoutWallKeys(jb).dump());
  EXPECT_NE(WithoutWallKeys(ja)["robots"].dump(), WithoutWallKeys(jc)["robots"].dump());
  EXPECT_EQ(Slurp(a / "trajectory.png"), Slurp(b / "trajectory.png"));
  EXPECT_EQ(Slurp(a / "trajectory.svg"), Slurp(b / "trajectory.svg"));
}

TEST(Cli, BadWorldFileIsOneClearLine) {
  const fs::path d = TempDir("bad");
  std::ofstream(d / "w.yaml") << "size: [5, 5]\nwalls:\n  - {from: [0, 0], to: [5, 0], width: 2}\n";
  const Result r = RunCli("sim run --world " + (d / "w.yaml").string() + " --out " + d.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "sonarvision: error: " + (d / "w.yaml").string() +
                       ":3:32: walls[0]: unknown key 'width' (expected one of: color, from, "
                       "height, texture, to)\n");
  const Result missing = RunCli("sim run --world /nonexistent/w.yaml");
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(missing.out, "sonarvision: error: /nonexistent/w.yaml: cannot open world file\n");
  const Result ctrl = RunCli("sim run --controller dance --out " + d.string());
  EXPECT_EQ(ctrl.code, 2);
  EXPECT_NE(ctrl.out.find("unknown controller 'dance'"), std::string::npos);
  const Result garbage = RunCli("sim world " + (d / "nothing").string());
  EXPECT_EQ(garbage.code, 2);
}

TEST(Cli, WorldCommandDescribesAndDumps) {
  const Result r = RunCli("sim world builtin:corridor --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["doors"].get<int>(), 1);
  EXPECT_EQ(j["landmarks"].get<int>(), 1);
  const Result y = RunCli("sim world random:4 --yaml");
  EXPECT_EQ(y.code, 0);
  EXPECT_NE(y.out.find("# random world, seed 4"), std::string::npos);
}

/// An ARIA map of `rooms` x `rooms` 4 m rooms with 1 m doorways: 4 lines and 60 points each.
std::string AriaBuilding(int rooms) {
  std::ostringstream s;
  s << "2D-Map\nResolution: 100\nCairn: Dock 2000 2000 0 \"\" ICON \"dock\"\n"
    << "Cairn: Goal 6000 6000 0 \"\" ICON \"room 1 1\"\nLINES\n";
  for (int i = 0; i < rooms; ++i) {
    for (int j = 0; j < rooms; ++j) {
      const int x = i * 4000, y = j * 4000;
      s << x << " " << y << " " << x + 1500 << " " << y << "\n"
        << x + 2500 << " " << y << " " << x + 4000 << " " << y << "\n"
        << x << " " << y << " " << x << " " << y + 1500 << "\n"
        << x << " " << y + 2500 << " " << x << " " << y + 4000 << "\n";
    }
  }
  s << "DATA\n";
  for (int i = 0; i < rooms * rooms; ++i) {
    for (int k = 0; k < 60; ++k) {
      s << (i / rooms) * 4000 + 3050 + (k % 10) * 100 << " "
        << (i % rooms) * 4000 + 3050 + (k / 10) * 100 << "\n";
    }
  }
  return s.str();
}

TEST(Cli, AriaMapsAreWorlds) {
  const fs::path d = TempDir("aria");
  const std::string map = (d / "building.map").string();
  std::ofstream(map) << AriaBuilding(19);  // 1444 lines, 21660 points
  const Result w = RunCli("sim world " + map + " --json");
  ASSERT_EQ(w.code, 0) << w.out;
  const auto j = nlohmann::json::parse(w.out);
  EXPECT_EQ(j["walls"].get<int>(), 1444);
  EXPECT_EQ(j["robots"].get<int>(), 1);  // at the Dock
  const Result y = RunCli("sim world " + map + " --yaml");
  ASSERT_EQ(y.code, 0);
  EXPECT_NE(y.out.find("# from an ARIA map; 21660 DATA points"), std::string::npos);
  const Result run = RunCli("sim run --world " + map +
                            " --robots 20 --controller wander --duration 5 --seed 1 --json --out " +
                            (d / "sim").string());
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_EQ(nlohmann::json::parse(Slurp(d / "sim" / "run.json"))["robots"].size(), 21u);
  const Result nav =
      RunCli("nav run --world " + map + " --max-time 5 --json --out " + (d / "nav").string());
  ASSERT_EQ(nav.code, 0) << nav.out;
  std::ofstream(d / "bad.map") << "2D-Map\nLINES\n0 0 1000\n";
  const Result bad = RunCli("sim run --world " + (d / "bad.map").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.out, "sonarvision: error: " + (d / "bad.map").string() +
                         ":3: LINES: expected 4 numbers (mm), got 3\n");
}

// The visual sonar on a rendered view of builtin:door's end wall, 1.9 m ahead of the camera:
// its foot either side of the 0.75 m door (2.225-2.975 m; the camera at y = 2.2).
TEST(Cli, RenderThenScanTheFloor) {
  const fs::path d = TempDir("floor");
  ASSERT_EQ(
      RunCli("sim render --world builtin:door --pose 10,2.2,0 --out " + (d / "f.png").string())
          .code,
      0);
  const Result r = RunCli("landmark floor " + (d / "f.png").string() + " --json --annotate " +
                          (d / "a.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_GT(j["feet"].size(), 30u);
  for (const auto& p : j["feet"]) {
    EXPECT_NEAR(p["depth_m"].get<double>(), 1.9, 0.04);
    const double y = 2.2 + p["left_m"].get<double>();
    EXPECT_FALSE(y > 2.235 && y < 2.965) << y;
  }
  EXPECT_EQ(j["near_columns"].get<int>(), 0);
  // The floor 1.2 m ahead: its colour (120, 114, 104 RGB) shaded by 1 / (1 + 0.03 d).
  const std::vector<int> bottom = j["bottom_bgr"].get<std::vector<int>>();
  ASSERT_EQ(bottom.size(), 3u);
  EXPECT_NEAR(bottom[0], 100, 2);
  EXPECT_NEAR(bottom[1], 110, 2);
  EXPECT_NEAR(bottom[2], 116, 2);
  EXPECT_TRUE(fs::exists(d / "a.png"));
  // Another floor colour: the floor itself is then a wall in every column.
  const auto other = nlohmann::json::parse(
      RunCli("landmark floor " + (d / "f.png").string() + " --json --floor-bgr 200 50 50").out);
  EXPECT_TRUE(other["feet"].empty());
  EXPECT_EQ(other["near_columns"].get<int>(), 80);
  const Result bad = RunCli("landmark floor " + (d / "f.png").string() + " --floor-bgr 1 2 300");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.out, "sonarvision: error: floor_scan.floor_bgr: each channel must be 0..255\n");
}

TEST(Cli, RenderThenDetectTheLandmark) {
  const fs::path d = TempDir("render");
  const Result r = RunCli("sim render --world builtin:corridor --pose 16.4,1.35,0 --out " +
                          (d / "f.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const Result det = RunCli("landmark detect " + (d / "f.png").string() + " --json --annotate " +
                            (d / "a.png").string());
  ASSERT_EQ(det.code, 0) << det.out;
  const auto j = nlohmann::json::parse(det.out);
  EXPECT_EQ(j["found"], "pair");
  EXPECT_EQ(j["circles"].size(), 2u);
  EXPECT_NEAR(j["range_m"].get<double>(), 3.5, 0.2);
  EXPECT_TRUE(fs::exists(d / "a.png"));
  // A view without the landmark.
  ASSERT_EQ(RunCli("sim render --world builtin:corridor-plain --pose 16.4,1.35,0 --out " +
                   (d / "g.png").string())
                .code,
            0);
  const auto none =
      nlohmann::json::parse(RunCli("landmark detect " + (d / "g.png").string() + " --json").out);
  EXPECT_EQ(none["found"], "none");
  EXPECT_TRUE(none["circles"].empty());
  // Unreadable input: one clear line.
  std::ofstream(d / "bad.png") << "not a png";
  const Result bad = RunCli("landmark detect " + (d / "bad.png").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.out,
            "sonarvision: error: " + (d / "bad.png").string() + ": not a readable image\n");
  const Result pose = RunCli("sim render --pose 1,2 --out " + (d / "x.png").string());
  EXPECT_EQ(pose.code, 2);
  EXPECT_EQ(pose.out, "sonarvision: error: --pose: expected x,y,heading_deg, got '1,2'\n");
}

TEST(Cli, SimRunRecordsCameraFrames) {
  const fs::path d = TempDir("record");
  const Result r = RunCli("sim run --world builtin:corridor --duration 2 --json --out " +
                          d.string() + " --record " + (d / "frames").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  // 2 s at 15 Hz: frames for t = 1/15 s .. 2 s (the first after the first step).
  EXPECT_GE(j["frames_recorded"].get<int>(), 29);
  EXPECT_LE(j["frames_recorded"].get<int>(), 31);
  EXPECT_TRUE(fs::exists(d / "frames" / "frame_000000.png"));
}

TEST(Cli, LandmarkEvalReportsDetectionDistance) {
  const fs::path d = TempDir("leval");
  const Result r =
      RunCli("landmark eval --world builtin:corridor --runs 2 --seed 3 --json --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GE(j["first_detection_m"].get<double>(), 3.0);
  EXPECT_LE(j["first_detection_m"].get<double>(), 4.5);
  EXPECT_LE(j["false_positive_rate"].get<double>(), 0.01);
  EXPECT_TRUE(fs::exists(d / "detection_rate.png"));
  EXPECT_TRUE(fs::exists(d / "landmark_eval.json"));
}

TEST(Cli, MlpCrossValidationTrainAndPredict) {
  const std::string data = std::string(SV_DATA) + "/weka/us60.arff";
  const Result r = RunCli("mlp cv " + data + " --lr 0.9 --epochs 25 --folds 10 --seed 1 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"percent_correct", "mean_absolute_error", "relative_absolute_error",
                          "weighted_f_measure", "weighted_auc", "confusion_matrix"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(j["percent_correct"].get<double>(), 70.0);  // Weka 3.6 prints 70 %
  const Result text = RunCli("mlp cv " + data);
  EXPECT_NE(text.out.find("Mean absolute error                 0.3198"), std::string::npos)
      << text.out;
  const fs::path d = TempDir("mlp");
  ASSERT_EQ(RunCli("mlp train " + data + " --epochs 50 --model " + (d / "m.json").string()).code,
            0);
  const Result p =
      RunCli("mlp predict " + data + " --model " + (d / "m.json").string() + " --json");
  ASSERT_EQ(p.code, 0) << p.out;
  const auto pj = nlohmann::json::parse(p.out);
  EXPECT_EQ(pj["predictions"].size(), 60u);
  EXPECT_GT(pj["correct"].get<int>(), 40);
  std::ofstream(d / "bad.arff")
      << "@relation r\n@attribute a numeric\n@attribute c {x,y}\n@data\n1,z\n";
  const Result bad = RunCli("mlp cv " + (d / "bad.arff").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.out, "sonarvision: error: " + (d / "bad.arff").string() +
                         ":5: attribute 'c': 'z' is not one of its values\n");
  std::ofstream(d / "m2.json") << "{\"format\": \"something else\"}";
  const Result badm = RunCli("mlp predict " + data + " --model " + (d / "m2.json").string());
  EXPECT_EQ(badm.code, 2);
  EXPECT_NE(badm.out.find("not a sonarvision MLP model"), std::string::npos);
}

TEST(Cli, ExperimentShardsResumeAndMerge) {
  const std::string data = std::string(SV_DATA) + "/weka/us60.arff";
  const fs::path a = TempDir("exp_a"), b = TempDir("exp_b"), m = TempDir("exp_m");
  const std::string grid =
      "experiment " + data + " --lr 0.3,0.9 --epochs 25,50 --runs 2 --folds 5 ";
  const Result r0 = RunCli(grid + "--shard 0/2 --out " + a.string());
  ASSERT_EQ(r0.code, 0) << r0.out;
  EXPECT_NE(r0.out.find("computed 2 units"), std::string::npos) << r0.out;
  EXPECT_NE(r0.out.find("2 units still missing"), std::string::npos) << r0.out;
  ASSERT_EQ(RunCli(grid + "--shard 1/2 --jobs 2 --out " + b.string()).code, 0);
  // Resume: nothing left to do for shard 0.
  const Result again = RunCli(grid + "--shard 0/2 --out " + a.string());
  EXPECT_NE(again.out.find("computed 0 units"), std::string::npos) << again.out;
  const Result merged =
      RunCli("experiment merge " + a.string() + " " + b.string() + " --out " + m.string());
  ASSERT_EQ(merged.code, 0) << merged.out;
  const auto j = nlohmann::json::parse(Slurp(m / "results.json"));
  EXPECT_EQ(j["cells"].size(), 4u);
  EXPECT_TRUE(j["missing_units"].empty());
  const std::string md = Slurp(m / "tables.md");
  EXPECT_NE(md.find("| Success rate (%) [LR = 0.9] |"), std::string::npos);
  EXPECT_NE(md.find("Relative Absolute Error (%)"), std::string::npos);
  EXPECT_TRUE(fs::exists(m / "roc_us60.png"));
  EXPECT_TRUE(fs::exists(m / "cells.csv"));
  const Result bad = RunCli("experiment merge " + TempDir("exp_none").string());
  EXPECT_EQ(bad.code, 2);
}

TEST(Cli, DemoRunsTheFusionControllerThroughTheDoor) {
  const fs::path d = TempDir("demo");
  const Result r = RunCli("demo --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("door            passed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("collisions      0"), std::string::npos) << r.out;
  for (const char* f : {"fig8.png", "fig10.png"}) EXPECT_EQ(Slurp(d / f).substr(1, 3), "PNG");
  for (const char* f : {"fig8.svg", "fig10.svg"})
    EXPECT_NE(Slurp(d / f).find("<svg"), std::string::npos);
  const auto j = nlohmann::json::parse(Slurp(d / "summary.json"));
  EXPECT_TRUE(j["runs"]["builtin:door"]["door_passed"].get<bool>());
  EXPECT_LT(j["runs"]["builtin:door-plain"]["centre_offset_mean_m"].get<double>(), 0.2);
}

TEST(Cli, NavEvalReportsTheContractKeys) {
  const fs::path d = TempDir("nav_eval");
  const Result r = RunCli(
      "nav eval --world random --scenario door --runs 2 --controller fusion "
      "--seed 3 --out " +
      d.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("door_pass_rate"));
  ASSERT_TRUE(j.contains("collisions"));
  EXPECT_GE(j["door_pass_rate"].get<double>(), 0.0);
  EXPECT_LE(j["door_pass_rate"].get<double>(), 1.0);
  EXPECT_EQ(j["door_runs"].get<int>(), 2);
  EXPECT_TRUE(fs::exists(d / "summary.md"));
  EXPECT_TRUE(fs::exists(d / "nav-door-3.png"));  // the first runs' pictures
  EXPECT_TRUE(fs::exists(d / "nav-door-4.png"));
  const auto full = nlohmann::json::parse(Slurp(d / "summary.json"));
  EXPECT_EQ(full["runs_detail"].size(), 2u);
}

// Figs. 7a and 7b: the landmark's circles hidden. The robot comes to the wall with no door
// known, and the sonar does not hear the jambs of the door it turns to. The floor memory
// (processor A's visual sonar: the jambs' feet, seen from 1.2-3 m) keeps it off them, and in
// seed 2 it finds its way through untouched. Without the memory the same runs touch a jamb
// (with the default model, all of seeds 1..8 do with both circles hidden).
TEST(Cli, NavRunWithTheLandmarkHiddenKeepsOffTheJambsItSaw) {
  for (const std::string hide : {"both", "right"}) {
    SCOPED_TRACE(hide);
    const std::string run = "nav run --world builtin:door --seed 2 --json --hide " + hide;
    Result r = RunCli(run);
    ASSERT_EQ(r.code, 0) << r.out;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["collisions"].get<int>(), 0);
    EXPECT_TRUE(j["door_passed"].get<bool>());
    EXPECT_GE(j["safety_interventions"].get<int>(), 1);
    r = RunCli(run + " --set safety.floor_memory_m=0");
    ASSERT_EQ(r.code, 0) << r.out;
    j = nlohmann::json::parse(r.out);
    EXPECT_GE(j["collisions"].get<int>(), 1);
  }
}

TEST(Cli, NavRunCollectTrainAndUseAModel) {
  const fs::path d = TempDir("nav_train");
  Result r = RunCli("nav run --controller teacher --world builtin:door --json --out " +
                    (d / "run").string());
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["door_passed"].get<bool>());
  EXPECT_DOUBLE_EQ(j["door_pass_rate"].get<double>(), 1.0);
  {
    // Every row of the ticks CSV has the header's columns (the 8 ranges last).
    std::istringstream ticks(Slurp(d / "run" / "ticks.csv"));
    std::string line;
    ASSERT_TRUE(std::getline(ticks, line));
    EXPECT_EQ(line.rfind("t_s,x_m,y_m", 0), 0u);
    EXPECT_NE(line.find(",contacts,range0_m,"), std::string::npos);
    const auto columns = std::count(line.begin(), line.end(), ',');
    int rows = 0;
    while (std::getline(ticks, line)) {
      ++rows;
      ASSERT_EQ(std::count(line.begin(), line.end(), ','), columns) << "row " << rows;
    }
    EXPECT_GT(rows, 50);
  }
  r = RunCli("nav collect --runs 1 --scenario door --out " + (d / "data.arff").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(Slurp(d / "data.arff").find("@attribute vr_t2 numeric"), std::string::npos);
  r = RunCli("nav train --data " + (d / "data.arff").string() +
             " --variant sonar-only --epochs 3 --out " + (d / "m.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  // Trained under a changed profile: the model records the whole effective profile, `nav
  // profile show --model` prints it, and a run whose profile differs from it in a field of
  // the network's inputs says so.
  r = RunCli(
      "nav train --variant sonar-only --runs 1 --dagger 0 --epochs 2 --set safety.door_guard_m=0.4 "
      "--set vision.predict=false --out " +
      (d / "m2.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto prov = nlohmann::json::parse(Slurp(d / "m2.json"))["provenance"];
  EXPECT_EQ(prov["profile"]["safety"]["door_guard_m"], 0.4);
  EXPECT_EQ(prov["profile"]["vision"]["predict"], false);
  EXPECT_EQ(prov["profile"]["teacher"]["avoid_m"], 1.8);  // every key, not only those given
  r = RunCli("nav profile show --model " + (d / "m2.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\n  door_guard_m: 0.4  #"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n  predict: false  #"), std::string::npos) << r.out;
  r = RunCli("nav run --controller sonar-only --model " + (d / "m2.json").string() +
             " --world builtin:door --max-time 2 --out " + (d / "run4").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("vision.predict: the model was trained with false, this run has true"),
            std::string::npos)
      << r.out;
  r = RunCli("nav run --controller sonar-only --model " + (d / "m2.json").string() +
             " --world builtin:door --max-time 2 --set vision.predict=false --out " +
             (d / "run5").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("note:"), std::string::npos) << r.out;
  r = RunCli("nav run --controller sonar-only --model " + (d / "m.json").string() +
             " --world builtin:door --max-time 5 --json --out " + (d / "run2").string());
  ASSERT_EQ(r.code, 0) << r.out;
  // A model of one variant is refused for another.
  r = RunCli("nav run --controller fusion --model " + (d / "m.json").string() +
             " --world builtin:door --max-time 5 --out " + (d / "run3").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("a 'sonar-only' model, not 'fusion'"), std::string::npos) << r.out;
  r = RunCli("nav run --controller teacher --dead-transducer 9 --out " + (d / "x").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--dead-transducer"), std::string::npos) << r.out;
}

}  // namespace

namespace {

TEST(Cli, ShapesFeaturesOfPhotosBothImplementationsAgree) {
  const fs::path d = TempDir("shapes");
  // A dark triangle and a dark box on a light floor, 640x480 (resized to 320x240).
  cv::Mat tri(480, 640, CV_8UC3, cv::Scalar(225, 230, 235));
  const std::vector<cv::Point> pts{{320, 80}, {150, 400}, {490, 400}};
  cv::fillConvexPoly(tri, pts, cv::Scalar(40, 30, 140));
  cv::imwrite((d / "tri.png").string(), tri);
  cv::Mat box(240, 320, CV_8UC3, cv::Scalar(225, 230, 235));
  cv::rectangle(box, cv::Point(100, 70), cv::Point(220, 190), cv::Scalar(140, 60, 20), cv::FILLED);
  cv::imwrite((d / "box.png").string(), box);
  const std::string imgs = (d / "tri.png").string() + " " + (d / "box.png").string();
  const Result fast =
      RunCli("shapes features " + imgs + " --json --stages " + (d / "stages").string());
  ASSERT_EQ(fast.code, 0) << fast.out;
  const Result ref = RunCli("shapes features " + imgs + " --json --impl reference");
  ASSERT_EQ(ref.code, 0) << ref.out;
  const auto jf = nlohmann::json::parse(fast.out), jr = nlohmann::json::parse(ref.out);
  ASSERT_EQ(jf.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(jf[i]["features"].size(), 13u);
    EXPECT_EQ(jf[i]["features"], jr[i]["features"]);
    EXPECT_EQ(jf[i]["cells"], jr[i]["cells"]);
    EXPECT_EQ(jf[i]["object"], "dark");
  }
  EXPECT_EQ(jf[0]["resized"], true);
  // The box: every row difference but its top and bottom edges is 0; the triangle widens.
  EXPECT_EQ(jf[1]["features"][11].get<int>(), 9);
  EXPECT_LT(jf[0]["features"][11].get<int>(), 9);
  for (const char* stage : {"a_colour", "b_gray", "c_kmeans", "d_binary", "e_dilated", "f_cells"}) {
    EXPECT_TRUE(fs::exists(d / "stages" / (std::string("tri_") + stage + ".png"))) << stage;
  }
  std::ofstream(d / "bad.png") << "not a png";
  const Result bad = RunCli("shapes features " + (d / "bad.png").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.out,
            "sonarvision: error: " + (d / "bad.png").string() + ": not a readable image\n");
  EXPECT_EQ(RunCli("shapes features " + imgs + " --impl slow").code, 2);
}

}  // namespace

namespace {

TEST(Cli, ShapesScenariosDatasetsAndTables) {
  const fs::path d = TempDir("shapes_scenarios");
  const Result ruc =
      RunCli("shapes scenario ruc --runs 4 --seed 1 --json --out " + (d / "ruc").string());
  ASSERT_EQ(ruc.code, 0) << ruc.out;
  const auto j = nlohmann::json::parse(ruc.out);
  for (const char* key : {"runs", "objects_found", "stops_at_distance", "representations_acquired",
                          "correct", "collisions"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["runs"], 4);
  EXPECT_GE(j["objects_found"].get<int>(), 2);
  EXPECT_NE(j["model"], "");  // the shipped 13-7-2 classifier
  EXPECT_TRUE(fs::exists(d / "ruc" / "summary.json"));
  EXPECT_TRUE(fs::exists(d / "ruc" / "run-1.png"));
  const Result ru =
      RunCli("shapes scenario ru --runs 3 --seed 1 --json --out " + (d / "ru").string());
  ASSERT_EQ(ru.code, 0) << ru.out;
  // A dataset from runs, then the tables from it (a tiny grid).
  const Result ds = RunCli("shapes dataset --scenario ruc --samples 10 --seed 7 --out " +
                           (d / "img.arff").string());
  ASSERT_EQ(ds.code, 0) << ds.out;
  const std::string arff = Slurp(d / "img.arff");
  EXPECT_NE(arff.find("@attribute class {triangle,rectangle}"), std::string::npos) << arff;
  const Result tb =
      RunCli("shapes tables --image " + (d / "img.arff").string() + " --ultrasonic " +
             std::string(SV_DATA) + "/shapes/ultrasonic.arff --epochs 25,50 --runs 2 --out " +
             (d / "tables").string());
  ASSERT_EQ(tb.code, 0) << tb.out;
  const std::string paper = Slurp(d / "tables" / "paper.md");
  EXPECT_NE(paper.find("Table 6"), std::string::npos);
  EXPECT_NE(paper.find("(91.10)"), std::string::npos);  // the paper's value beside ours
  EXPECT_EQ(RunCli("shapes scenario rx --out " + (d / "x").string()).code, 2);
  const Result rc = RunCli("shapes scenario rc --cascade " + (d / "none.xml").string() + " --out " +
                           (d / "rc").string());
  EXPECT_EQ(rc.code, 2);
  EXPECT_NE(rc.out.find("not a loadable cascade"), std::string::npos) << rc.out;
}

}  // namespace

namespace {

TEST(Cli, CascadeSamplesTrainDetectEvalAndRc) {
  const fs::path d = TempDir("cascade");
  const Result s = RunCli(
      "cascade samples --per-class 30 --negatives 30 --seed 3 --width 16 --height 12 --out " +
      (d / "samples").string());
  ASSERT_EQ(s.code, 0) << s.out;
  EXPECT_NE(s.out.find("wrote 120 positives"), std::string::npos) << s.out;
  const Result t = RunCli("cascade train --pos " + (d / "samples" / "pos").string() + " --neg " +
                          (d / "samples" / "neg").string() +
                          " --stages 3 --width 16 --height 12 --out " + (d / "c.xml").string());
  ASSERT_EQ(t.code, 0) << t.out;
  EXPECT_NE(t.out.find("stage  1:"), std::string::npos) << t.out;
  ASSERT_EQ(
      RunCli("sim render --world shapes:3 --pose 1.5,1.5,0 --out " + (d / "f.png").string()).code,
      0);
  const Result det = RunCli("cascade detect --cascade " + (d / "c.xml").string() + " " +
                            (d / "f.png").string() + " --json --annotate " + (d / "ann").string());
  ASSERT_EQ(det.code, 0) << det.out;
  EXPECT_TRUE(nlohmann::json::parse(det.out).contains("detections"));
  const Result ev = RunCli("cascade eval --cascade " + (d / "c.xml").string() +
                           " --scenes 5 --json --out " + (d / "eval").string());
  ASSERT_EQ(ev.code, 0) << ev.out;
  EXPECT_EQ(nlohmann::json::parse(ev.out)["curve"].size(), 11u);
  // A positive of the wrong size is one clear line naming the file.
  const Result bad = RunCli("cascade train --pos " + (d / "samples" / "neg").string() + " --neg " +
                            (d / "samples" / "neg").string() + " --out " + (d / "x.xml").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("0000.png: 320x240, expected 32x24"), std::string::npos) << bad.out;
  // Rc with the shipped cascade.
  const Result rc =
      RunCli("shapes scenario rc --runs 2 --seed 1 --json --out " + (d / "rc").string());
  ASSERT_EQ(rc.code, 0) << rc.out;
  EXPECT_EQ(nlohmann::json::parse(rc.out)["runs"], 2);
}

}  // namespace
