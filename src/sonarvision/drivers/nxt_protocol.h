#pragma once
// The LEGO Mindstorms NXT's direct commands (the NXT Bluetooth Developer Kit's "Direct
// Commands" appendix): telegrams of a command type byte, an opcode and little-endian
// arguments; replies of 0x02, the opcode, a status byte and the values. Over Bluetooth every
// telegram is preceded by its length as two bytes, LSB first (at most 64); over USB it is not.
// Pure functions over bytes, tested against the documented sequences.
//
// @code
//   // Play a 523 Hz tone for 500 ms, no reply: 06 00 80 03 0B 02 F4 01 over Bluetooth.
//   auto bytes = nxt::FrameBluetooth(nxt::PlayTone(523, 500, false));
//   auto us = nxt::LsWrite(3, {0x02, 0x42}, 1, true);  // ask the ultrasonic sensor for byte 0
// @endcode

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sonarvision/core/error.h"

namespace sv::nxt {

inline constexpr std::uint8_t kDirect = 0x00, kSystem = 0x01, kReplyType = 0x02,
                              kDirectNoReply = 0x80, kSystemNoReply = 0x81;
inline constexpr std::uint8_t kStartProgram = 0x00, kStopProgram = 0x01, kPlayTone = 0x03,
                              kSetOutputState = 0x04, kSetInputMode = 0x05, kGetOutputState = 0x06,
                              kGetInputValues = 0x07, kResetInputScaledValue = 0x08,
                              kResetMotorPosition = 0x0A, kGetBatteryLevel = 0x0B,
                              kStopSoundPlayback = 0x0C, kKeepAlive = 0x0D, kLsGetStatus = 0x0E,
                              kLsWrite = 0x0F, kLsRead = 0x10;
/// Output mode bits.
inline constexpr std::uint8_t kMotorOn = 0x01, kBrake = 0x02, kRegulated = 0x04;
/// Regulation modes.
inline constexpr std::uint8_t kRegulationIdle = 0, kRegulationSpeed = 1, kRegulationSync = 2;
/// Run states.
inline constexpr std::uint8_t kRunIdle = 0x00, kRunRampUp = 0x10, kRunRunning = 0x20,
                              kRunRampDown = 0x40;
/// Sensor types and modes used here.
inline constexpr std::uint8_t kNoSensor = 0x00, kSwitch = 0x01, kLowSpeed = 0x0A,
                              kLowSpeed9V = 0x0B, kRawMode = 0x00;
/// Status codes.
inline constexpr std::uint8_t kSuccess = 0x00, kPendingTransaction = 0x20, kBusError = 0xDD,
                              kUnknownOpcode = 0xBE, kInsanePacket = 0xBF, kOutOfRange = 0xC0,
                              kBadInputOutput = 0xF0, kBadArguments = 0xFF;
/// The ultrasonic sensor's I2C address and its first measurement register.
inline constexpr std::uint8_t kUltrasonicAddress = 0x02, kUltrasonicDistance0 = 0x42;
inline constexpr std::size_t kMaxTelegram = 64;

/// A malformed telegram or reply; the message names the field.
class NxtError : public InputError {
 public:
  using InputError::InputError;
};

/// "success", "pending communication transaction in progress", ... (the documented texts).
std::string StatusText(std::uint8_t status);

struct OutputState {
  std::uint8_t port = 0;  ///< 0..2 = A..C, 0xFF = all
  std::int8_t power = 0;  ///< -100..100
  std::uint8_t mode = 0;
  std::uint8_t regulation = kRegulationIdle;
  std::int8_t turn_ratio = 0;
  std::uint8_t run_state = kRunIdle;
  std::uint32_t tacho_limit = 0;  ///< degrees; 0 = run forever
  bool operator==(const OutputState&) const = default;
};
struct OutputStateReply {
  OutputState state;
  std::int32_t tacho_count = 0, block_tacho_count = 0, rotation_count = 0;
};
struct InputValues {
  std::uint8_t port = 0;
  bool valid = false, calibrated = false;
  std::uint8_t type = 0, mode = 0;
  std::uint16_t raw = 0, normalized = 0;
  std::int16_t scaled = 0, calibrated_value = 0;
};

// Telegrams (without the Bluetooth length). `reply` picks 0x00 (reply required) or 0x80.
std::vector<std::uint8_t> PlayTone(std::uint16_t frequency_hz, std::uint16_t duration_ms,
                                   bool reply);
std::vector<std::uint8_t> SetOutputState(const OutputState& s, bool reply);
std::vector<std::uint8_t> SetInputMode(std::uint8_t port, std::uint8_t type, std::uint8_t mode,
                                       bool reply);
std::vector<std::uint8_t> GetOutputState(std::uint8_t port);
std::vector<std::uint8_t> GetInputValues(std::uint8_t port);
std::vector<std::uint8_t> ResetMotorPosition(std::uint8_t port, bool relative, bool reply);
std::vector<std::uint8_t> GetBatteryLevel();
std::vector<std::uint8_t> KeepAlive(bool reply);
std::vector<std::uint8_t> LsGetStatus(std::uint8_t port);
/// At most 16 bytes each way.
std::vector<std::uint8_t> LsWrite(std::uint8_t port, const std::vector<std::uint8_t>& tx,
                                  std::uint8_t rx_length, bool reply);
std::vector<std::uint8_t> LsRead(std::uint8_t port);

/// A reply telegram: 0x02, the opcode it answers, the status, the values.
struct Reply {
  std::uint8_t opcode = 0;
  std::uint8_t status = kSuccess;
  std::vector<std::uint8_t> values;
};
Reply DecodeReply(std::span<const std::uint8_t> telegram);
std::vector<std::uint8_t> EncodeReply(std::uint8_t opcode, std::uint8_t status,
                                      const std::vector<std::uint8_t>& values);

// The values of successful replies; each throws NxtError naming the field it misses.
OutputStateReply DecodeOutputState(const Reply& r);
InputValues DecodeInputValues(const Reply& r);
std::uint16_t DecodeBatteryMillivolts(const Reply& r);
std::uint32_t DecodeKeepAliveMs(const Reply& r);
std::uint8_t DecodeLsBytesReady(const Reply& r);
/// The bytes an LSREAD returned (its count byte says how many of the 16 are data).
std::vector<std::uint8_t> DecodeLsRead(const Reply& r);
std::vector<std::uint8_t> EncodeOutputStateValues(const OutputStateReply& s);
std::vector<std::uint8_t> EncodeInputValuesValues(const InputValues& v);

/// A command telegram as the brick reads it.
struct Command {
  bool reply_required = false;
  bool system = false;
  std::uint8_t opcode = 0;
  std::vector<std::uint8_t> args;
};
Command DecodeCommand(std::span<const std::uint8_t> telegram);
/// SETOUTPUTSTATE's arguments; throws NxtError when short.
OutputState DecodeSetOutputState(const Command& c);

/// The Bluetooth framing: two length bytes (LSB first), then the telegram.
std::vector<std::uint8_t> FrameBluetooth(std::span<const std::uint8_t> telegram);
/// Splits a Bluetooth byte stream into telegrams. A length of 0 or over 64 cannot be
/// resynchronised on (the stream has no header to hunt for): Next() throws NxtError.
class BluetoothReader {
 public:
  void Feed(std::span<const std::uint8_t> bytes);
  std::optional<std::vector<std::uint8_t>> Next();

 private:
  std::vector<std::uint8_t> buf_;
};

}  // namespace sv::nxt
