// Processor C's cycle (p50/p99 latency), A's time per frame, B's per ring, and closed-loop
// navigation runs in virtual time (x real time per core), each beside its baseline.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

#include "sonarvision/core/rng.h"
#include "sonarvision/fusion/mlp_policy.h"
#include "sonarvision/fusion/processors.h"
#include "sonarvision/fusion/teacher.h"
#include "sonarvision/nav/nav_eval.h"
#include "sonarvision/nav/nav_run.h"
#include "sonarvision/nav/nav_worlds.h"
#include "sonarvision/sim/camera.h"
#include "sonarvision/sim/world_io.h"

namespace sv::bench {
namespace {

// A 36-15-1 network of the default model's shape, trained briefly on random inputs (the
// cycle's cost does not depend on the weights).
const MlpPolicy& Network() {
  static const MlpPolicy p = [] {
    Dataset d = NavDatasetHeader("fusion");
    Rng rng(1);
    const std::vector<int> all = InputSubset("fusion");
    for (int i = 0; i < 200; ++i) {
      FusionInputs x{};
      for (double& v : x) v = rng.Uniform(-1, 1);
      d.rows.push_back(NavDatasetRow(all, x, x[0] - x[8]));
      d.weights.push_back(1.0);
    }
    MlpConfig c = DefaultNavMlpConfig();
    c.epochs = 2;
    return MlpPolicy(Mlp::Train(d, c), "fusion");
  }();
  return p;
}

std::vector<RangeFix> Rings(int n) {
  Rng rng(4);
  std::vector<RangeFix> v(static_cast<std::size_t>(n));
  for (RangeFix& r : v) {
    for (int i = 0; i < 8; ++i) {
      r.range_m[static_cast<std::size_t>(i)] = rng.Uniform(0.3, 5.0);
      r.valid[static_cast<std::size_t>(i)] = true;
    }
  }
  return v;
}

// What of the safety layer a cycle benchmark runs.
enum class Safety {
  kDefault,             // the default profile's
  kWithoutFloorMemory,  // the same without the floor memory
  kMinimal,  // the door guard alone: no door memory, corner margin, arc check, jamb echoes,
             // echo joins or floor memory, jambs placed where the frame saw them
};

// One C cycle: encode, history, policy, speed rule, safety (by default: the door guard with its
// memory and the jambs moved by odometry, jamb echoes, corner margin, arc check, echo joins,
// floor memory, escape; the fixes carry a pose moving 4 cm a tick). Counters: p50/p99 in
// microseconds. Every other tick brings A's fix, which carries the visual sonar's scan of a
// wall across the way at x = 6 m, as the robot drives from x = 2.5 m to 5.5 m and over again:
// a foot every 2 cm across the view while the wall is 1.2-3 m from the camera. `landmark`
// false: the fix sees no landmark, so no door is known and the floor memory's points (the
// wall's, once under the view) are checked.
void CycleBench(benchmark::State& state, SteeringPolicy& policy, Safety safety = Safety::kDefault,
                bool landmark = true) {
  const bool minimal = safety == Safety::kMinimal;
  FusionConfig config;
  if (safety != Safety::kDefault) config.safety.floor_memory_m = 0.0;
  if (minimal) {
    config.safety.join_range_m = 0.0;
    config.safety.jamb_echo_half_angle_rad = 0.0;
    config.safety.door_guard_half_width_m = 0.30;
    config.safety.door_memory_s = 0.0;
    config.safety.arc_reaction_s = 0.0;
    config.speed.corner_margin_m = 0.0;
  }
  FusionProcessor c(config, &policy);
  const auto rings = Rings(256);
  LandmarkFix l;
  l.source = LandmarkSource::kDetected;
  l.left_uv = {-0.2, -0.1};
  l.right_uv = {0.2, -0.1};
  l.depth_m = 3.0;
  if (!landmark) l.source = LandmarkSource::kNone;
  l.floor.scanned = true;
  l.floor.camera_x_m = 0.1;
  l.floor.near_depth_m = 1.2;
  l.floor.far_depth_m = 3.0;
  l.floor.half_fov_rad = 0.42;
  auto pose_at = [](std::size_t i) {
    return Pose2{2.5 + 0.04 * static_cast<double>(i % 75), 0, 0};
  };
  auto wall_scan = [&](const Pose2& p) {
    l.floor.points_m.clear();
    const double depth = 6.0 - p.x_m - l.floor.camera_x_m;
    if (depth < l.floor.near_depth_m || depth > l.floor.far_depth_m) return;
    for (double y = -1.2; y <= 1.2; y += 0.02)
      if (std::abs(std::atan2(y, depth)) <= l.floor.half_fov_rad)
        l.floor.points_m.push_back({depth + l.floor.camera_x_m, y});
  };
  std::vector<double> us;
  us.reserve(1 << 20);
  std::size_t i = 0;
  for (auto _ : state) {
    RangeFix r = rings[i & 255];
    const TimePoint now = TimePoint(std::chrono::milliseconds(100 * static_cast<int>(i)));
    r.stamp = now;
    r.odometry_pose = pose_at(i);
    l.stamp = now;
    if (!minimal) l.odometry_pose = r.odometry_pose;
    wall_scan(*r.odometry_pose);
    const auto t0 = std::chrono::steady_clock::now();
    const FusionStep s = c.Step(r, (i & 1) ? std::optional<LandmarkFix>(l) : std::nullopt, now);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(s.command);
    if (us.size() < us.capacity())
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    ++i;
  }
  std::sort(us.begin(), us.end());
  if (!us.empty()) {
    state.counters["p50_us"] = us[us.size() / 2];
    state.counters["p99_us"] = us[us.size() * 99 / 100];
  }
}

void BM_FusionCycle_Mlp(benchmark::State& state) {
  MlpPolicy p = Network();
  CycleBench(state, p);
}
BENCHMARK(BM_FusionCycle_Mlp);

// Baseline: the door guard alone (Safety::kMinimal).
void BM_FusionCycle_MlpMinimalSafety(benchmark::State& state) {
  MlpPolicy p = Network();
  CycleBench(state, p, Safety::kMinimal);
}
BENCHMARK(BM_FusionCycle_MlpMinimalSafety);

// Baseline: the default safety layer without the floor memory.
void BM_FusionCycle_MlpWithoutFloorMemory(benchmark::State& state) {
  MlpPolicy p = Network();
  CycleBench(state, p, Safety::kWithoutFloorMemory);
}
BENCHMARK(BM_FusionCycle_MlpWithoutFloorMemory);

// No landmark, so no door known: the floor memory's points are in use.
void BM_FusionCycle_MlpNoLandmark(benchmark::State& state) {
  MlpPolicy p = Network();
  CycleBench(state, p, Safety::kDefault, false);
}
BENCHMARK(BM_FusionCycle_MlpNoLandmark);

// Its baseline: the same without the floor memory.
void BM_FusionCycle_MlpNoLandmarkWithoutFloorMemory(benchmark::State& state) {
  MlpPolicy p = Network();
  CycleBench(state, p, Safety::kWithoutFloorMemory, false);
}
BENCHMARK(BM_FusionCycle_MlpNoLandmarkWithoutFloorMemory);

// Baseline: the same cycle with the rule-based teacher as the policy.
void BM_FusionCycle_Teacher(benchmark::State& state) {
  TeacherPolicy t;
  CycleBench(state, t);
}
BENCHMARK(BM_FusionCycle_Teacher);

// B: eight readings in, one fix out (a ring's worth of work).
void BM_SonarProcessor_Ring(benchmark::State& state) {
  SonarProcessor b({});
  const auto rings = Rings(256);
  std::size_t i = 0;
  for (auto _ : state) {
    const RangeFix& r = rings[i & 255];
    const TimePoint now = TimePoint(std::chrono::milliseconds(40 * static_cast<int>(i)));
    for (int k = 0; k < 8; ++k) b.Add({k, r.range_m[static_cast<std::size_t>(k)], true, now});
    benchmark::DoNotOptimize(b.Fix(now));
    ++i;
  }
}
BENCHMARK(BM_SonarProcessor_Ring);

struct Approach {
  std::vector<ImageBgr> images;
  std::vector<Pose2> poses;
};
const Approach& DoorFrames() {
  static const Approach a = [] {
    Approach out;
    static const World w = LoadNavWorld("builtin:door");
    const CameraRenderer cam(w, CameraConfig{});
    Rng rng(3);
    for (int i = 0; i < 100; ++i) {
      const Pose2 p{4.0 + 7.0 * i / 100.0, 2.6 + rng.Uniform(-0.2, 0.2), rng.Uniform(-0.1, 0.1)};
      ImageBgr img;
      cam.Render(p, 0.0, {}, &img);
      cam.ApplyEffects({1.0, 2.0, 0}, rng, &img);
      out.images.push_back(std::move(img));
      out.poses.push_back(p);
    }
    return out;
  }();
  return a;
}

// A on the door-approach frames, with or without its visual sonar.
void FrameBench(benchmark::State& state, bool floor_scan) {
  const Approach& a = DoorFrames();
  VisionProcessorConfig cfg;
  cfg.floor_scan.enabled = floor_scan;
  VisionProcessor v(cfg);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i % a.images.size();
    const cv::Mat m(240, 320, CV_8UC3, const_cast<std::uint8_t*>(a.images[k].data.data()));
    OdometryReading o;
    o.pose = a.poses[k];
    benchmark::DoNotOptimize(v.Process(m, o, TimePoint(std::chrono::milliseconds(66 * i))));
    ++i;
  }
}

// A: one frame (detection, placing the circles, prediction when not detected, the visual
// sonar).
void BM_VisionProcessor_Frame(benchmark::State& state) { FrameBench(state, true); }
BENCHMARK(BM_VisionProcessor_Frame);

// Baseline: A without the visual sonar's floor scan.
void BM_VisionProcessor_FrameNoFloorScan(benchmark::State& state) { FrameBench(state, false); }
BENCHMARK(BM_VisionProcessor_FrameNoFloorScan);

// A's visual sonar alone on the same frames, through `scan`.
template <typename Scan>
void ScanBench(benchmark::State& state, Scan&& scan) {
  const Approach& a = DoorFrames();
  const CameraConfig cc;
  const CameraIntrinsics k{cc.focal_px(), cc.cx(), cc.cy()};
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t n = i % a.images.size();
    const cv::Mat m(240, 320, CV_8UC3, const_cast<std::uint8_t*>(a.images[n].data.data()));
    benchmark::DoNotOptimize(scan(m, FloorScanConfig{}, k, cc.height_m));
    ++i;
  }
}

// The fast scan (only the sampled columns' pixels) ...
void BM_FloorScan(benchmark::State& state) { ScanBench(state, ScanFloor); }
BENCHMARK(BM_FloorScan);

// ... and its baseline, the plain OpenCV composition (inRange over the rows, then the mask).
void BM_FloorScanOpenCvBaseline(benchmark::State& state) { ScanBench(state, ScanFloorReference); }
BENCHMARK(BM_FloorScanOpenCvBaseline);

// Baseline for A: the plain OpenCV detector composition on the same frames.
void BM_VisionProcessor_FrameOpenCvBaseline(benchmark::State& state) {
  const Approach& a = DoorFrames();
  const LandmarkDetector d(DoorLandmarkDetectorConfig());
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i % a.images.size();
    const cv::Mat m(240, 320, CV_8UC3, const_cast<std::uint8_t*>(a.images[k].data.data()));
    benchmark::DoNotOptimize(d.DetectReference(m));
    ++i;
  }
}
BENCHMARK(BM_VisionProcessor_FrameOpenCvBaseline);

// Closed loop in virtual time: whole runs of the teacher in builtin:door. Counter
// x_real_time: simulated seconds per wall second, one core. Arg 1: without camera noise
// (ImageEffects off); arg 0: the default run; arg 2: the default run without A's floor scan
// and C's floor memory.
void BM_Nav_ClosedLoop(benchmark::State& state) {
  NavRunConfig c;
  if (state.range(0) == 1) c.image_noise_sigma = 0.0;
  if (state.range(0) == 2) {
    c.vision.floor_scan.enabled = false;
    c.fusion.safety.floor_memory_m = 0.0;
  }
  double sim_s = 0;
  for (auto _ : state) {
    TeacherPolicy t;
    const NavRunOutput o = RunNavigation("builtin:door", t, nullptr, c);
    sim_s += o.metrics.time_s;
  }
  state.counters["x_real_time"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Nav_ClosedLoop)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sv::bench

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
