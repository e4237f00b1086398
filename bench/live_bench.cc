// The live view's cost to the control loop: processor C's cycle (with what a run sends per
// tick: C's step, the command, the pose, the odometry and a ring of 8 readings, into a RunLog
// that writes no file and feeds a FoxgloveServer) and a closed-loop run's real-time factor, each
// with 0 and with 4 WebSocket clients subscribed to every channel and reading all they get. The
// clients are plain sockets (RFC 6455 framing by hand), so Beast stays in the server's file; they
// read as cheaply as they can and on another CPU than the measured thread (a real viewer runs on
// another machine), and C's cycle is reported both in wall time and in the calling thread's own
// CPU time. Run the two arguments interleaved (--benchmark_enable_random_interleaving).
#include <benchmark/benchmark.h>
#include <netinet/in.h>
#include <pthread.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <arpa/inet.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <ctime>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "sonarvision/fusion/fusion_processor.h"
#include "sonarvision/fusion/teacher.h"
#include "sonarvision/live/live_server.h"
#include "sonarvision/log/run_log.h"
#include "sonarvision/nav/nav_run.h"
#include "sonarvision/nav/nav_worlds.h"
#include "sonarvision/nav/run_log_world.h"
#include "sonarvision/sim/world_io.h"

namespace sv::bench {
namespace {

// On a machine of two or more CPUs the measured (calling) thread runs on CPU 0 and the
// clients on CPU 1: a viewer runs on another machine, so its reading must not land on the
// measured thread's core (its caches, its interrupts) and be charged to the server. The server's
// and the log writer's threads run where the scheduler puts them, as in a run.
bool Pinned() { return std::thread::hardware_concurrency() >= 2; }
void PinTo(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set);
}
void Unpin() {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (unsigned k = 0; k < std::thread::hardware_concurrency(); ++k) CPU_SET(k, &set);
  ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set);
}

// A client on a socket: the upgrade request, then every frame read; each advertised channel
// subscribed (client frames masked, with a zero key).
class RawClient {
 public:
  explicit RawClient(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return;
    const std::string req =
        "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
        "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n";
    Send(req);
    thread_ = std::thread([this] {
      if (Pinned()) PinTo(1);
      Loop();
    });
  }
  ~RawClient() {
    ::shutdown(fd_, SHUT_RDWR);
    if (thread_.joinable()) thread_.join();
    ::close(fd_);
  }
  std::uint64_t bytes() const { return bytes_; }
  int subscribed() const { return subscribed_; }

 private:
  void Send(const std::string& s) {
    std::size_t off = 0;
    while (off < s.size()) {
      const ssize_t n = ::send(fd_, s.data() + off, s.size() - off, MSG_NOSIGNAL);
      if (n <= 0) return;
      off += static_cast<std::size_t>(n);
    }
  }
  void SendText(const std::string& text) {
    std::string f(1, static_cast<char>(0x81));
    if (text.size() < 126) {
      f += static_cast<char>(0x80 | text.size());
    } else {
      f += static_cast<char>(0x80 | 126);
      f += static_cast<char>(text.size() >> 8);
      f += static_cast<char>(text.size() & 0xff);
    }
    f.append(4, '\0');  // the mask key: zero, so the payload goes as it is
    Send(f + text);
  }
  // Reads as a viewer would, at little cost of its own: frames parsed where they lie in the
  // buffer (text ones read for advertise, binary ones skipped), the buffer compacted once per
  // read.
  void Loop() {
    std::vector<char> buf(1 << 20);
    std::size_t begin = 0, end = 0;
    bool upgraded = false, in_text = false;
    int next_sub = 0;
    std::string text;
    for (;;) {
      if (end == buf.size()) {  // compact, or grow for a frame larger than the buffer
        if (begin == 0) buf.resize(buf.size() * 2);
        std::copy(buf.begin() + static_cast<std::ptrdiff_t>(begin),
                  buf.begin() + static_cast<std::ptrdiff_t>(end), buf.begin());
        end -= begin;
        begin = 0;
      }
      const ssize_t n = ::recv(fd_, buf.data() + end, buf.size() - end, 0);
      if (n <= 0) return;
      bytes_ += static_cast<std::uint64_t>(n);
      end += static_cast<std::size_t>(n);
      if (!upgraded) {
        const std::string_view head(buf.data() + begin, end - begin);
        const auto at = head.find("\r\n\r\n");
        if (at == std::string_view::npos) continue;
        begin += at + 4;
        upgraded = true;
      }
      while (const std::size_t frame = FrameSize(buf.data() + begin, end - begin)) {
        const auto* b = reinterpret_cast<const std::uint8_t*>(buf.data() + begin);
        // A text message may come in fragments (a text frame, then continuation frames, the
        // last with FIN set): joined before it is read.
        const int opcode = b[0] & 0x0f;
        const bool fin = (b[0] & 0x80) != 0;
        if (opcode == 1 || (opcode == 0 && in_text)) {
          const std::size_t head = frame - PayloadSize(b);
          text.append(buf.data() + begin + head, frame - head);
          in_text = !fin;
          if (fin) {
            next_sub = Subscribe(text, next_sub);
            text.clear();
          }
        }
        begin += frame;
      }
      if (begin == end) begin = end = 0;
    }
  }
  // The length of the frame at `p` (header and payload), 0 while it is incomplete.
  static std::size_t FrameSize(const char* p, std::size_t n) {
    const auto* b = reinterpret_cast<const std::uint8_t*>(p);
    if (n < 2) return 0;
    const std::size_t len7 = b[1] & 0x7f, head = len7 == 126 ? 4 : len7 == 127 ? 10 : 2;
    if (n < head) return 0;
    const std::size_t frame = head + PayloadSize(b);
    return n < frame ? 0 : frame;
  }
  static std::size_t PayloadSize(const std::uint8_t* b) {
    const std::size_t len7 = b[1] & 0x7f;
    if (len7 < 126) return len7;
    std::size_t len = 0;
    for (int i = 0; i < (len7 == 126 ? 2 : 8); ++i) len = (len << 8) | b[2 + i];
    return len;
  }
  // Subscribes to each channel an advertise message names; returns the next subscription id.
  int Subscribe(std::string_view text, int next_sub) {
    const auto j = nlohmann::json::parse(text, nullptr, false);
    if (!j.is_object() || j.value("op", "") != "advertise") return next_sub;
    for (const auto& c : j["channels"]) {
      SendText(nlohmann::json{{"op", "subscribe"},
                              {"subscriptions", {{{"id", next_sub++}, {"channelId", c["id"]}}}}}
                   .dump());
      ++subscribed_;
    }
    return next_sub;
  }
  int fd_ = -1;
  std::thread thread_;
  std::atomic<std::uint64_t> bytes_{0};
  std::atomic<int> subscribed_{0};
};

// The calling thread's CPU time: what the cycle costs the thread itself, without the time it
// waits while the machine's other threads run.
double ThreadCpuUs() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

std::vector<std::unique_ptr<RawClient>> Clients(int n, const FoxgloveServer& server) {
  std::vector<std::unique_ptr<RawClient>> c;
  for (int i = 0; i < n; ++i) c.push_back(std::make_unique<RawClient>(server.port()));
  return c;
}

// True once every client has subscribed to the same channels, all those the server has
// advertised (the server advertises a channel when its first message comes; waits up to 5 s).
bool AllSubscribed(const std::vector<std::unique_ptr<RawClient>>& clients) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (;;) {
    const bool all = std::all_of(clients.begin(), clients.end(), [&](const auto& c) {
      return c->subscribed() > 0 && c->subscribed() == clients.front()->subscribed();
    });
    if (all) return true;
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

FoxgloveServerOptions AnyPort() {
  FoxgloveServerOptions o;
  o.port = 0;
  return o;
}

// One tick of C and what a run logs with it: C's step, the command, the pose, the odometry,
// B's fix and a ring of 8 readings (the ranges and pose of tick `i`).
DriveCommand Cycle(FusionProcessor& c, RunLog& log, std::size_t i) {
  const double t = 0.1 * static_cast<double>(i);
  const TimePoint now = TimePoint(std::chrono::milliseconds(100 * static_cast<long>(i)));
  RangeFix r;
  r.stamp = now;
  for (std::size_t k = 0; k < r.range_m.size(); ++k) {
    r.range_m[k] = 1.0 + 0.1 * static_cast<double>((i + k) % 20);
    r.valid[k] = true;
  }
  const Pose2 pose{2.0 + 0.01 * static_cast<double>(i % 300), 1.0, 0.0};
  r.odometry_pose = pose;
  const FusionStep s = c.Step(r, std::nullopt, now);
  log.Fusion(t, s);
  OdometryReading o;
  o.pose = pose;
  log.Step(t, s.command, pose, o);
  log.Filtered(t, r);
  for (int k = 0; k < 8; ++k) {
    RangeReading rr;
    rr.transducer = k;
    rr.range_m = r.range_m[static_cast<std::size_t>(k)];
    rr.echo = true;
    log.Range(t, rr);
  }
  return s.command;
}

// C's cycle and what the run logs with it, into the live view; arg: clients. Counters: the
// cycle's p50/p99 in microseconds (C's step and the log calls, on the calling thread), of the
// wall clock and of the thread's CPU time.
void BM_LiveView_FusionCycle(benchmark::State& state) {
  RegisterNavWorlds();
  const RunLogScene scene = RunLogSceneFor(LoadWorld("builtin:door"));
  FoxgloveServer server(RunChannelTable(LogProfile::kJson, scene, {}), AnyPort());
  RunLogOptions lo;
  lo.also = &server;
  RunLog log("", scene, "", lo);
  const auto clients = Clients(static_cast<int>(state.range(0)), server);
  TeacherPolicy policy;
  FusionProcessor c(FusionConfig{}, &policy);
  std::vector<double> us, cpu_us;
  us.reserve(1 << 20);
  cpu_us.reserve(1 << 20);
  std::size_t i = 0;
  if (Pinned()) PinTo(0);
  // A second of cycles first, untimed: every client has subscribed to every channel.
  for (int k = 0; k < 200; ++k) {
    Cycle(c, log, i++);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!AllSubscribed(clients)) {
    state.SkipWithError("a client did not subscribe to every advertised channel");
    if (Pinned()) Unpin();
    return;
  }
  for (auto _ : state) {
    const double c0 = ThreadCpuUs();
    const auto t0 = std::chrono::steady_clock::now();
    const DriveCommand cmd = Cycle(c, log, i);
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = ThreadCpuUs();
    benchmark::DoNotOptimize(cmd);
    if (us.size() < us.capacity()) {
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      cpu_us.push_back(c1 - c0);
    }
    ++i;
    // 5 ms between ticks (C's own period is 100 ms): the log's writer and the server keep up,
    // as in a run, instead of the queue's backpressure being measured.
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (Pinned()) Unpin();
  log.Close();
  std::sort(us.begin(), us.end());
  if (!us.empty()) {
    state.counters["p50_us"] = us[us.size() / 2];
    state.counters["p99_us"] = us[us.size() * 99 / 100];
    std::sort(cpu_us.begin(), cpu_us.end());
    state.counters["cpu_p50_us"] = cpu_us[cpu_us.size() / 2];
    state.counters["cpu_p99_us"] = cpu_us[cpu_us.size() * 99 / 100];
  }
  std::uint64_t bytes = 0;
  int subs = 0;
  for (const auto& cl : clients) {
    bytes += cl->bytes();
    subs += cl->subscribed();
  }
  state.counters["client_MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["subscriptions"] = subs;
  state.counters["dropped"] = static_cast<double>(server.stats().dropped);
  state.counters["inbox_dropped"] = static_cast<double>(server.stats().inbox_dropped);
}
BENCHMARK(BM_LiveView_FusionCycle)->ArgName("clients")->Arg(0)->Arg(4)->Iterations(2000);

// Whole runs of the teacher in builtin:door (virtual time, as fast as it goes) streamed to the
// live view; x_real_time: simulated seconds per wall second; x_real_time_cpu: per second of the
// run's thread's CPU time (what the run costs its own thread, waits for a CPU left out). arg:
// clients.
void BM_LiveView_ClosedLoop(benchmark::State& state) {
  RegisterNavWorlds();
  const RunLogScene scene = RunLogSceneFor(LoadWorld("builtin:door"));
  FoxgloveServer server(RunChannelTable(LogProfile::kJson, scene, {}), AnyPort());
  const auto clients = Clients(static_cast<int>(state.range(0)), server);
  NavRunConfig c;
  double sim_s = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    RunLogOptions lo;
    lo.also = &server;
    RunLog log("", scene, "", lo);
    TeacherPolicy t;
    const NavRunOutput o = RunNavigation("builtin:door", t, nullptr, c, &log);
    log.Close();
    sim_s += o.metrics.time_s;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  state.counters["x_real_time"] = sim_s / wall_s;
  // kIsRate divides by the thread's CPU time.
  state.counters["x_real_time_cpu"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  std::uint64_t bytes = 0;
  int subs = 0;
  for (const auto& cl : clients) {
    bytes += cl->bytes();
    subs += cl->subscribed();
  }
  state.counters["client_MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["subscriptions"] = subs;
  state.counters["dropped"] = static_cast<double>(server.stats().dropped);
  state.counters["inbox_dropped"] = static_cast<double>(server.stats().inbox_dropped);
}
BENCHMARK(BM_LiveView_ClosedLoop)
    ->ArgName("clients")
    ->Arg(0)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sv::bench

BENCHMARK_MAIN();
