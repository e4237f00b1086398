#include "sonarvision/sim_server/arcos_server.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <thread>

#include "sonarvision/core/error.h"
#include "sonarvision/core/version.h"
#include "sonarvision/drivers/arcos.h"

namespace sv {
namespace {

using WallTime = std::chrono::steady_clock::time_point;
constexpr double kHalfTrack_m = 0.2;  // wheel speeds reported in SIPs: v -+ w * half track
constexpr double kPi2 = 6.283185307179586;

}  // namespace

void ArcosServerConfig::Validate() const {
  if (port < 0 || port > 65535) throw InputError("sim serve: --port must be in [0, 65535]");
  if (!robot_params && subclass != "p3at" && subclass != "p3at-sh")
    throw InputError("sim serve: subclass must be p3at or p3at-sh");
  if (sip_period.count() < 10) throw InputError("sim serve: SIP period must be >= 10 ms");
  if (watchdog.count() < 100) throw InputError("sim serve: watchdog must be >= 100 ms");
  if (!(time_scale > 0 && time_scale <= 100)) throw InputError("sim serve: time scale in (0, 100]");
  if (max_output_bytes < 1024) throw InputError("sim serve: output buffer must be >= 1024 bytes");
}

struct ArcosServer::Session {
  std::unique_ptr<ByteStream> link;
  PacketReader reader;
  enum class Stage { kSync0, kSync1, kSync2, kReady, kOpen, kClosed } stage = Stage::kSync0;
  bool enabled = false, sonar_on = true;
  double v_mps = 0.0, w_radps = 0.0;
  double max_v_mps = 1.2, max_w_radps = 300.0 * kPi2 / 360.0;
  WallTime last_command, next_sip;
  Pose2 odom_origin;                      // SETO: odometry is reported relative to this
  std::map<int, double> pending_sonar_m;  // transducer -> latest range since the last SIP
  std::uint64_t bad_seen = 0;
  bool serial = false;           // a pty: the link stays; a session ends when the client closes it
  bool active = false;           // the client has sent something on this connection
  bool failed = false;           // a write to the client failed
  bool sim_stat_stream = false;  // SIM_STAT 2: a SIMSTAT before each SIP
  WallTime last_sip{};           // SIMSTAT's LastInterval: the wall time between two SIPs
  double last_interval_ms = 0.0;
  /// A fresh session on the same link.
  void Restart() {
    auto l = std::move(link);
    const bool ser = serial;
    *this = Session{};
    link = std::move(l);
    serial = ser;
  }
  std::vector<std::uint8_t> out;  // encoded packets the link has not taken yet
  void Send(const std::vector<std::uint8_t>& body) {
    const auto packet = EncodePacket(body);
    out.insert(out.end(), packet.begin(), packet.end());
  }
  /// SYNC0, SYNC1, SYNC2 in turn (anything out of turn is ignored); SYNC2 is answered with the
  /// robot's name, class and subclass.
  void Handshake(std::uint8_t id, const std::string& subclass) {
    if (id == arcos::kSync0) {
      Send({arcos::kSync0});
      stage = Stage::kSync1;
    } else if (id == arcos::kSync1 && stage == Stage::kSync1) {
      Send({arcos::kSync1});
      stage = Stage::kSync2;
    } else if (id == arcos::kSync2 && stage == Stage::kSync2) {
      Send(EncodeSync2Body("sonarvision", "Pioneer", subclass));
      stage = Stage::kReady;
    }
  }
  /// The motion commands (ENABLE, SETV, SETRV, VEL, RVEL, ROTATE, VEL2, STOP, E_STOP), with
  /// `value` the integer argument (0 without one) and `raw` VEL2's packed wheel speeds; false
  /// for any other command.
  bool Motion(std::uint8_t id, double value, int raw) {
    switch (id) {
      case arcos::kEnable:
        enabled = value != 0;
        if (!enabled) v_mps = w_radps = 0.0;
        return true;
      case arcos::kSetV:
        if (value > 0) max_v_mps = value / 1000.0;
        return true;
      case arcos::kSetRV:
        if (value > 0) max_w_radps = value * kPi2 / 360.0;
        return true;
      case arcos::kVel:
        v_mps = std::clamp(value / 1000.0, -max_v_mps, max_v_mps);
        return true;
      case arcos::kRVel:
      case arcos::kRotate:
        w_radps = std::clamp(value * kPi2 / 360.0, -max_w_radps, max_w_radps);
        return true;
      case arcos::kVel2:
        Vel2(raw);
        return true;
      case arcos::kStop:
      case arcos::kEStop:
        v_mps = w_radps = 0.0;
        return true;
      default:
        return false;
    }
  }
  /// VEL2: the left and right wheel speeds (signed bytes, 20 mm/s units) packed in 16 bits.
  void Vel2(int raw) {
    const auto packed = static_cast<std::int16_t>(static_cast<std::uint16_t>(raw & 0xffff));
    const double left = static_cast<std::int8_t>(static_cast<std::uint16_t>(packed) >> 8) * 0.020;
    const double right = static_cast<std::int8_t>(packed & 0xff) * 0.020;
    v_mps = std::clamp((left + right) / 2, -max_v_mps, max_v_mps);
    w_radps = std::clamp((right - left) / (2 * kHalfTrack_m), -max_w_radps, max_w_radps);
  }
};

namespace {

Pose2 FromSimPose(const SimPose& p) {
  return {p.x_mm / 1000.0, p.y_mm / 1000.0, WrapAngle(p.th_deg * kPi2 / 360.0)};
}

SimPose ToSimPose(const Pose2& p) {
  return {static_cast<std::int32_t>(std::lround(p.x_m * 1000.0)),
          static_cast<std::int32_t>(std::lround(p.y_m * 1000.0)),
          static_cast<std::int32_t>(std::lround(WrapAngle(p.heading_rad) * 360.0 / kPi2))};
}

/// SIM_MESSAGE sent as a length byte and the characters, without the string type byte.
std::string RawText(const std::vector<std::uint8_t>& raw) {
  if (raw.empty()) return {};
  const std::size_t n = std::min<std::size_t>(raw[0], raw.size() - 1);
  return std::string(raw.begin() + 1, raw.begin() + 1 + static_cast<std::ptrdiff_t>(n));
}

std::uint16_t Ms16(double ms) {
  return static_cast<std::uint16_t>(std::clamp(std::lround(ms), 0L, 65535L));
}

/// CONFIG's answer: the P3-AT's values with the served subclass, SIP cycle, watchdog and the
/// session's speed limits.
RobotConfigPacket ConfigPacket(const ArcosServerConfig& config, double max_v_mps,
                               double max_w_radps) {
  RobotConfigPacket p;
  p.subtype = config.served_subclass();
  if (const auto& rp = config.robot_params) {
    if (rp->max_velocity_mmps > 0)
      p.trans_vel_top = static_cast<std::uint16_t>(std::min(65535.0, rp->max_velocity_mmps));
    if (rp->max_rot_velocity_degps > 0)
      p.rot_vel_top = static_cast<std::uint16_t>(std::min(65535.0, rp->max_rot_velocity_degps));
  }
  p.serial = "SIM";
  p.sip_cycle_ms = static_cast<std::uint8_t>(std::min<long>(255, config.sip_period.count()));
  p.watchdog_ms = static_cast<std::uint16_t>(std::min<long>(65535, config.watchdog.count()));
  p.trans_vel_max = static_cast<std::uint16_t>(std::lround(max_v_mps * 1000));
  p.rot_vel_max = static_cast<std::uint16_t>(std::lround(max_w_radps * 360.0 / kPi2));
  return p;
}

}  // namespace

ArcosServer::ArcosServer(Simulator& sim, ArcosServerConfig config) : sim_(sim), config_(config) {
  config_.Validate();
  if (sim_.robot_count() == 0) throw InputError("sim serve: the world has no robot to serve");
  for (int i = 0; i < sim_.robot_count(); ++i) {
    auto s = std::make_unique<Session>();
    if (config_.pty) {
      auto [master, path] = OpenPtyMaster();
      s->link = std::move(master);
      s->serial = true;
      pty_paths_.push_back(path);
    } else {
      listeners_.push_back(
          std::make_unique<TcpListener>(config_.address, config_.port == 0 ? 0 : config_.port + i));
      listeners_.back()->set_send_buffer(32 * 1024);  // minutes of SIPs
    }
    sessions_.push_back(std::move(s));
  }
}

std::string ArcosServer::serial_path(int robot) const {
  if (!config_.pty) throw InputError("sim serve: robots are served over TCP, not a terminal");
  return pty_paths_.at(static_cast<std::size_t>(robot));
}

ArcosServer::~ArcosServer() = default;

int ArcosServer::port(int robot) const {
  if (config_.pty) throw InputError("sim serve: robots are served on terminals, not TCP ports");
  return listeners_.at(static_cast<std::size_t>(robot))->port();
}

ArcosServerStats ArcosServer::stats() const {
  return {sessions_count_.load(), sips_.load(),       commands_.load(),  bad_.load(),
          dropped_.load(),        overflowed_.load(), sim_stats_.load(), messages_.load()};
}

void ArcosServer::Run(const std::atomic<bool>& stop) {
  const WallTime wall0 = std::chrono::steady_clock::now();
  const TimePoint sim0 = sim_.now();
  while (!stop.load() && exit_code_ < 0) {
    const WallTime now = std::chrono::steady_clock::now();
    std::unique_lock<std::mutex> lock(sim_mu_);
    for (int i = 0; i < sim_.robot_count(); ++i) {
      Session& s = *sessions_[static_cast<std::size_t>(i)];
      if (!s.link && !config_.pty) {
        if (auto link =
                listeners_[static_cast<std::size_t>(i)]->Accept(std::chrono::milliseconds(0))) {
          s = Session{};
          s.link = std::move(link);
          s.last_command = now;
          ++sessions_count_;
        }
      }
      if (s.link) Serve(i, s);
    }
    OverrideDrives();
    // Keep simulated time in step with the wall clock.
    const double target_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() *
        config_.time_scale;
    while (ToSeconds(sim_.now() - sim0) < target_s) sim_.Step();
    if (step_hook_) step_hook_();
    for (int i = 0; i < sim_.robot_count(); ++i) {
      Session& s = *sessions_[static_cast<std::size_t>(i)];
      for (const RangeReading& r : sim_.robot(i).TakeRanges()) {
        if (range_hook_) range_hook_(i, r);
        if (s.link && s.stage == Session::Stage::kOpen && s.sonar_on)
          s.pending_sonar_m[r.transducer] = r.range_m;
      }
      if (s.link && s.stage == Session::Stage::kOpen && !s.failed &&
          std::chrono::steady_clock::now() >= s.next_sip) {
        try {
          SendSip(i, s);
        } catch (const std::exception&) {
          s.failed = true;  // the peer is gone: Serve() ends its connection only
        }
        s.next_sip += config_.sip_period;
        try {
          Flush(s);
        } catch (const std::exception&) {
          EndSession(i, s, true);
        }
      }
    }
    lock.unlock();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::lock_guard<std::mutex> lock(sim_mu_);
  for (int i = 0; i < sim_.robot_count(); ++i) sim_.robot(i).Drive({});
}

void ArcosServer::OverrideDrives() {
  if (!drive_override_) return;
  overridden_.resize(static_cast<std::size_t>(sim_.robot_count()), false);
  for (int i = 0; i < sim_.robot_count(); ++i) {
    const std::optional<DriveCommand> c = drive_override_(i);
    const Session& s = *sessions_[static_cast<std::size_t>(i)];
    if (c) {
      sim_.robot(i).Drive(*c);
    } else if (overridden_[static_cast<std::size_t>(i)] && !s.link) {
      sim_.robot(i).Drive({});  // no client to give it back to (Serve() drives a linked one)
    }
    overridden_[static_cast<std::size_t>(i)] = c.has_value();
  }
}

RobotTruth ArcosServer::truth(int robot) const {
  std::lock_guard<std::mutex> lock(sim_mu_);
  return sim_.truth(robot);
}

void ArcosServer::Serve(int robot, Session& s) {
  bool ended = s.failed;
  try {
    const auto bytes = s.link->Read(4096, std::chrono::milliseconds(0));
    if (!bytes.empty() && s.serial && !s.active) {
      s.active = true;  // a terminal has no accept(): a session starts with its first bytes
      s.last_command = std::chrono::steady_clock::now();
      ++sessions_count_;
    }
    s.reader.Feed(bytes);
    while (auto body = s.reader.Next()) {
      ++commands_;
      s.last_command = std::chrono::steady_clock::now();
      Handle(robot, s, *body);
      Flush(s);
      if (!s.link || s.stage == Session::Stage::kClosed) break;
    }
    Flush(s);
    const std::uint64_t bad = s.reader.bad_checksums() + s.reader.bad_lengths();
    bad_ += bad - s.bad_seen;
    s.bad_seen = bad;
    if (s.reader.buffered() > 4096) throw IoError("input buffer overflow");
  } catch (const std::exception&) {
    // The peer vanished, the link failed or it sent something we refuse: end its session only.
    ended = true;
  }
  if (ended || s.stage == Session::Stage::kClosed) {
    EndSession(robot, s, ended);
    return;
  }
  // The watchdog: a client silent this long stops its robot.
  if (s.enabled && std::chrono::steady_clock::now() - s.last_command > config_.watchdog) {
    s.v_mps = s.w_radps = 0.0;
  }
  sim_.robot(robot).Drive(s.enabled ? DriveCommand{s.v_mps, s.w_radps} : DriveCommand{});
}

// Hands the pending output to the link without waiting; throws once more than
// max_output_bytes are left (the client stopped reading).
void ArcosServer::Flush(Session& s) {
  if (!s.out.empty()) {
    const std::size_t n = s.link->WriteSome(s.out.data(), s.out.size());
    s.out.erase(s.out.begin(), s.out.begin() + static_cast<std::ptrdiff_t>(n));
  }
  if (s.out.size() > config_.max_output_bytes) {
    ++overflowed_;
    throw IoError(s.link->Describe() + ": output buffer overflow (the client does not read)");
  }
}

void ArcosServer::EndSession(int robot, Session& s, bool dropped) {
  if (dropped && (!s.serial || s.active)) ++dropped_;
  if (s.serial) {
    s.Restart();  // the terminal stays; the next client starts from SYNC0
  } else {
    s.link.reset();
  }
  sim_.robot(robot).Drive({});
}

void ArcosServer::Handle(int robot, Session& s, const std::vector<std::uint8_t>& body) {
  using Stage = Session::Stage;
  const std::uint8_t id = body[0];
  if (id == arcos::kSimSetPose) {
    sim_.Teleport(robot, FromSimPose(DecodeSimSetPose(body)));
    return;
  }
  if (id == arcos::kSimCtrl) {
    SimControl(robot, s, DecodeSimCtrl(body));
    return;
  }
  const ArcosCommand c = DecodeCommand(body);
  const bool has_arg = c.arg != ArcosCommand::Arg::kNone;
  // The handshake: ID 0/1/2 without an argument are SYNC0/1/2 until the robot is open.
  if (s.stage != Stage::kOpen && !has_arg && id <= arcos::kSync2) {
    s.Handshake(id, config_.served_subclass());
    return;
  }
  const double value = c.arg == ArcosCommand::Arg::kInt ? c.value : 0.0;
  if (s.Motion(id, value, c.value)) return;
  switch (id) {
    case arcos::kOpen:
      if (s.stage == Stage::kReady || s.stage == Stage::kOpen) {
        s.stage = Stage::kOpen;
        s.next_sip = std::chrono::steady_clock::now();
        sim_.ResetRobot(robot);  // a new session: odometry from the origin
        s.odom_origin = {0, 0, 0};
      }
      break;
    case arcos::kClose:
      s.enabled = false;
      s.v_mps = s.w_radps = 0.0;
      sim_.robot(robot).Drive({});
      s.stage = Stage::kClosed;  // stops SIPs; a TCP client is hung up on
      break;
    case arcos::kConfig:
      s.Send(EncodeConfigBody(ConfigPacket(config_, s.max_v_mps, s.max_w_radps)));
      break;
    case arcos::kHostBaud:
      // A serial line changes speed after this command; a terminal pair has none to change.
      if (s.serial && value >= 0 && value <= 4) {
        s.link->SetBaud(arcos::kHostBaudRates[static_cast<int>(value)]);
      }
      break;
    case arcos::kSetO:
      s.odom_origin = sim_.robot(robot).Odometry().pose;
      break;
    case arcos::kSonar:
      s.sonar_on = value != 0;
      break;
    case arcos::kSimReset:
      sim_.ResetRobot(robot);
      s.odom_origin = {0, 0, 0};
      s.v_mps = s.w_radps = 0.0;
      break;
    case arcos::kSimStat:
      // None or 1: one SIMSTAT now; 2: one before each SIP; 0: no more.
      s.sim_stat_stream = c.arg == ArcosCommand::Arg::kInt && c.value == 2;
      if (c.arg != ArcosCommand::Arg::kInt || c.value == 1 || c.value == 2) SendSimStat(robot, s);
      break;
    case arcos::kSimMessage:
      Say(robot, c.arg == ArcosCommand::Arg::kString ? c.text : RawText(c.raw));
      break;
    case arcos::kSimExit:
      exit_code_ = std::clamp(c.arg == ArcosCommand::Arg::kInt ? c.value : 0, 0, 255);
      Say(robot, "SIM_EXIT " + std::to_string(exit_code_.load()) + ": the simulator exits");
      break;
    default:
      break;  // PULSE, SETA, SETRA, BATTERYINFO, ...: accepted
  }
}

void ArcosServer::SendSip(int robot, Session& s) {
  const WallTime now = std::chrono::steady_clock::now();
  if (s.last_sip != WallTime{})
    s.last_interval_ms = std::chrono::duration<double, std::milli>(now - s.last_sip).count();
  s.last_sip = now;
  if (s.sim_stat_stream) SendSimStat(robot, s);
  const OdometryReading o = sim_.robot(robot).Odometry();
  const Vec2 p = s.odom_origin.InverseTransform(o.pose.position());
  const Pose2 rel{p.x, p.y, o.pose.heading_rad - s.odom_origin.heading_rad};
  const double f = config_.DistConvFactor();
  Sip sip;
  sip.moving = std::abs(o.forward_mps) > 1e-3 || std::abs(o.turn_radps) > 1e-3;
  sip.x = static_cast<std::uint16_t>(static_cast<long>(std::lround(rel.x_m * 1000.0 / f)) & 0x7fff);
  sip.y = static_cast<std::uint16_t>(static_cast<long>(std::lround(rel.y_m * 1000.0 / f)) & 0x7fff);
  sip.th = static_cast<std::int16_t>(std::lround(WrapAngle(rel.heading_rad) * 4096.0 / kPi2));
  sip.left_vel =
      static_cast<std::int16_t>(std::lround((o.forward_mps - o.turn_radps * kHalfTrack_m) * 1000));
  sip.right_vel =
      static_cast<std::int16_t>(std::lround((o.forward_mps + o.turn_radps * kHalfTrack_m) * 1000));
  sip.stall_bump = o.stalled ? 0x0101 : 0;
  sip.flags = static_cast<std::uint16_t>((s.enabled ? 1 : 0) | (s.sonar_on ? 0x2 : 0));
  for (const auto& [k, r] : s.pending_sonar_m) {
    if (sip.sonar.size() >= 32) break;
    sip.sonar.push_back({static_cast<std::uint8_t>(k), static_cast<std::uint16_t>(std::clamp(
                                                           std::lround(r * 1000.0), 0L, 5000L))});
  }
  s.pending_sonar_m.clear();
  sip.rot_vel = static_cast<std::int16_t>(std::lround(o.turn_radps * 360.0 / kPi2 * 10.0));
  s.Send(EncodeSipBody(sip));
  ++sips_;
}

void ArcosServer::SendSimStat(int robot, Session& s) {
  SimStat st;
  st.flags = arcos::kSimStatHaveMap;  // the world is the map; no georeference
  const double period_ms = static_cast<double>(config_.sip_period.count());
  st.sim_interval_ms = Ms16(period_ms * config_.time_scale);
  st.real_interval_ms = Ms16(period_ms);
  st.last_interval_ms = Ms16(s.last_interval_ms > 0 ? s.last_interval_ms : period_ms);
  st.truth = ToSimPose(sim_.truth(robot).pose);
  s.Send(EncodeSimStatBody(st));
  ++sim_stats_;
}

void ArcosServer::SimControl(int robot, Session& s, const SimCtrl& c) {
  switch (c.op) {
    case arcos::kSimCtrlSimInfo: {
      std::vector<std::uint8_t> b{arcos::kSimInfoPac};
      for (const std::string& str : {std::string("sonarvision"), std::string(kVersion)}) {
        b.insert(b.end(), str.begin(), str.end());
        b.push_back(0);
      }
      // Flags 0 (no GUI, no restart), one device: the sonar, on or off.
      for (std::uint32_t v : {0u, 1u})
        for (int k = 0; k < 4; ++k) b.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
      for (const char* str : {"sonar_1", "sonar"}) {
        b.insert(b.end(), str, str + std::strlen(str));
        b.push_back(0);
      }
      b.insert(b.end(), {0, static_cast<std::uint8_t>(s.sonar_on ? 1 : 0), 0, 0, 0});
      s.Send(b);
      break;
    }
    case arcos::kSimCtrlLogState: {
      const RobotTruth t = sim_.truth(robot);
      Say(robot, "state: true pose " + std::to_string(t.pose.x_m) + " " +
                     std::to_string(t.pose.y_m) + " m " + std::to_string(t.pose.heading_rad) +
                     " rad, " + std::to_string(t.collisions) + " collisions, " +
                     (s.enabled ? "motors on" : "motors off"));
      break;
    }
    default:
      // Loading maps, log rotation and ghost mode: the world is fixed and there is no log file.
      Say(robot, "SIM_CTRL " + std::to_string(c.op) + " not supported (ignored)");
      break;
  }
}

void ArcosServer::Say(int robot, const std::string& text) {
  ++messages_;
  if (message_hook_) message_hook_(robot, text);
}

}  // namespace sv
