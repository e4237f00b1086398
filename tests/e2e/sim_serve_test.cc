// `sim serve` with MobileSim's simulator commands and several robots, driven by `robot run`:
// three ARIA-protocol clients on three ports at once, each placed by SIM_SET_POSE and reading
// its true pose back from SIMSTAT, both ends with a P3-DX parameter file.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "e2e_util.h"

namespace {

namespace fs = std::filesystem;
using sv::e2e::Result;
using sv::e2e::Shell;
using sv::e2e::Slurp;
using sv::e2e::TempDir;

// The first data row of odometry.csv whose true pose is filled in, as numbers (empty if none).
std::vector<double> FirstRowWithTruth(const fs::path& csv) {
  std::istringstream in(Slurp(csv));
  std::string row;
  std::getline(in, row);  // the header
  while (std::getline(in, row)) {
    if (row.ends_with(",,,")) continue;  // no SIMSTAT yet
    std::vector<double> out;
    std::istringstream cells(row);
    for (std::string c; std::getline(cells, c, ',');) out.push_back(std::stod(c));
    return out;
  }
  return {};
}

TEST(SimServe, ThreeAriaClientsOnThreePortsPlacedBySetPoseReadTheirTruePose) {
  const fs::path d = TempDir("sim_serve_three");
  Shell(std::string(SV_CLI) + " sim serve --robots 3 --port 0 --duration 5 --robot-params " +
        std::string(SV_DATA) + "/robots/p3dx.p --out " + (d / "srv").string() + " > " +
        (d / "serve.log").string() + " 2>&1 &");
  std::vector<std::string> ports;
  std::string log;
  for (int k = 0; k < 100 && ports.size() < 3; ++k) {  // until it says where the robots are
    Shell("sleep 0.1");
    log = Slurp(d / "serve.log");
    ports.clear();
    for (std::size_t at = 0; (at = log.find("127.0.0.1:", at)) != std::string::npos; at += 10) {
      const std::size_t end = log.find('\n', at);
      if (end == std::string::npos) break;
      ports.push_back(log.substr(at, end - at));
    }
  }
  ASSERT_EQ(ports.size(), 3u) << log;
  // Three clients at once, each put at its own place first.
  const char* poses[3] = {"3,2.2,0", "6,2.2,90", "9,2.2,-45"};
  std::string cmd;
  for (int i = 0; i < 3; ++i)
    cmd += std::string(SV_CLI) + " robot run --connect tcp:" + ports[static_cast<std::size_t>(i)] +
           " --controller wander --duration 2 --sim-set-pose " + poses[i] + " --robot-params " +
           SV_DATA + "/robots/p3dx.p --out " + (d / ("rr" + std::to_string(i))).string() + " > " +
           (d / ("rr" + std::to_string(i) + ".log")).string() + " 2>&1 & ";
  const Result all = Shell(cmd + "wait");
  ASSERT_EQ(all.code, 0) << all.out;
  const double want[3][3] = {{3, 2.2, 0}, {6, 2.2, 1.5707963}, {9, 2.2, -0.7853982}};
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    const fs::path rr = d / ("rr" + std::to_string(i));
    ASSERT_TRUE(fs::exists(rr / "run.json")) << Slurp(d / ("rr" + std::to_string(i) + ".log"));
    const nlohmann::json j = nlohmann::json::parse(Slurp(rr / "run.json"));
    EXPECT_TRUE(j["simulator"].get<bool>());
    EXPECT_EQ(j["robot"]["subclass"], "p3dx");  // from --robot-params, on both ends
    EXPECT_GT(j["link"]["sips"].get<int>(), 10);
    EXPECT_GT(j["link"]["sim_stat_packets"].get<int>(), 10);  // one before each SIP
    ASSERT_TRUE(j["true_pose"].is_object());
    // The wander rule drives for 2 s at most 0.6 m/s: the truth stays near where it was put,
    // and the odometry started at the origin.
    EXPECT_NEAR(j["true_pose"]["x_m"].get<double>(), want[i][0], 1.3);
    EXPECT_NEAR(j["true_pose"]["y_m"].get<double>(), want[i][1], 1.3);
    EXPECT_NE(Slurp(rr / "odometry.csv").find(",true_x_m,true_y_m,true_heading_rad\n"),
              std::string::npos);
    // The first sample with a truth: where SIM_SET_POSE put it (the wander rule has moved it
    // by at most a few centimetres), and the odometry at the origin.
    const std::vector<double> row = FirstRowWithTruth(rr / "odometry.csv");
    ASSERT_EQ(row.size(), 9u);
    EXPECT_NEAR(row[1], 0.0, 0.1);
    EXPECT_NEAR(row[6], want[i][0], 0.1);
    EXPECT_NEAR(row[7], want[i][1], 0.1);
    EXPECT_NEAR(row[8], want[i][2], 0.1);
  }
  for (int k = 0; k < 100 && !fs::exists(d / "srv" / "summary.json"); ++k)
    Shell("sleep 0.1");  // until the server's --duration is over
  const nlohmann::json srv = nlohmann::json::parse(Slurp(d / "srv" / "summary.json"));
  EXPECT_EQ(srv["sessions"].get<int>(), 3);
}

TEST(SimServe, AClientsMessageIsPrintedAndItsSimExitEndsTheServerWithItsCode) {
  const fs::path d = TempDir("sim_serve_exit");
  const std::string log = (d / "serve.log").string();
  // The client's bytes (docs/arcos.md): SIM_MESSAGE "bye" (0x2B, length 3) and SIM_EXIT 5.
  const std::string client =
      "python3 -c \"import socket,sys,time; s=socket.create_connection(('127.0.0.1', "
      "int(sys.argv[1]))); s.sendall(bytes.fromhex('FAFB08EE2B036279656AF2FAFB06EF3B0500F43B')); "
      "time.sleep(1)\" ";
  const Result r =
      Shell(std::string(SV_CLI) + " sim serve --port 0 --duration 20 > " + log +
            " 2>&1 & pid=$!; for i in $(seq 100); do grep -q '127.0.0.1:' " + log +
            " && break; sleep 0.1; done; port=$(grep -o '127.0.0.1:[0-9]*' " + log +
            " | head -1 | cut -d: -f2); " + client + "$port; wait $pid; echo exit=$?; cat " + log);
  EXPECT_NE(r.out.find("exit=5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("robot r0: bye\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("SIM_EXIT 5: the simulator exits"), std::string::npos) << r.out;
}

TEST(SimServe, BadPosesAndParameterFilesAreOneLineErrors) {
  const fs::path d = TempDir("sim_serve_bad");
  const Result pose = sv::e2e::RunCli(
      "robot run --connect tcp:127.0.0.1:9 --sim-set-pose 1,2 --out " + (d / "rr").string());
  EXPECT_NE(pose.code, 0);
  EXPECT_NE(pose.out.find("--sim-set-pose: expected X,Y,TH (m, m, degrees), got '1,2'"),
            std::string::npos)
      << pose.out;
  const Result missing =
      sv::e2e::RunCli("sim serve --port 0 --duration 1 --robot-params " + (d / "none.p").string());
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.out.find((d / "none.p").string() + ": cannot be read"), std::string::npos)
      << missing.out;
  {
    std::ofstream bad(d / "bad.p");
    bad << "Subclass x\nSonarUnit 0 1 2\n";
  }
  const Result parse =
      sv::e2e::RunCli("robot run --connect tcp:127.0.0.1:9 --out " + (d / "rr").string() +
                      " --robot-params " + (d / "bad.p").string());
  EXPECT_NE(parse.code, 0);
  EXPECT_NE(parse.out.find("bad.p:2: SonarUnit: expected 4 numbers"), std::string::npos)
      << parse.out;
  // A file the simulator cannot model, and one that cannot feed the controller.
  {
    std::ofstream none(d / "nosonar.p");
    none << "Subclass x\nRobotLength 500\nRobotWidth 400\n";
    std::ofstream four(d / "four.p");
    four << "Subclass x\nRobotLength 500\nRobotWidth 400\nSonarNum 4\nSonarUnit 0 100 100 90\n"
            "SonarUnit 1 100 50 30\nSonarUnit 2 100 -50 -30\nSonarUnit 3 100 -100 -90\n";
  }
  const Result nosonar = sv::e2e::RunCli("sim serve --port 0 --duration 1 --robot-params " +
                                         (d / "nosonar.p").string());
  EXPECT_NE(nosonar.code, 0);
  EXPECT_NE(nosonar.out.find("nosonar.p: SonarNum: the simulated robot needs at least one"),
            std::string::npos)
      << nosonar.out;
  const Result four = sv::e2e::RunCli("nav run --out " + (d / "nav").string() + " --robot-params " +
                                      (d / "four.p").string());
  EXPECT_NE(four.code, 0);
  EXPECT_NE(four.out.find("four.p: the controllers need 8 front sonars"), std::string::npos)
      << four.out;
}

}  // namespace
