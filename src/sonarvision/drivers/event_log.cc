#include "sonarvision/drivers/event_log.h"

#include "sonarvision/core/error.h"

namespace sv {

void MemoryEventLog::Write(const LogEvent& e) {
  std::lock_guard<std::mutex> lock(mu_);
  events_.push_back(e);
}

std::vector<LogEvent> MemoryEventLog::events() const {
  std::lock_guard<std::mutex> lock(mu_);
  return events_;
}

bool MemoryEventLog::Contains(const std::string& text) const {
  std::lock_guard<std::mutex> lock(mu_);
  for (const LogEvent& e : events_)
    if (e.message.find(text) != std::string::npos) return true;
  return false;
}

FileEventLog::FileEventLog(const std::filesystem::path& path, bool echo_stderr)
    : echo_(echo_stderr) {
  file_ = std::fopen(path.c_str(), "a");
  if (file_ == nullptr) throw InputError(path.string() + ": cannot open the event log");
}

FileEventLog::~FileEventLog() {
  if (file_ != nullptr) std::fclose(file_);
}

void FileEventLog::Write(const LogEvent& e) {
  std::lock_guard<std::mutex> lock(mu_);
  std::fprintf(file_, "%.3f %s %s\n", ToSeconds(e.stamp), e.level.c_str(), e.message.c_str());
  std::fflush(file_);
  if (echo_) std::fprintf(stderr, "%s: %s\n", e.level.c_str(), e.message.c_str());
}

bool RepeatGate::Count(const std::string& kind) {
  const std::uint64_t n = ++counts_[kind];
  return n <= 10 || n % 1000 == 0;
}

std::uint64_t RepeatGate::count(const std::string& kind) const {
  const auto it = counts_.find(kind);
  return it == counts_.end() ? 0 : it->second;
}

}  // namespace sv
