#pragma once
// The one primitive through which the real-time processors talk: a latest-value mailbox.
// A writer replaces the value (it never waits for readers); a reader gets the newest value
// with its timestamp and can tell how old it is, or waits until something newer arrives or the
// mailbox is stopped. Values are copied under a mutex; T should be small (a few readings).
//
// @code
//   Mailbox<LandmarkFix> fixes;
//   fixes.Put(fix, clock.Now());                       // processor A
//   if (auto s = fixes.Latest()) use(s->value, s->stamp);  // processor C, never blocks on A
// @endcode

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>

#include "sonarvision/core/time.h"

namespace sv {

template <typename T>
class Mailbox {
 public:
  struct Stamped {
    T value;
    TimePoint stamp;
    std::uint64_t sequence;  ///< 1 for the first Put, then +1 per Put
  };

  /// Replaces the value. Ignored after Stop().
  void Put(T value, TimePoint stamp) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (stopped_) return;
      slot_ = Stamped{std::move(value), stamp, ++sequence_};
    }
    cv_.notify_all();
  }

  /// The newest value, if any.
  std::optional<Stamped> Latest() const {
    std::lock_guard<std::mutex> lock(mu_);
    return slot_;
  }

  /// The newest value if it is no older than max_age at `now`; stale values count as missing.
  std::optional<Stamped> Fresh(TimePoint now, Duration max_age) const {
    std::lock_guard<std::mutex> lock(mu_);
    if (!slot_ || now - slot_->stamp > max_age) return std::nullopt;
    return slot_;
  }

  /// Waits (wall clock) until a value with sequence > `after` exists, the mailbox is stopped,
  /// or `timeout` passes. Returns the value, or nullopt on stop or time-out.
  std::optional<Stamped> WaitNewer(std::uint64_t after, std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait_for(lock, timeout, [&] { return stopped_ || (slot_ && slot_->sequence > after); });
    if (stopped_ || !slot_ || slot_->sequence <= after) return std::nullopt;
    return slot_;
  }

  /// Wakes every waiter and refuses further values.
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stopped_ = true;
    }
    cv_.notify_all();
  }
  bool stopped() const {
    std::lock_guard<std::mutex> lock(mu_);
    return stopped_;
  }

 private:
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::optional<Stamped> slot_;  // guarded by mu_
  std::uint64_t sequence_ = 0;   // guarded by mu_
  bool stopped_ = false;         // guarded by mu_
};

}  // namespace sv
