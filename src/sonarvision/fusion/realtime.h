#pragma once
// The real-time way to run processors A, B and C: one thread each, at its own rate,
// exchanging timestamped latest values through Mailboxes. C never waits for A or B: each tick
// it takes the newest fixes, and C's age limits turn stale ones into missing inputs.
//
// Times are read from the injected Clock (wall time on a robot; the simulator's clock when a
// simulator runs in real time). Periods are in that clock's time; `time_scale` > 1 makes the
// threads sleep that many times less wall time per period (a simulator running faster than
// real time).
//
// @code
//   RealtimeFusion rt(clock, frames, ranges, drive, a, b, c, {});
//   rt.Start();
//   ...                     // the robot drives
//   rt.Stop();              // joins the threads; stats() says what each did
// @endcode
//
// @pre The sources and the sink are safe to call from the thread that uses them (A's thread
// calls frames.TakeFrame(), B's ranges.TakeRanges(), C's drive.Drive()).

#include <atomic>
#include <cstdint>
#include <thread>

#include "sonarvision/fusion/fusion_processor.h"
#include "sonarvision/fusion/mailbox.h"
#include "sonarvision/fusion/processors.h"

namespace sv {

struct RealtimeConfig {
  Duration a_poll = std::chrono::milliseconds(10);  ///< A looks for a new frame this often
  Duration b_period = std::chrono::milliseconds(50);
  Duration c_period = std::chrono::milliseconds(100);
  double time_scale = 1.0;
  void Validate() const;
};

struct RealtimeStats {
  std::uint64_t a_frames = 0, b_cycles = 0, c_cycles = 0;
  std::uint64_t c_deadline_misses = 0;  ///< C cycles that started more than a period late
  double c_max_cycle_s = 0.0;           ///< longest C cycle (wall time)
  int safety_interventions = 0;
  std::uint64_t c_stale_landmark = 0;  ///< ticks where A's newest fix was too old
};

class RealtimeFusion {
 public:
  RealtimeFusion(const Clock& clock, FrameSource& frames, RangeSource& ranges, DriveSink& drive,
                 VisionProcessor& a, SonarProcessor& b, FusionProcessor& c, RealtimeConfig config);
  ~RealtimeFusion();
  RealtimeFusion(const RealtimeFusion&) = delete;
  RealtimeFusion& operator=(const RealtimeFusion&) = delete;

  void Start();
  /// Stops and joins the threads (idempotent); the robot is sent a zero command.
  void Stop();
  RealtimeStats stats() const;
  /// The newest command C sent (for monitoring).
  std::optional<Mailbox<FusionStep>::Stamped> LastStep() const { return steps_.Latest(); }
  /// A's and B's newest outputs (for monitoring and logs).
  std::optional<Mailbox<LandmarkFix>::Stamped> LastLandmark() const {
    return landmark_box_.Latest();
  }
  std::optional<Mailbox<RangeFix>::Stamped> LastRanges() const { return range_box_.Latest(); }

 private:
  void RunA();
  void RunB();
  void RunC();
  void SleepFor(Duration d) const;

  const Clock& clock_;
  FrameSource& frames_;
  RangeSource& ranges_;
  DriveSink& drive_;
  VisionProcessor& a_;
  SonarProcessor& b_;
  FusionProcessor& c_;
  RealtimeConfig config_;
  Mailbox<LandmarkFix> landmark_box_;
  Mailbox<RangeFix> range_box_;
  Mailbox<FusionStep> steps_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> a_frames_{0}, b_cycles_{0}, c_cycles_{0}, c_misses_{0}, c_stale_{0};
  std::atomic<std::int64_t> c_max_cycle_ns_{0};
  std::atomic<int> interventions_{0};
  std::thread ta_, tb_, tc_;
};

}  // namespace sv
