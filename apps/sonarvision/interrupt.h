#pragma once
// SIGINT / SIGTERM as a flag that long-running commands poll, so they finish their files
// and close their links instead of dying mid-write.

#include <atomic>
#include <csignal>

namespace sv::cli {

/// Installs the handlers on first use; the flag turns true on the first signal. (A signal
/// handler can only reach a static: this is the one.)
inline std::atomic<bool>& InterruptFlag() {
  static std::atomic<bool> flag{false};
  static const bool installed = [] {
    auto handler = +[](int) { flag.store(true); };
    std::signal(SIGINT, handler);
    std::signal(SIGTERM, handler);
    return true;
  }();
  (void)installed;
  return flag;
}

}  // namespace sv::cli
