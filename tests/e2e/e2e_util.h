#pragma once
// What the end-to-end tests share: run a shell command (stdout and stderr together), read a
// file, make a fresh temporary folder.

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace sv::e2e {

/// `s` with each single quote closed, escaped and reopened, for use inside '...'.
inline std::string Quote(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out;
}

struct Result {
  int code = -1;
  std::string out;  // stdout and stderr together
};

/// Runs `cmd` with no standard input (CI has none: a child must not inherit whatever fd 0 is)
/// and at most `limit_s` seconds (then it is killed and the result says so).
inline Result Shell(const std::string& cmd, int limit_s = 240) {
  Result r;
  const std::string wrapped =
      "timeout -k 5 " + std::to_string(limit_s) + " sh -c '" + Quote(cmd) + "' < /dev/null 2>&1";
  FILE* p = ::popen(wrapped.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (r.code == 124) r.out += "\n(killed: still running after " + std::to_string(limit_s) + " s)";
  return r;
}

/// The sonarvision CLI with these arguments.
inline Result RunCli(const std::string& args) { return Shell(std::string(SV_CLI) + " " + args); }

inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// An empty folder $TMPDIR/sv_e2e_NAME.PID, removed when the test program exits. The process id
/// keeps test programs that run at the same time (other checkouts' suites too) out of each
/// other's folders.
inline std::filesystem::path TempDir(const std::string& name) {
  static std::vector<std::filesystem::path> made;
  if (made.empty()) {
    std::atexit([] {
      std::error_code ec;
      for (const auto& d : made) std::filesystem::remove_all(d, ec);
    });
  }
  const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  ("sv_e2e_" + name + "." + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  made.push_back(d);
  return d;
}

}  // namespace sv::e2e
