// The recognition paper's image pipeline (vision/shape_pipeline.h): the OpenCV composition,
// stage by stage, against the fast pipeline on the same frames, in the same run.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <string>
#include <vector>

#include "sonarvision/core/rng.h"
#include "sonarvision/vision/shape_pipeline.h"

namespace sv::bench {
namespace {

// 32 frames of a dark or coloured triangle or box on a lit, noisy floor (a third of them on
// white floors, where cv::kmeans's sums pass 2^24 and the fast path must add in order).
const std::vector<cv::Mat>& Frames() {
  static const std::vector<cv::Mat> frames = [] {
    std::vector<cv::Mat> out;
    Rng rng(5);
    for (int i = 0; i < 32; ++i) {
      const double floor = i % 3 == 0 ? rng.Uniform(238, 252) : rng.Uniform(120, 220);
      cv::Mat img(240, 320, CV_8UC3, cv::Scalar(floor, floor * 0.97, floor * 0.95));
      const cv::Scalar fg(rng.Uniform(0, 120), rng.Uniform(0, 120), rng.Uniform(0, 200));
      const double cx = rng.Uniform(110, 210), cy = rng.Uniform(90, 150), s = rng.Uniform(50, 90);
      if (i % 2 == 0) {
        std::vector<cv::Point> tri{{int(cx), int(cy - s)},
                                   {int(cx - s), int(cy + s * 0.8)},
                                   {int(cx + s), int(cy + s * 0.8)}};
        cv::fillConvexPoly(img, tri, fg);
      } else {
        cv::rectangle(img, cv::Point(int(cx - s), int(cy - s * 0.7)),
                      cv::Point(int(cx + s), int(cy + s * 0.7)), fg, cv::FILLED);
      }
      cv::Mat noise(img.size(), CV_16SC3);
      cv::randn(noise, 0, 6);
      cv::Mat tmp;
      img.convertTo(tmp, CV_16SC3);
      tmp += noise;
      tmp.convertTo(img, CV_8UC3);
      out.push_back(img);
    }
    return out;
  }();
  return frames;
}

void BM_Shape_Reference(benchmark::State& state) {
  const ReferenceShapePipeline pipe;
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(pipe.Run(Frames()[i++ % 32]).cells.data);
  state.counters["frames_per_s"] = benchmark::Counter(double(i), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Shape_Reference)->Unit(benchmark::kMicrosecond);

// Every stage image, as `shapes features --stages` needs.
void BM_Shape_Fast(benchmark::State& state) {
  const FastShapePipeline fast;
  const ReferenceShapePipeline ref;
  for (const cv::Mat& f : Frames()) {
    if (cv::countNonZero(fast.Run(f).cells != ref.Run(f).cells) != 0) {
      state.SkipWithError("fast and reference cells differ");
      return;
    }
  }
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(fast.Run(Frames()[i++ % 32]).cells.data);
  state.counters["frames_per_s"] = benchmark::Counter(double(i), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Shape_Fast)->Unit(benchmark::kMicrosecond);

// The 16x12 cells only: the per-frame path of the scenarios and dataset collection.
void BM_Shape_FastCells(benchmark::State& state) {
  const FastShapePipeline fast;
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(fast.RunCells(Frames()[i++ % 32]).cells.data);
  state.counters["frames_per_s"] = benchmark::Counter(double(i), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Shape_FastCells)->Unit(benchmark::kMicrosecond);

// The composition's stages one by one (where its time goes).
void BM_ShapeStage_CvtColor(benchmark::State& state) {
  cv::Mat gray;
  std::size_t i = 0;
  for (auto _ : state) {
    cv::cvtColor(Frames()[i++ % 32], gray, cv::COLOR_BGR2GRAY);
    benchmark::DoNotOptimize(gray.data);
  }
}
BENCHMARK(BM_ShapeStage_CvtColor)->Unit(benchmark::kMicrosecond);

void BM_ShapeStage_Kmeans(benchmark::State& state) {
  std::vector<cv::Mat> samples;
  for (const cv::Mat& f : Frames()) {
    cv::Mat g, s;
    cv::cvtColor(f, g, cv::COLOR_BGR2GRAY);
    g.reshape(1, int(g.total())).convertTo(s, CV_32F);
    samples.push_back(s);
  }
  std::size_t i = 0;
  cv::Mat labels, centers;
  for (auto _ : state) {
    cv::theRNG().state = 0xffffffffULL;
    cv::kmeans(samples[i++ % 32], 2, labels,
               cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 10000, 0.2), 1,
               cv::KMEANS_RANDOM_CENTERS, centers);
    benchmark::DoNotOptimize(labels.data);
  }
}
BENCHMARK(BM_ShapeStage_Kmeans)->Unit(benchmark::kMicrosecond);

void BM_ShapeStage_Dilate(benchmark::State& state) {
  std::vector<cv::Mat> bins;
  for (const cv::Mat& f : Frames()) bins.push_back(ReferenceShapePipeline().Run(f).object);
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, {9, 9});
  cv::Mat out;
  std::size_t i = 0;
  for (auto _ : state) {
    cv::dilate(bins[i++ % 32], out, k);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_ShapeStage_Dilate)->Unit(benchmark::kMicrosecond);

void BM_ShapeStage_Resize(benchmark::State& state) {
  std::vector<cv::Mat> dil;
  for (const cv::Mat& f : Frames()) dil.push_back(ReferenceShapePipeline().Run(f).dilated);
  cv::Mat out;
  std::size_t i = 0;
  for (auto _ : state) {
    cv::resize(dil[i++ % 32], out, {16, 12}, 0, 0, cv::INTER_AREA);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_ShapeStage_Resize)->Unit(benchmark::kMicrosecond);

// The Rc detector through OpenCV's CascadeClassifier on a 320x240 frame (grey, equalised,
// scale factor 1.1, minNeighbors 3), the shipped cascade.
void BM_Cascade_Detect(benchmark::State& state) {
  cv::CascadeClassifier det;
  if (!det.load(std::string(SV_DATA_DIR) + "/cascades/shapes.xml")) {
    state.SkipWithError("no data/cascades/shapes.xml");
    return;
  }
  std::vector<cv::Mat> grays;
  for (const cv::Mat& f : Frames()) {
    cv::Mat g;
    cv::cvtColor(f, g, cv::COLOR_BGR2GRAY);
    cv::equalizeHist(g, g);
    grays.push_back(g);
  }
  std::size_t i = 0, n = 0;
  std::vector<cv::Rect> hits;
  for (auto _ : state) {
    det.detectMultiScale(grays[i++ % 32], hits, 1.1, 3);
    n += hits.size();
  }
  benchmark::DoNotOptimize(n);
  state.counters["frames_per_s"] = benchmark::Counter(double(i), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Cascade_Detect)->Unit(benchmark::kMicrosecond);

// Both pipelines over the same 32 frames, alternating, with the ratio as a counter.
void BM_Shape_Speedup(benchmark::State& state) {
  const FastShapePipeline fast;
  const ReferenceShapePipeline ref;
  using Clock = std::chrono::steady_clock;
  double t_ref = 0, t_fast = 0;
  for (auto _ : state) {
    for (const cv::Mat& f : Frames()) {
      const auto a = Clock::now();
      benchmark::DoNotOptimize(ref.Run(f).cells.data);
      const auto b = Clock::now();
      benchmark::DoNotOptimize(fast.RunCells(f).cells.data);
      const auto c = Clock::now();
      t_ref += std::chrono::duration<double>(b - a).count();
      t_fast += std::chrono::duration<double>(c - b).count();
    }
  }
  state.counters["reference_us"] = 1e6 * t_ref / (32.0 * double(state.iterations()));
  state.counters["fast_cells_us"] = 1e6 * t_fast / (32.0 * double(state.iterations()));
  state.counters["speedup"] = t_ref / t_fast;
}
BENCHMARK(BM_Shape_Speedup)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sv::bench

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // one core, for OpenCV as for us
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
