#pragma once
// What drivers tell the operator: connections, faults, refused packets. A driver writes each
// event as it happens to an EventLog; FileEventLog appends a line per event and flushes it at
// once, so a crash loses nothing already logged. Repeated events (a stream of garbage) are
// thinned by RepeatGate, which keeps exact counts and logs the 1st-10th, then every 1000th.
//
// @code
//   FileEventLog log("run/events.log", /*echo_stderr=*/true);
//   log.Write({clock.Now(), "warn", "tcp:127.0.0.1:8101: bad checksum (3 so far)"});
// @endcode

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "sonarvision/core/time.h"

namespace sv {

struct LogEvent {
  TimePoint stamp{};
  std::string level;  ///< "info", "warn" or "error"
  std::string message;
};

class EventLog {
 public:
  virtual ~EventLog() = default;
  /// Thread-safe.
  virtual void Write(const LogEvent& e) = 0;
};

/// Keeps every event in memory (tests, and callers that report at the end).
class MemoryEventLog final : public EventLog {
 public:
  void Write(const LogEvent& e) override;
  std::vector<LogEvent> events() const;
  /// True if some event's message contains `text`.
  bool Contains(const std::string& text) const;

 private:
  mutable std::mutex mu_;
  std::vector<LogEvent> events_;
};

/// Appends "t_s level message" lines to a file, each flushed when written.
class FileEventLog final : public EventLog {
 public:
  /// Throws IoError-like InputError naming the path when it cannot be opened.
  FileEventLog(const std::filesystem::path& path, bool echo_stderr);
  ~FileEventLog() override;
  FileEventLog(const FileEventLog&) = delete;
  FileEventLog& operator=(const FileEventLog&) = delete;
  void Write(const LogEvent& e) override;

 private:
  std::mutex mu_;
  std::FILE* file_ = nullptr;
  bool echo_;
};

/// Decides which occurrences of a repeated event to log: the first ten, then every 1000th.
class RepeatGate {
 public:
  /// Counts one more occurrence of `kind`; true when this one should be logged.
  bool Count(const std::string& kind);
  std::uint64_t count(const std::string& kind) const;

 private:
  std::map<std::string, std::uint64_t> counts_;
};

}  // namespace sv
