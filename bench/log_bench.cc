// The cost of --log: a `sim run` (one wandering robot, builtin:office, 60 to 3600 simulated
// seconds) and a `nav run` with and without their MCAP log (json or ros2 profile), without a
// camera and with the camera rendered at 15 Hz (and its frames logged as JPEG). Each pair runs
// in the same process; the ratio is the overhead. The CPU column is the run's own thread;
// writer_cpu_ms is the log's writer thread beside it, close_ms the wait at Close().
// Run: ./build/bench/log_bench --benchmark_min_time=2 --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>

#include "sonarvision/core/rng.h"
#include "sonarvision/fusion/wander.h"
#include "sonarvision/nav/nav_eval.h"
#include "sonarvision/nav/nav_run.h"
#include "sonarvision/nav/nav_worlds.h"
#include "sonarvision/nav/run_log_world.h"
#include "sonarvision/sim/camera.h"
#include "sonarvision/sim/runner.h"
#include "sonarvision/sim/world_io.h"

namespace sv::bench {
namespace {

double CpuSeconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
// The CPU time of the process's other threads (the log's writer) since the last call.
class OtherThreadsCpu {
 public:
  OtherThreadsCpu() { Restart(); }
  void Restart() { base_ = Others(); }
  // The two clocks are read one after the other: without other threads this can read a
  // microsecond below zero.
  double Seconds() const { return std::max(0.0, Others() - base_); }

 private:
  static double Others() {
    return CpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - CpuSeconds(CLOCK_THREAD_CPUTIME_ID);
  }
  double base_ = 0;
};

void SimRun(benchmark::State& state, bool log, bool camera,
            LogProfile profile = LogProfile::kJson) {
  const std::string spec = "builtin:office";
  const World world = LoadWorld(spec);
  const std::string yaml = WorldYamlFor(spec);
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "sv_log_bench.mcap";
  double sim_s = 0, open_s = 0, close_s = 0, writer_s = 0;
  std::uint64_t bytes = 0;
  using Steady = std::chrono::steady_clock;
  auto since = [](Steady::time_point t0) {
    return std::chrono::duration<double>(Steady::now() - t0).count();
  };
  for (auto _ : state) {
    // A new file each time, as a run to a new path writes: replacing the last one would add
    // the kernel's freeing of its blocks at the rename (about 1 ms per 1.5 MB here).
    state.PauseTiming();
    std::filesystem::remove(path);
    state.ResumeTiming();
    const OtherThreadsCpu writer;
    Simulator sim(world, SimConfig{}, 1);
    WanderController wander({}, Rng(7));
    std::vector<Controller*> controllers{&wander};
    RunOptions opt;
    opt.duration = std::chrono::seconds(state.range(0));
    std::unique_ptr<RunLog> run_log;
    if (log) {
      const auto t0 = Steady::now();
      RunLogOptions lo;
      lo.profile = profile;
      run_log = std::make_unique<RunLog>(path, RunLogSceneFor(sim.world()), yaml, lo);
      LogRobotZero(&opt, run_log.get(), sim);
      open_s += since(t0);
    }
    std::unique_ptr<CameraRenderer> cam;
    TimePoint next_frame{};
    ImageBgr img;
    if (camera) {
      cam = std::make_unique<CameraRenderer>(sim.world(), CameraConfig{});
      opt.on_step = [&](const Simulator& s) {
        if (s.now() < next_frame) return;
        next_frame = s.now() + FromSeconds(1.0 / 15.0);
        cam->Render(s.truth(0).pose, ToSeconds(s.now()), {}, &img);
        if (run_log) run_log->Image(ToSeconds(s.now()), img);
      };
    }
    const RunResult r = RunClosedLoop(sim, controllers, opt);
    if (run_log) {
      const auto t0 = Steady::now();
      run_log->Close();
      close_s += since(t0);
      bytes = std::filesystem::file_size(path);
    }
    writer_s += writer.Seconds();
    sim_s += r.sim_time_s;
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["log_bytes"] = static_cast<double>(bytes);
  // Where a log's fixed costs go: creating it (the file, the world's scene, the writer thread)
  // and closing it (the queue's tail, the last chunk, the summary, fsync, rename), per run.
  const double n = static_cast<double>(state.iterations());
  state.counters["open_ms"] = 1e3 * open_s / n;
  state.counters["close_ms"] = 1e3 * close_s / n;
  // The writer thread's CPU per run, beside the run's own (the benchmark's CPU column).
  state.counters["writer_cpu_ms"] = 1e3 * writer_s / n;
}

void BM_SimRun_NoLog(benchmark::State& s) { SimRun(s, false, false); }
void BM_SimRun_Log(benchmark::State& s) { SimRun(s, true, false); }
void BM_SimRun_LogRos2(benchmark::State& s) { SimRun(s, true, false, LogProfile::kRos2); }
void BM_SimRun_Camera15Hz_NoLog(benchmark::State& s) { SimRun(s, false, true); }
void BM_SimRun_Camera15Hz_Log(benchmark::State& s) { SimRun(s, true, true); }
// Argument: simulated seconds (a longer run spreads the file's fixed costs: open, the world's
// scene and YAML, the summary, fsync).
BENCHMARK(BM_SimRun_NoLog)->Arg(60)->Arg(600)->Arg(3600)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimRun_Log)->Arg(60)->Arg(600)->Arg(3600)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimRun_LogRos2)->Arg(60)->Arg(600)->Arg(3600)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimRun_Camera15Hz_NoLog)->Arg(60)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimRun_Camera15Hz_Log)->Arg(60)->Unit(benchmark::kMillisecond);

// A navigation run (builtin:door, the fusion controller, its camera at 15 Hz, ~37 s simulated):
// without a log, logged without images, logged with its JPEG frames.
void NavRun(benchmark::State& state, bool log, bool images,
            LogProfile profile = LogProfile::kJson) {
  const std::string spec = "builtin:door";
  const World world = LoadNavWorld(spec);
  const std::string yaml = WorldYamlFor(spec);  // LoadNavWorld registered the spec
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "sv_log_bench_nav.mcap";
  const NavController ctl = MakeNavController("fusion", "");
  double sim_s = 0, close_s = 0, writer_s = 0;
  for (auto _ : state) {
    const OtherThreadsCpu writer;
    auto policy = ctl.make();
    std::unique_ptr<RunLog> run_log;
    if (log) {
      RunLogOptions o;
      o.images = images;
      o.profile = profile;
      run_log = std::make_unique<RunLog>(path, RunLogSceneFor(world), yaml, o);
    }
    const NavRunOutput out = RunNavigation(spec, *policy, nullptr, NavRunConfig{}, run_log.get());
    if (run_log) {
      const auto t0 = std::chrono::steady_clock::now();
      run_log->Close();
      close_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    writer_s += writer.Seconds();
    sim_s += out.metrics.time_s;
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  const double n = static_cast<double>(state.iterations());
  if (log) {
    state.counters["log_bytes"] = static_cast<double>(std::filesystem::file_size(path));
    state.counters["close_ms"] = 1e3 * close_s / n;
  }
  state.counters["writer_cpu_ms"] = 1e3 * writer_s / n;
}
void BM_NavRun_NoLog(benchmark::State& s) { NavRun(s, false, false); }
void BM_NavRun_Log(benchmark::State& s) { NavRun(s, true, false); }
void BM_NavRun_LogImages(benchmark::State& s) { NavRun(s, true, true); }
void BM_NavRun_LogRos2(benchmark::State& s) { NavRun(s, true, false, LogProfile::kRos2); }
void BM_NavRun_LogRos2Images(benchmark::State& s) { NavRun(s, true, true, LogProfile::kRos2); }
BENCHMARK(BM_NavRun_NoLog)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NavRun_Log)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NavRun_LogImages)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NavRun_LogRos2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NavRun_LogRos2Images)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sv::bench

BENCHMARK_MAIN();
