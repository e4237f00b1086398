#include "sonarvision/sim/runner.h"

#include <chrono>
#include <thread>

#include "sonarvision/core/error.h"

namespace sv {

void RunOptions::Validate() const {
  if (duration < Duration::zero()) throw InputError("--duration: must be >= 0");
  if (duration > std::chrono::hours(24 * 365)) throw InputError("--duration: at most a year");
  if (control_period <= Duration::zero()) throw InputError("control period: must be > 0");
  if (trace_period <= Duration::zero()) throw InputError("trace period: must be > 0");
  if (realtime && wall == nullptr) throw InputError("real time needs a wall clock");
}

namespace {

/// Each of the n robots' new sonar readings into its latest ranges (and to options.on_range).
void TakeRanges(Simulator& sim, int n, const RunOptions& options,
                std::vector<LatestRanges>* latest) {
  for (int i = 0; i < n; ++i) {
    for (const RangeReading& r : sim.robot(i).TakeRanges()) {
      (*latest)[static_cast<std::size_t>(i)].Add(r);
      if (options.on_range) options.on_range(i, r);
    }
  }
}

/// A trace sample of every robot at t_s: its true pose and latest ranges (max_range where none).
void TraceRobots(Simulator& sim, int n, const std::vector<LatestRanges>& latest, double t_s,
                 double max_range, RunResult* result) {
  for (int i = 0; i < n; ++i) {
    TraceSample s;
    s.t_s = t_s;
    s.pose = sim.truth(i).pose;
    const auto& ranges = latest[static_cast<std::size_t>(i)].latest();
    s.ranges_m.reserve(ranges.size());
    s.echoes.reserve(ranges.size());
    for (const auto& r : ranges) {
      s.ranges_m.push_back(r ? r->range_m : max_range);
      s.echoes.push_back(r ? r->echo : false);
    }
    result->robots[static_cast<std::size_t>(i)].trace.push_back(std::move(s));
  }
}

/// One control cycle: each robot that has a controller drives by its command.
void StepControllers(Simulator& sim, int n, const std::vector<Controller*>& controllers,
                     const std::vector<LatestRanges>& latest, TimePoint now,
                     const RunOptions& options) {
  for (int i = 0; i < n; ++i) {
    Controller* c = i < static_cast<int>(controllers.size())
                        ? controllers[static_cast<std::size_t>(i)]
                        : nullptr;
    if (c == nullptr) continue;
    SensorSnapshot snap{latest[static_cast<std::size_t>(i)].latest(), sim.robot(i).Odometry(), now};
    const DriveCommand cmd = c->Step(snap);
    sim.robot(i).Drive(cmd);
    if (options.on_command) options.on_command(i, cmd);
  }
}

/// Each robot's totals from its truth.
void SummariseRobots(Simulator& sim, int n, RunResult* result) {
  for (int i = 0; i < n; ++i) {
    auto& rr = result->robots[static_cast<std::size_t>(i)];
    const RobotTruth& t = sim.truth(i);
    rr.name = t.name;
    rr.distance_m = t.distance_m;
    rr.collisions = t.collisions;
    rr.min_clearance_m = t.min_clearance_m;
  }
}

}  // namespace

RunResult RunClosedLoop(Simulator& sim, const std::vector<Controller*>& controllers,
                        const RunOptions& options) {
  options.Validate();
  const auto wall_start = std::chrono::steady_clock::now();
  const int n = sim.robot_count();
  std::vector<LatestRanges> latest;
  latest.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) latest.emplace_back(static_cast<int>(sim.transducers().size()));
  RunResult result;
  result.robots.resize(static_cast<std::size_t>(n));

  const TimePoint start = sim.now();
  const TimePoint end = start + options.duration;
  TimePoint next_control = start, next_trace = start, next_progress = start;
  const TimePoint wall_origin = options.wall ? options.wall->Now() : TimePoint{};
  const double max_range = n > 0 ? sim.robot(0).MaxRange_m() : 5.0;

  for (;;) {
    const TimePoint now = sim.now();
    TakeRanges(sim, n, options, &latest);
    if (now >= next_trace) {
      TraceRobots(sim, n, latest, ToSeconds(now - start), max_range, &result);
      next_trace += options.trace_period;
    }
    if (now >= end) break;
    if (now >= next_control) {
      StepControllers(sim, n, controllers, latest, now, options);
      next_control += options.control_period;
      if (options.stop && options.stop(sim)) break;
    }
    if (options.progress && now >= next_progress) {
      options.progress(ToSeconds(now - start), ToSeconds(options.duration));
      next_progress += std::chrono::seconds(1);
    }
    sim.Step();
    ++result.steps;
    if (options.on_step) options.on_step(sim);
    if (options.realtime) {
      const Duration ahead = (sim.now() - start) - (options.wall->Now() - wall_origin);
      if (ahead > Duration::zero()) std::this_thread::sleep_for(ahead);
    }
  }
  result.sim_time_s = ToSeconds(sim.now() - start);
  result.rays = sim.rays_cast();
  SummariseRobots(sim, n, &result);
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace sv
