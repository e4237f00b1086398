#pragma once
// A Lego Mindstorms NXT driven by direct commands (nxt_protocol.h) over a Bluetooth serial
// link (an rfcomm device, or any ByteStream), behind the same NxtInterface the recognition
// scenarios drive the simulator with. The build it expects is the paper's: two wheel motors,
// the ultrasonic sensor on a mount turned by the third motor (tilt), panned by turning the
// robot in place with the wheels, or by a motor when pan_port is set; a webcam on the PC.
//
// Drive() sets the wheel motors to speed-regulated power; Odometry() reads their rotation
// counts; MoveMount() runs the mount motor (or both wheels) to a tacho limit and waits for it
// to stop; Ping() asks the ultrasonic sensor for its first distance byte over the low-speed
// (I2C) port: LSWRITE 02 42, LSGETSTATUS until a byte is ready, LSREAD. A brick that does not
// answer in time is a DriverError naming the command; the motors are told to stop first.
//
// @code
//   WallClock clock;
//   auto cam = OpenCameraSource("v4l2:0", clock);
//   NxtDriver nxt(OpenSerial("/dev/rfcomm0", 115200), clock, cam.get());
//   RunScenario(Scenario::kRuc, nxt, ...);
// @endcode

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "sonarvision/core/time.h"
#include "sonarvision/drivers/byte_stream.h"
#include "sonarvision/drivers/event_log.h"
#include "sonarvision/drivers/nxt_protocol.h"
#include "sonarvision/drivers/pioneer.h"
#include "sonarvision/robot/nxt.h"

namespace sv {

struct NxtDriverConfig {
  int left_port = 1, right_port = 2;  ///< outputs B and C
  int tilt_port = 0;                  ///< output A
  int pan_port = -1;                  ///< -1: pan by turning in place with the wheels
  int ultrasonic_port = 3;            ///< input 4
  double wheel_radius_m = 0.028;      ///< the NXT kit's 56 mm wheels
  double track_m = 0.115;             ///< wheel centre to wheel centre
  double full_power_degps = 900.0;    ///< wheel speed at power 100 (regulated)
  double mount_gear = 1.0;            ///< motor degrees per mount degree
  int mount_power = 20;               ///< power for mount moves and in-place pans (180 deg/s)
  std::chrono::milliseconds reply_timeout{500};
  std::chrono::milliseconds move_timeout{5000};  ///< a mount move must finish within this
  int ultrasonic_polls = 20;                     ///< LSGETSTATUS attempts per ping
  void Validate() const;
};

struct NxtDriverStats {
  std::uint64_t telegrams = 0, replies = 0, stale_replies = 0, pings = 0, failed_pings = 0;
};

class NxtDriver final : public NxtInterface {
 public:
  /// Checks that the brick answers (KEEPALIVE, battery), sets the ultrasonic port to
  /// LOWSPEED_9V and resets the motor positions. `camera` may be null (Grab() then throws).
  NxtDriver(std::unique_ptr<ByteStream> link, const Clock& clock, FrameSource* camera,
            NxtDriverConfig config = {}, EventLog* log = nullptr);
  ~NxtDriver() override;
  NxtDriver(const NxtDriver&) = delete;
  NxtDriver& operator=(const NxtDriver&) = delete;

  void Drive(const DriveCommand& cmd) override;
  OdometryReading Odometry() const override;
  void MoveMount(Angle d_pan, Angle d_tilt) override;
  MountAngles Mount() const override;
  UltrasonicReading Ping() override;
  CameraFrame Grab() override;
  void Wait(Duration d) override;
  TimePoint Now() const override { return clock_.Now(); }

  /// Stops every motor and closes the link (idempotent).
  void Close();
  std::uint16_t battery_mv() const { return battery_mv_; }
  NxtDriverStats stats() const;

 private:
  nxt::Reply Transact(const std::vector<std::uint8_t>& telegram) const;
  void Send(const std::vector<std::uint8_t>& telegram) const;
  void SetWheels(double left_degps, double right_degps);
  void RunToLimit(const std::vector<std::pair<int, int>>& port_power, std::uint32_t degrees);
  void UpdateOdometry() const;
  void StopAll() noexcept;
  void Log(const std::string& level, const std::string& m) const;

  mutable std::unique_ptr<ByteStream> link_;
  const Clock& clock_;
  FrameSource* camera_;
  NxtDriverConfig config_;
  EventLog* log_;
  std::string name_;
  std::uint16_t battery_mv_ = 0;
  mutable std::recursive_mutex mu_;
  mutable nxt::BluetoothReader reader_;
  mutable NxtDriverStats stats_;
  mutable OdometryReading odometry_;
  mutable std::int32_t last_left_deg_ = 0, last_right_deg_ = 0;
  DriveCommand command_;
  MountAngles mount_;
  bool closed_ = false;
  std::chrono::steady_clock::time_point last_keepalive_;
};

}  // namespace sv
