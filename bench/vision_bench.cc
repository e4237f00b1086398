// Camera rendering and landmark detection, each against its baseline in the same run.

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <vector>

#include "sonarvision/core/rng.h"
#include "sonarvision/sim/camera.h"
#include "sonarvision/sim/world_io.h"
#include "sonarvision/vision/landmark_detector.h"

namespace sv::bench {
namespace {

std::vector<Pose2> ApproachPoses(int n) {
  // Along builtin:corridor toward the landmark, with some heading wobble.
  Rng rng(2);
  std::vector<Pose2> p;
  for (int i = 0; i < n; ++i) {
    p.push_back({1.0 + 18.0 * i / n, rng.Uniform(0.7, 1.3), rng.Uniform(-0.2, 0.2)});
  }
  return p;
}

// 320x240 frames of builtin:corridor per second, one core (level camera: column casting).
void BM_Camera_Render(benchmark::State& state) {
  const World w = LoadWorld("builtin:corridor");
  CameraConfig cc;
  cc.pitch = Angle::Degrees(static_cast<double>(state.range(0)));
  const CameraRenderer cam(w, cc);
  const auto poses = ApproachPoses(256);
  ImageBgr img;
  std::size_t i = 0;
  for (auto _ : state) {
    cam.Render(poses[i++ & 255], 0.0, {}, &img);
    benchmark::DoNotOptimize(img.data.data());
  }
  state.counters["frames_per_s"] = benchmark::Counter(double(i), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Camera_Render)->Arg(0)->Arg(5);

struct Frames {
  std::vector<ImageBgr> images;
  std::vector<cv::Mat> mats;
};
const Frames& EvalFrames() {
  static const Frames f = [] {
    Frames fr;
    std::string y = WorldYamlFor("builtin:corridor");
    y += "distractors:\n"
         "  - {shape: rectangle, at: [14, 2], facing_deg: -90, size: [0.3, 0.3], height: 1.0}\n"
         "  - {shape: circle, at: [12, 0], facing_deg: 90, radius: 0.3, height: 1.0}\n"
         "  - {shape: floor, center: [15, 1], size: [1.0, 0.6]}\n";
    static const World w = ParseWorldYaml(y, "bench.yaml", ".");
    const CameraRenderer cam(w, CameraConfig{});
    Rng rng(9);
    for (const Pose2& p : ApproachPoses(200)) {
      ImageBgr img;
      cam.Render(p, 0.0, {}, &img);
      cam.ApplyEffects({1.0, 3.0, 0}, rng, &img);
      fr.images.push_back(std::move(img));
    }
    for (auto& im : fr.images) fr.mats.emplace_back(im.height, im.width, CV_8UC3, im.data.data());
    return fr;
  }();
  return f;
}

const LandmarkDetector& Detector() {
  static const LandmarkDetector d{LandmarkDetectorConfig{}};
  return d;
}

// The baseline: full-frame cvtColor + inRange + connectedComponentsWithStats, then the rules.
void BM_Landmark_DetectReference(benchmark::State& state) {
  const Frames& f = EvalFrames();
  std::size_t i = 0, pairs = 0;
  for (auto _ : state) {
    pairs += Detector().DetectReference(f.mats[i++ % f.mats.size()]).found == LandmarkFound::kPair;
  }
  state.counters["frames_per_s"] = benchmark::Counter(double(i), benchmark::Counter::kIsRate);
  benchmark::DoNotOptimize(pairs);
}
BENCHMARK(BM_Landmark_DetectReference);

// Ours: the band only, the exact colour table, run labelling. Same detections (checked here).
void BM_Landmark_Detect(benchmark::State& state) {
  const Frames& f = EvalFrames();
  for (const cv::Mat& m : f.mats) {
    const auto a = Detector().Detect(m), b = Detector().DetectReference(m);
    if (a.found != b.found || a.circles.size() != b.circles.size()) {
      state.SkipWithError("fast and reference detections differ");
      return;
    }
  }
  std::size_t i = 0, pairs = 0;
  for (auto _ : state) {
    pairs += Detector().Detect(f.mats[i++ % f.mats.size()]).found == LandmarkFound::kPair;
  }
  state.counters["frames_per_s"] = benchmark::Counter(double(i), benchmark::Counter::kIsRate);
  benchmark::DoNotOptimize(pairs);
}
BENCHMARK(BM_Landmark_Detect);

}  // namespace
}  // namespace sv::bench

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // one core, for OpenCV as for us
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
