#include "sonarvision/drivers/nxt_driver.h"

#include <algorithm>
#include <cmath>
#include <thread>

namespace sv {
namespace {

constexpr double kWheelDegPerRad = 57.29577951308232;

const char* OpName(std::uint8_t op) {
  switch (op) {
    case nxt::kSetOutputState:
      return "SETOUTPUTSTATE";
    case nxt::kSetInputMode:
      return "SETINPUTMODE";
    case nxt::kGetOutputState:
      return "GETOUTPUTSTATE";
    case nxt::kGetInputValues:
      return "GETINPUTVALUES";
    case nxt::kResetMotorPosition:
      return "RESETMOTORPOSITION";
    case nxt::kGetBatteryLevel:
      return "GETBATTERYLEVEL";
    case nxt::kKeepAlive:
      return "KEEPALIVE";
    case nxt::kLsGetStatus:
      return "LSGETSTATUS";
    case nxt::kLsWrite:
      return "LSWRITE";
    case nxt::kLsRead:
      return "LSREAD";
    default:
      return "command";
  }
}

// `what` prefixed with the link's name unless it names the link already.
std::string OnLink(const std::string& link, const std::string& what) {
  return what.rfind(link, 0) == 0 ? what : link + ": " + what;
}

}  // namespace

void NxtDriverConfig::Validate() const {
  auto out = [](int p) { return p >= 0 && p <= 2; };
  if (!out(left_port) || !out(right_port) || left_port == right_port)
    throw InputError("nxt: wheel ports must be two different outputs 0..2 (A..C)");
  if (tilt_port != -1 && !out(tilt_port)) throw InputError("nxt: tilt port in -1, 0..2");
  if (pan_port != -1 && !out(pan_port)) throw InputError("nxt: pan port in -1, 0..2");
  for (int p : {tilt_port, pan_port})
    if (p == left_port || p == right_port) throw InputError("nxt: a mount motor on a wheel port");
  if (tilt_port >= 0 && tilt_port == pan_port) throw InputError("nxt: pan and tilt on one port");
  if (ultrasonic_port < 0 || ultrasonic_port > 3) throw InputError("nxt: ultrasonic port 0..3");
  if (!(wheel_radius_m > 0 && track_m > 0 && full_power_degps > 0 && mount_gear > 0))
    throw InputError("nxt: wheel radius, track, full-power speed and gear must be > 0");
  if (mount_power < 5 || mount_power > 100) throw InputError("nxt: mount power in 5..100");
  if (reply_timeout.count() < 10 || ultrasonic_polls < 1)
    throw InputError("nxt: reply timeout >= 10 ms, at least one status poll");
}

NxtDriver::NxtDriver(std::unique_ptr<ByteStream> link, const Clock& clock, FrameSource* camera,
                     NxtDriverConfig config, EventLog* log)
    : link_(std::move(link)), clock_(clock), camera_(camera), config_(config), log_(log) {
  config_.Validate();
  if (!link_) throw DriverError("nxt: no link");
  name_ = link_->Describe();
  try {
    const std::uint32_t sleep_ms = nxt::DecodeKeepAliveMs(Transact(nxt::KeepAlive(true)));
    battery_mv_ = nxt::DecodeBatteryMillivolts(Transact(nxt::GetBatteryLevel()));
    Log("info", "NXT answers: battery " + std::to_string(battery_mv_) + " mV, sleep after " +
                    std::to_string(sleep_ms / 1000) + " s");
    const auto st = Transact(nxt::SetInputMode(static_cast<std::uint8_t>(config_.ultrasonic_port),
                                               nxt::kLowSpeed9V, nxt::kRawMode, true));
    if (st.status != nxt::kSuccess)
      throw DriverError(name_ + ": SETINPUTMODE: " + nxt::StatusText(st.status));
    for (int p : {config_.left_port, config_.right_port, config_.tilt_port, config_.pan_port})
      if (p >= 0) Send(nxt::ResetMotorPosition(static_cast<std::uint8_t>(p), false, false));
  } catch (const nxt::NxtError& e) {
    throw DriverError(name_ + ": " + e.what());
  } catch (const IoError& e) {
    throw DriverError(name_ + ": " + e.what());
  }
  last_keepalive_ = std::chrono::steady_clock::now();
  odometry_.stamp = clock_.Now();
}

NxtDriver::~NxtDriver() { Close(); }

void NxtDriver::Log(const std::string& level, const std::string& m) const {
  if (log_ != nullptr) log_->Write({clock_.Now(), level, name_ + ": " + m});
}

void NxtDriver::Send(const std::vector<std::uint8_t>& telegram) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  try {
    link_->Write(nxt::FrameBluetooth(telegram));
  } catch (const IoError& e) {
    throw DriverError(OnLink(name_, e.what()));  // the brick is gone
  }
  ++stats_.telegrams;
}

nxt::Reply NxtDriver::Transact(const std::vector<std::uint8_t>& telegram) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Send(telegram);
  const std::uint8_t op = telegram.at(1);
  const auto deadline = std::chrono::steady_clock::now() + config_.reply_timeout;
  std::uint64_t others = 0;
  try {
    while (std::chrono::steady_clock::now() < deadline) {
      while (auto t = reader_.Next()) {
        const nxt::Reply r = nxt::DecodeReply(*t);
        if (r.opcode != op) {
          ++stats_.stale_replies;  // the answer to an earlier, timed-out request
          ++others;
          continue;
        }
        ++stats_.replies;
        return r;
      }
      reader_.Feed(link_->Read(256, std::chrono::milliseconds(5)));
    }
  } catch (const IoError& e) {
    throw DriverError(OnLink(name_, e.what()));  // closed by the peer, a failed read
  } catch (const nxt::NxtError& e) {
    throw DriverError(OnLink(name_, std::string(e.what()) + " (the link sends garbage)"));
  }
  throw DriverError(name_ + ": no reply to " + OpName(op) + " within " +
                    std::to_string(config_.reply_timeout.count()) + " ms" +
                    (others > 0 ? " (" + std::to_string(others) + " other telegrams came instead)"
                                : std::string(" (the brick is silent)")));
}

void NxtDriver::SetWheels(double left_degps, double right_degps) {
  auto power = [&](double degps) {
    return static_cast<std::int8_t>(
        std::clamp(std::lround(degps / config_.full_power_degps * 100.0), -100L, 100L));
  };
  for (auto [port, p] : {std::pair{config_.left_port, power(left_degps)},
                         std::pair{config_.right_port, power(right_degps)}}) {
    nxt::OutputState s;
    s.port = static_cast<std::uint8_t>(port);
    s.power = p;
    s.mode = nxt::kMotorOn | nxt::kBrake | nxt::kRegulated;
    s.regulation = nxt::kRegulationSpeed;
    s.run_state = nxt::kRunRunning;
    Send(nxt::SetOutputState(s, false));
  }
}

void NxtDriver::Drive(const DriveCommand& cmd) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  UpdateOdometry();
  DriveCommand c = cmd;
  if (!std::isfinite(c.forward_mps) || !std::isfinite(c.turn_radps)) c = {};
  command_ = c;
  const double half = config_.track_m / 2;
  const double to_deg = kWheelDegPerRad / config_.wheel_radius_m;
  try {
    SetWheels((c.forward_mps - c.turn_radps * half) * to_deg,
              (c.forward_mps + c.turn_radps * half) * to_deg);
  } catch (const IoError& e) {
    throw DriverError(name_ + ": " + e.what());
  }
}

void NxtDriver::UpdateOdometry() const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  const auto l = nxt::DecodeOutputState(
      Transact(nxt::GetOutputState(static_cast<std::uint8_t>(config_.left_port))));
  const auto r = nxt::DecodeOutputState(
      Transact(nxt::GetOutputState(static_cast<std::uint8_t>(config_.right_port))));
  const double to_m = config_.wheel_radius_m / kWheelDegPerRad;
  const double dl = (l.rotation_count - last_left_deg_) * to_m;
  const double dr = (r.rotation_count - last_right_deg_) * to_m;
  last_left_deg_ = l.rotation_count;
  last_right_deg_ = r.rotation_count;
  const double ds = (dl + dr) / 2, dth = (dr - dl) / config_.track_m;
  Pose2& p = odometry_.pose;
  const double mid = p.heading_rad + dth / 2;
  p = {p.x_m + ds * std::cos(mid), p.y_m + ds * std::sin(mid), WrapAngle(p.heading_rad + dth)};
  odometry_.forward_mps = command_.forward_mps;
  odometry_.turn_radps = command_.turn_radps;
  odometry_.stamp = clock_.Now();
}

OdometryReading NxtDriver::Odometry() const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  try {
    UpdateOdometry();
  } catch (const std::exception& e) {
    Log("warn", std::string("odometry: ") + e.what());  // the last known pose stands
  }
  return odometry_;
}

void NxtDriver::RunToLimit(const std::vector<std::pair<int, int>>& port_power,
                           std::uint32_t degrees) {
  if (degrees == 0) return;
  for (const auto& [port, power] : port_power) {
    nxt::OutputState s;
    s.port = static_cast<std::uint8_t>(port);
    s.power = static_cast<std::int8_t>(power);
    s.mode = nxt::kMotorOn | nxt::kBrake | nxt::kRegulated;
    s.regulation = nxt::kRegulationSpeed;
    s.run_state = nxt::kRunRunning;
    s.tacho_limit = degrees;
    Send(nxt::SetOutputState(s, false));
  }
  // Wait for every motor to reach its limit (its run state falls back to idle).
  const auto deadline = std::chrono::steady_clock::now() + config_.move_timeout;
  while (true) {
    bool running = false;
    for (const auto& pp : port_power) {
      const auto st = nxt::DecodeOutputState(
          Transact(nxt::GetOutputState(static_cast<std::uint8_t>(pp.first))));
      running = running || st.state.run_state != nxt::kRunIdle;
    }
    if (!running) return;
    if (std::chrono::steady_clock::now() > deadline) {
      StopAll();
      throw DriverError(name_ + ": a mount move did not finish within " +
                        std::to_string(config_.move_timeout.count()) + " ms");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void NxtDriver::MoveMount(Angle d_pan, Angle d_tilt) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  try {
    if (std::abs(d_tilt.degrees()) > 1e-9) {
      if (config_.tilt_port < 0) throw DriverError(name_ + ": no tilt motor configured");
      const int sign = d_tilt.degrees() > 0 ? 1 : -1;
      RunToLimit(
          {{config_.tilt_port, sign * config_.mount_power}},
          static_cast<std::uint32_t>(std::lround(std::abs(d_tilt.degrees()) * config_.mount_gear)));
    }
    if (std::abs(d_pan.degrees()) > 1e-9) {
      const int sign = d_pan.degrees() > 0 ? 1 : -1;
      if (config_.pan_port >= 0) {
        RunToLimit({{config_.pan_port, sign * config_.mount_power}},
                   static_cast<std::uint32_t>(
                       std::lround(std::abs(d_pan.degrees()) * config_.mount_gear)));
      } else {
        // Turn in place: each wheel rolls the arc (track / 2) * angle, in opposite directions.
        const double wheel_deg = std::abs(d_pan.radians()) * (config_.track_m / 2) /
                                 config_.wheel_radius_m * kWheelDegPerRad;
        UpdateOdometry();
        RunToLimit({{config_.left_port, -sign * config_.mount_power},
                    {config_.right_port, sign * config_.mount_power}},
                   static_cast<std::uint32_t>(std::lround(wheel_deg)));
        UpdateOdometry();
        command_ = {};
      }
    }
  } catch (const IoError& e) {
    throw DriverError(name_ + ": " + e.what());
  }
  mount_.pan = Angle::Radians(mount_.pan.radians() + d_pan.radians());
  mount_.tilt = Angle::Radians(mount_.tilt.radians() + d_tilt.radians());
}

MountAngles NxtDriver::Mount() const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  return mount_;
}

UltrasonicReading NxtDriver::Ping() {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  ++stats_.pings;
  UltrasonicReading out;
  const auto port = static_cast<std::uint8_t>(config_.ultrasonic_port);
  const nxt::Reply w =
      Transact(nxt::LsWrite(port, {nxt::kUltrasonicAddress, nxt::kUltrasonicDistance0}, 1, true));
  for (int i = 0; i < config_.ultrasonic_polls && w.status == nxt::kSuccess; ++i) {
    const nxt::Reply s = Transact(nxt::LsGetStatus(port));
    if (s.status == nxt::kSuccess && nxt::DecodeLsBytesReady(s) >= 1) {
      const auto bytes = nxt::DecodeLsRead(Transact(nxt::LsRead(port)));
      if (bytes.empty()) break;
      out.range_cm = bytes[0];
      out.echo = bytes[0] < 255;
      out.stamp = clock_.Now();
      return out;
    }
    if (s.status != nxt::kSuccess && s.status != nxt::kPendingTransaction &&
        s.status != nxt::kBusError)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ++stats_.failed_pings;
  Log("warn", "ultrasonic read failed (" + nxt::StatusText(w.status) + "): no echo reported");
  out.stamp = clock_.Now();
  return out;  // 255, no echo
}

CameraFrame NxtDriver::Grab() {
  if (camera_ == nullptr) throw DriverError(name_ + ": no camera configured");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (std::chrono::steady_clock::now() < deadline) {
    if (auto f = camera_->TakeFrame()) {
      f->odometry = Odometry();
      return *f;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  throw DriverError(name_ + ": the camera gave no frame within 1 s");
}

void NxtDriver::Wait(Duration d) {
  std::this_thread::sleep_for(d);
  std::lock_guard<std::recursive_mutex> lock(mu_);
  if (std::chrono::steady_clock::now() - last_keepalive_ > std::chrono::seconds(30)) {
    Send(nxt::KeepAlive(false));
    last_keepalive_ = std::chrono::steady_clock::now();
  }
}

void NxtDriver::StopAll() noexcept {
  try {
    nxt::OutputState s;
    s.port = 0xFF;  // every output
    s.mode = nxt::kMotorOn | nxt::kBrake | nxt::kRegulated;
    s.regulation = nxt::kRegulationSpeed;
    s.run_state = nxt::kRunRunning;
    Send(nxt::SetOutputState(s, false));
  } catch (...) {
    // A dead link: nothing more to send.
  }
}

void NxtDriver::Close() {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  if (closed_) return;
  closed_ = true;
  StopAll();
  link_->Close();
}

NxtDriverStats NxtDriver::stats() const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  return stats_;
}

}  // namespace sv
