#include "sonarvision/sim_server/nxt_brick.h"

#include <chrono>
#include <cmath>
#include <thread>

namespace sv {
namespace {

constexpr double kDegPerRad = 57.29577951308232;

void Put16(std::vector<std::uint8_t>& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v & 0xff));
  b.push_back(static_cast<std::uint8_t>(v >> 8));
}

}  // namespace

NxtBrickSim::NxtBrickSim(NxtSim& robot, NxtBrickConfig config) : robot_(robot), config_(config) {
  for (int i = 0; i < 3; ++i)
    motors_[static_cast<std::size_t>(i)].state.port = static_cast<std::uint8_t>(i);
  for (int i = 0; i < 4; ++i)
    inputs_[static_cast<std::size_t>(i)].port = static_cast<std::uint8_t>(i);
}

std::optional<CameraFrame> NxtBrickSim::Webcam::TakeFrame() {
  std::lock_guard<std::recursive_mutex> lock(b_.mu_);
  return b_.robot_.Grab();
}

void NxtBrickSim::Advance(Duration dt) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  const Duration step = std::chrono::milliseconds(10);
  for (Duration done{}; done < dt; done += step) {
    const double s = ToSeconds(std::min(step, dt - done));
    double moved[3] = {0, 0, 0};
    for (std::size_t i = 0; i < 3; ++i) {
      Motor& m = motors_[i];
      const bool on = (m.state.mode & nxt::kMotorOn) != 0 && m.state.run_state != nxt::kRunIdle;
      if (!on || m.state.power == 0) continue;
      double d = m.state.power / 100.0 * config_.full_power_degps * s;
      if (m.state.tacho_limit > 0) {
        const double left = m.state.tacho_limit - m.run_deg;
        if (std::abs(d) >= left) {
          d = std::copysign(left, d);
          m.state.run_state = nxt::kRunIdle;  // reached the limit: braked, idle
        }
        m.run_deg += std::abs(d);
      }
      m.rotation_deg += d;
      m.tacho_deg += d;
      m.block_deg += d;
      moved[i] = d;
      if (m.state.run_state == nxt::kRunIdle && m.state.tacho_limit > 0) {
        // A mount move ends: the simulated servo turns by what was commanded.
        const double total = std::copysign(m.run_deg, d) / config_.mount_gear;
        if (static_cast<int>(i) == config_.tilt_port)
          robot_.MoveMount(Angle::Degrees(0), Angle::Degrees(total));
        if (static_cast<int>(i) == config_.pan_port)
          robot_.MoveMount(Angle::Degrees(total), Angle::Degrees(0));
      }
    }
    const double wl = moved[config_.left_port] / kDegPerRad / s,
                 wr = moved[config_.right_port] / kDegPerRad / s;  // wheel rad/s
    const double r = config_.wheel_radius_m;
    robot_.Drive({r * (wl + wr) / 2, r * (wr - wl) / config_.track_m});
    robot_.Wait(FromSeconds(s));
  }
}

namespace {

/// The port a direct command names in its first argument, or -1 (with the status set) when the
/// argument is missing or above `max`.
int PortArg(const nxt::Command& c, int max, std::uint8_t* status) {
  if (c.args.empty()) {
    *status = nxt::kInsanePacket;
    return -1;
  }
  if (c.args[0] > max) {
    *status = nxt::kBadInputOutput;
    return -1;
  }
  return c.args[0];
}

}  // namespace

void NxtBrickSim::AnswerSetOutputState(const nxt::Command& c, std::uint8_t* status) {
  nxt::OutputState s;
  try {
    s = nxt::DecodeSetOutputState(c);
  } catch (const nxt::NxtError&) {
    *status = nxt::kInsanePacket;
    return;
  }
  if (s.port > 2 && s.port != 0xFF) {
    *status = nxt::kBadInputOutput;
    return;
  }
  if (s.power < -100 || s.power > 100) {
    *status = nxt::kOutOfRange;
    return;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (s.port != 0xFF && s.port != i) continue;
    Motor& m = motors_[i];
    m.state = s;
    m.state.port = static_cast<std::uint8_t>(i);
    m.run_deg = 0;
  }
}

std::vector<std::uint8_t> NxtBrickSim::AnswerGetOutputState(int p) const {
  const Motor& m = motors_[static_cast<std::size_t>(p)];
  nxt::OutputStateReply o;
  o.state = m.state;
  o.tacho_count = static_cast<std::int32_t>(std::lround(m.tacho_deg));
  o.block_tacho_count = static_cast<std::int32_t>(std::lround(m.block_deg));
  o.rotation_count = static_cast<std::int32_t>(std::lround(m.rotation_deg));
  return nxt::EncodeOutputStateValues(o);
}

void NxtBrickSim::AnswerResetMotorPosition(const nxt::Command& c, int p) {
  Motor& m = motors_[static_cast<std::size_t>(p)];
  if (c.args.size() > 1 && c.args[1] != 0) {
    m.block_deg = 0;
  } else {
    m.rotation_deg = 0;
  }
}

void NxtBrickSim::AnswerSetInputMode(const nxt::Command& c, int p, std::uint8_t* status) {
  if (c.args.size() < 3) {
    *status = nxt::kInsanePacket;
    return;
  }
  nxt::InputValues& in = inputs_[static_cast<std::size_t>(p)];
  in.type = c.args[1];
  in.mode = c.args[2];
  in.valid = true;
}

void NxtBrickSim::AnswerLsWrite(const nxt::Command& c, int p, std::uint8_t* status) {
  const nxt::InputValues& in = inputs_[static_cast<std::size_t>(p)];
  if (in.type != nxt::kLowSpeed && in.type != nxt::kLowSpeed9V) {
    *status = nxt::kBusError;
    return;
  }
  if (c.args.size() < 3 || c.args.size() < 3u + c.args[1] || c.args[1] > 16 || c.args[2] > 16) {
    *status = nxt::kInsanePacket;
    return;
  }
  const std::vector<std::uint8_t> tx(c.args.begin() + 3, c.args.begin() + 3 + c.args[1]);
  std::vector<std::uint8_t> rx(c.args[2], 0);
  if (p == config_.ultrasonic_port && tx.size() == 2 && tx[0] == nxt::kUltrasonicAddress &&
      tx[1] == nxt::kUltrasonicDistance0 && !rx.empty()) {
    const UltrasonicReading r = robot_.Ping();
    rx[0] = static_cast<std::uint8_t>(r.echo ? std::min(r.range_cm, 254) : 255);
  }
  ls_rx_[static_cast<std::size_t>(p)] = rx;
}

std::vector<std::uint8_t> NxtBrickSim::AnswerLsRead(int p) {
  std::vector<std::uint8_t> v;
  auto& rx = ls_rx_[static_cast<std::size_t>(p)];
  v.push_back(static_cast<std::uint8_t>(rx.size()));
  for (std::size_t i = 0; i < 16; ++i) v.push_back(i < rx.size() ? rx[i] : 0);
  rx.clear();
  return v;
}

std::vector<std::uint8_t> NxtBrickSim::AnswerPortCommand(const nxt::Command& c,
                                                         std::uint8_t* status) {
  using namespace nxt;
  const int max = c.opcode == kGetOutputState || c.opcode == kResetMotorPosition ? 2 : 3;
  const int p = PortArg(c, max, status);
  std::vector<std::uint8_t> v;
  if (p < 0) return v;
  switch (c.opcode) {
    case kGetOutputState:
      return AnswerGetOutputState(p);
    case kResetMotorPosition:
      AnswerResetMotorPosition(c, p);
      return v;
    case kSetInputMode:
      AnswerSetInputMode(c, p, status);
      return v;
    case kGetInputValues:
      return EncodeInputValuesValues(inputs_[static_cast<std::size_t>(p)]);
    case kLsWrite:
      AnswerLsWrite(c, p, status);
      return v;
    case kLsGetStatus:
      v.push_back(static_cast<std::uint8_t>(ls_rx_[static_cast<std::size_t>(p)].size()));
      return v;
    default:  // kLsRead
      return AnswerLsRead(p);
  }
}

std::vector<std::uint8_t> NxtBrickSim::Answer(const nxt::Command& c, std::uint8_t* status) {
  using namespace nxt;
  std::vector<std::uint8_t> v;
  if (c.system) {
    *status = kUnknownOpcode;  // system commands (files, firmware) are not simulated
    return v;
  }
  switch (c.opcode) {
    case kKeepAlive:
      for (int i = 0; i < 4; ++i)
        v.push_back(static_cast<std::uint8_t>(config_.sleep_limit_ms >> (8 * i)));
      return v;
    case kGetBatteryLevel:
      Put16(v, config_.battery_mv);
      return v;
    case kPlayTone:
    case kStopSoundPlayback:
      return v;
    case kSetOutputState:
      AnswerSetOutputState(c, status);
      return v;
    case kGetOutputState:
    case kResetMotorPosition:
    case kSetInputMode:
    case kGetInputValues:
    case kLsWrite:
    case kLsGetStatus:
    case kLsRead:
      return AnswerPortCommand(c, status);
    default:
      *status = kUnknownOpcode;
      return v;
  }
}

std::vector<std::uint8_t> NxtBrickSim::Handle(const std::vector<std::uint8_t>& telegram) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  ++telegrams_;
  nxt::Command c;
  try {
    c = nxt::DecodeCommand(telegram);
  } catch (const nxt::NxtError&) {
    ++refused_;
    return telegram.size() >= 2 ? nxt::EncodeReply(telegram[1], nxt::kInsanePacket, {})
                                : std::vector<std::uint8_t>{};
  }
  std::uint8_t status = nxt::kSuccess;
  std::vector<std::uint8_t> values = Answer(c, &status);
  if (status != nxt::kSuccess) {
    ++refused_;
    values.clear();
  }
  if (!c.reply_required) return {};
  return nxt::EncodeReply(c.opcode, status, values);
}

void NxtBrickSim::Serve(ByteStream& link, const std::atomic<bool>& stop) {
  nxt::BluetoothReader reader;
  auto last = std::chrono::steady_clock::now();
  try {
    while (!stop) {
      reader.Feed(link.Read(256, std::chrono::milliseconds(5)));
      const auto now = std::chrono::steady_clock::now();
      Advance(std::chrono::duration_cast<Duration>(now - last));
      last = now;
      while (auto t = reader.Next()) {
        const auto reply = Handle(*t);
        if (!reply.empty()) link.Write(nxt::FrameBluetooth(reply));
      }
    }
  } catch (const nxt::NxtError&) {
    // A framing error: this connection is over.
  } catch (const IoError&) {
    // The host hung up.
  }
}

}  // namespace sv
