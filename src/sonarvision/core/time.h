#pragma once
// Time types and injectable clocks. All sonarvision time is std::chrono, never bare doubles.

#include <atomic>
#include <chrono>
#include <cstdint>

namespace sv {

using Duration = std::chrono::nanoseconds;
/// Seconds as a double, for rates and physics; convert at boundaries with ToSeconds/FromSeconds.
using SecondsD = std::chrono::duration<double>;

/// Tag for time points measured from the start of a run (simulated or real).
struct RunEpoch {
  using duration = Duration;
  using rep = duration::rep;
  using period = duration::period;
  using time_point = std::chrono::time_point<RunEpoch, Duration>;
  static constexpr bool is_steady = true;
};
using TimePoint = RunEpoch::time_point;

constexpr double ToSeconds(Duration d) { return std::chrono::duration<double>(d).count(); }
constexpr double ToSeconds(TimePoint t) { return ToSeconds(t.time_since_epoch()); }
constexpr Duration FromSeconds(double s) {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(s));
}

/// A source of the current time. Controllers and drivers take one; only apps choose which.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual TimePoint Now() const = 0;
};

/// Virtual time: advances only when told to, so runs are exactly reproducible.
class SimulatedClock final : public Clock {
 public:
  TimePoint Now() const override { return TimePoint(Duration(now_ns_.load())); }
  void Advance(Duration d) { now_ns_.fetch_add(d.count()); }
  void Set(TimePoint t) { now_ns_.store(t.time_since_epoch().count()); }

 private:
  std::atomic<std::int64_t> now_ns_{0};
};

/// Wall-clock time since construction, from std::chrono::steady_clock.
class WallClock final : public Clock {
 public:
  WallClock() : start_(std::chrono::steady_clock::now()) {}
  TimePoint Now() const override {
    return TimePoint(
        std::chrono::duration_cast<Duration>(std::chrono::steady_clock::now() - start_));
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace sv
