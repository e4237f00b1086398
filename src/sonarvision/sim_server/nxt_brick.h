#pragma once
// A simulated NXT brick: answers the direct commands of nxt_protocol.h for an NxtSim robot, so
// the NXT driver (and anything on the far side of a Bluetooth link) can be tested without the
// hardware. Motors run at power/100 x full_power_degps, count tacho degrees and stop at their
// tacho limits; the wheel motors drive the simulated robot, the mount motor's finished moves
// turn its sensor mount; LSWRITE 02 42 on the ultrasonic port fires the simulated sensor.
// Requests the brick refuses get the documented status codes (unknown opcode 0xBE, insane
// packet 0xBF, bad port 0xF0, bus error 0xDD on a port not set to low speed).
//
// @code
//   NxtSim robot(world, start, {}, 1);
//   NxtBrickSim brick(robot, {});
//   std::thread t([&] { brick.Serve(*link, stop); });   // Bluetooth-framed telegrams
// @endcode

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <vector>

#include "sonarvision/drivers/byte_stream.h"
#include "sonarvision/drivers/nxt_protocol.h"
#include "sonarvision/sim/nxt_sim.h"

namespace sv {

struct NxtBrickConfig {
  int left_port = 1, right_port = 2, tilt_port = 0, pan_port = -1, ultrasonic_port = 3;
  double wheel_radius_m = 0.028, track_m = 0.115, full_power_degps = 900.0, mount_gear = 1.0;
  std::uint16_t battery_mv = 8200;
  std::uint32_t sleep_limit_ms = 600000;
};

class NxtBrickSim {
 public:
  NxtBrickSim(NxtSim& robot, NxtBrickConfig config);
  /// Lets `dt` of motor time pass (wheels drive the robot, finished mount moves turn it).
  void Advance(Duration dt);
  /// One telegram in; the reply telegram out (empty when none is asked for).
  std::vector<std::uint8_t> Handle(const std::vector<std::uint8_t>& telegram);
  /// Serves Bluetooth-framed telegrams until `stop`, advancing with the wall clock. A bad
  /// length ends the session (the framing cannot resynchronise): returns.
  void Serve(ByteStream& link, const std::atomic<bool>& stop);
  /// The robot's webcam, safe to use while Serve() runs on another thread.
  FrameSource& webcam() { return webcam_; }
  std::uint64_t telegrams() const { return telegrams_; }
  std::uint64_t refused() const { return refused_; }

 private:
  struct Motor {
    nxt::OutputState state;
    double rotation_deg = 0, tacho_deg = 0, block_deg = 0;
    double run_deg = 0;  // moved since the current tacho-limited run started
  };
  class Webcam final : public FrameSource {
   public:
    explicit Webcam(NxtBrickSim& b) : b_(b) {}
    std::optional<CameraFrame> TakeFrame() override;

   private:
    NxtBrickSim& b_;
  };
  std::vector<std::uint8_t> Answer(const nxt::Command& c, std::uint8_t* status);
  /// The commands that name a port in their first argument.
  std::vector<std::uint8_t> AnswerPortCommand(const nxt::Command& c, std::uint8_t* status);
  void AnswerSetOutputState(const nxt::Command& c, std::uint8_t* status);
  std::vector<std::uint8_t> AnswerGetOutputState(int p) const;
  void AnswerResetMotorPosition(const nxt::Command& c, int p);
  void AnswerSetInputMode(const nxt::Command& c, int p, std::uint8_t* status);
  void AnswerLsWrite(const nxt::Command& c, int p, std::uint8_t* status);
  std::vector<std::uint8_t> AnswerLsRead(int p);

  NxtSim& robot_;
  NxtBrickConfig config_;
  std::recursive_mutex mu_;
  std::array<Motor, 3> motors_{};
  std::array<nxt::InputValues, 4> inputs_{};
  std::array<std::vector<std::uint8_t>, 4> ls_rx_{};
  Webcam webcam_{*this};
  std::uint64_t telegrams_ = 0, refused_ = 0;
};

}  // namespace sv
