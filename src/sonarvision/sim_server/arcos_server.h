#pragma once
// The simulator as a Pioneer, the way MobileSim serves it (docs/arcos.md): each simulated robot is
// a TCP server speaking ARCOS — the SYNC0/1/2 handshake (name "sonarvision", class "Pioneer", the
// announced subclass), OPEN, a standard SIP every 100 ms with odometry in the subclass's units and
// the sonar readings that came in since the last one, motion commands (VEL, RVEL, VEL2, ROTATE,
// STOP, E_STOP, ENABLE, SETV, SETRV, SETO), MobileSim's simulator commands (SIM_SET_POSE,
// SIM_RESET, SIM_STAT answered with SIMSTAT packets, SIM_MESSAGE, SIM_EXIT, SIM_CTRL; section 8),
// a 2 s watchdog, CONFIG answered with the P3-AT's values (or a robot parameter file's), and
// CLOSE. Robots are served on TCP ports or, for serial
// clients, on pseudo-terminals. The one place where `drivers` meets `sim`.
//
// One thread serves every robot: it paces the simulator against the wall clock, accepts one
// client per robot, and reads only well-formed packets (a garbage-sending or vanishing client
// loses its own session, no one else's). It never waits on a client: each session's output
// goes through a bounded buffer that is written without blocking, and a client that lets it
// overflow (it stopped reading) is hung up on.
//
// @code
//   Simulator sim(LoadWorld("builtin:corridor"), DefaultNavSimConfig(), 1);
//   ArcosServer server(sim, ArcosServerConfig{});  // robot i on port 8101 + i
//   std::atomic<bool> stop{false};
//   server.Run(stop);
// @endcode

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "sonarvision/drivers/byte_stream.h"
#include "sonarvision/robot/robot_params.h"
#include "sonarvision/sim/simulator.h"

namespace sv {

struct SimCtrl;

struct ArcosServerConfig {
  std::string address = "127.0.0.1";  ///< another address only by explicit choice
  int port = 8101;                    ///< robot i listens on port + i (0: any free ports)
  std::string subclass = "p3at";      ///< "p3at" (DistConvFactor 0.465) or "p3at-sh" (1.0)
  /// --robot-params: the announced subclass, the SIPs' DistConvFactor and CONFIG's top speeds
  /// come from this parameter file instead.
  std::optional<RobotParams> robot_params;
  std::chrono::milliseconds sip_period{100};
  std::chrono::milliseconds watchdog{2000};  ///< no command this long: the robot stops
  double time_scale = 1.0;                   ///< simulated seconds per wall second
  /// Serve each robot on a pseudo-terminal instead of TCP (a serial client opens
  /// serial_path(i)); the session restarts whenever the client closes the terminal.
  bool pty = false;
  /// Output a client may leave unread beyond what its link buffers; past it the client is
  /// dropped.
  std::size_t max_output_bytes = 64 * 1024;
  void Validate() const;
  double DistConvFactor() const {
    if (robot_params) return robot_params->dist_conv_factor;
    return subclass == "p3at" ? 0.465 : 1.0;
  }
  /// The subclass SYNC2 and CONFIG announce.
  const std::string& served_subclass() const {
    return robot_params ? robot_params->subclass : subclass;
  }
};

struct ArcosServerStats {
  std::uint64_t sessions = 0, sips_sent = 0, commands = 0;
  std::uint64_t bad_packets = 0;         ///< bad checksums and false headers
  std::uint64_t dropped_clients = 0;     ///< closed by the peer or by a link error
  std::uint64_t overflowed_clients = 0;  ///< of those, dropped for not reading their output
  std::uint64_t sim_stats = 0;           ///< SIMSTAT packets sent
  std::uint64_t messages = 0;            ///< SIM_MESSAGE texts and simulator-command notes
};

class ArcosServer {
 public:
  ArcosServer(Simulator& sim, ArcosServerConfig config);
  ~ArcosServer();
  /// The port robot i listens on (TCP).
  int port(int robot) const;
  /// The serial device a client opens for robot i (pty mode).
  std::string serial_path(int robot) const;
  /// Called by Run() after each batch of simulator steps, on its thread (e.g. to render and
  /// publish camera frames). Set before Run().
  void SetStepHook(std::function<void()> hook) { step_hook_ = std::move(hook); }
  /// Called by Run(), on its thread, with each sonar reading of each robot as it is taken from
  /// the simulator (whether or not a client listens). Set before Run().
  void SetRangeHook(std::function<void(int robot, const RangeReading&)> hook) {
    range_hook_ = std::move(hook);
  }
  /// Called by Run(), on its thread, for each robot before each batch of simulator steps: a
  /// command it returns replaces the one the robot's client gave, for that batch (the client's
  /// session, its commands and its SIPs go on as before; e.g. a viewer's teleop). Once it
  /// returns none again, the robot follows its client's latest command (stands, without one).
  /// Set before Run().
  void SetDriveOverride(std::function<std::optional<DriveCommand>(int robot)> hook) {
    drive_override_ = std::move(hook);
  }
  /// Called on Run()'s thread with each SIM_MESSAGE a client sends and each line the server
  /// says about a simulator command (SIM_EXIT, SIM_CTRL). Set before Run().
  void SetMessageHook(std::function<void(int robot, const std::string& text)> hook) {
    message_hook_ = std::move(hook);
  }
  /// Serves until `stop` is set (checked every 10 ms) or a client sends SIM_EXIT.
  void Run(const std::atomic<bool>& stop);
  ArcosServerStats stats() const;
  /// Robot i's true state, safe to call while Run() serves on another thread.
  RobotTruth truth(int robot) const;
  /// The exit code a client asked for with SIM_EXIT (0..255), or -1.
  int exit_code() const { return exit_code_.load(); }

 private:
  struct Session;
  void Serve(int robot, Session& s);
  void OverrideDrives();
  void Handle(int robot, Session& s, const std::vector<std::uint8_t>& body);
  void SendSip(int robot, Session& s);
  void SendSimStat(int robot, Session& s);
  void SimControl(int robot, Session& s, const SimCtrl& c);
  void Say(int robot, const std::string& text);
  void Flush(Session& s);
  void EndSession(int robot, Session& s, bool dropped);

  Simulator& sim_;
  mutable std::mutex sim_mu_;  // held by Run() while it steps and serves; by truth()
  ArcosServerConfig config_;
  std::vector<std::unique_ptr<TcpListener>> listeners_;
  std::vector<std::string> pty_paths_;
  std::function<void()> step_hook_;
  std::function<void(int, const RangeReading&)> range_hook_;
  std::function<void(int, const std::string&)> message_hook_;
  std::function<std::optional<DriveCommand>(int)> drive_override_;
  std::vector<bool> overridden_;  // Run()'s: robot i drove by the override last batch
  std::atomic<int> exit_code_{-1};
  std::vector<std::unique_ptr<Session>> sessions_;
  mutable std::atomic<std::uint64_t> sessions_count_{0}, sips_{0}, commands_{0}, bad_{0},
      dropped_{0}, overflowed_{0}, sim_stats_{0}, messages_{0};
};

}  // namespace sv
