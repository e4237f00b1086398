#include "sonarvision/drivers/nxt_protocol.h"

#include <algorithm>

namespace sv::nxt {
namespace {

void Put16(std::vector<std::uint8_t>& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v & 0xff));
  b.push_back(static_cast<std::uint8_t>(v >> 8));
}
void Put32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xff));
}

std::uint8_t Type(bool reply) { return reply ? kDirect : kDirectNoReply; }

// A telegram's first bytes, with room reserved for what follows (GCC 12 warns, wrongly, about
// growing a vector made from an initializer list).
std::vector<std::uint8_t> Start(std::initializer_list<std::uint8_t> head, std::size_t more) {
  std::vector<std::uint8_t> b;
  b.reserve(head.size() + more);
  for (std::uint8_t x : head) b.push_back(x);
  return b;
}

class Cursor {
 public:
  Cursor(std::span<const std::uint8_t> b, std::string what) : b_(b), what_(std::move(what)) {}
  std::uint8_t U8(const char* f) {
    Need(1, f);
    return b_[pos_++];
  }
  std::uint16_t U16(const char* f) {
    Need(2, f);
    const auto v = static_cast<std::uint16_t>(b_[pos_] | (b_[pos_ + 1] << 8));
    pos_ += 2;
    return v;
  }
  std::uint32_t U32(const char* f) {
    Need(4, f);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(b_[pos_ + i]) << (8 * i);
    pos_ += 4;
    return v;
  }

 private:
  void Need(std::size_t n, const char* f) {
    if (pos_ + n > b_.size())
      throw NxtError("nxt: " + what_ + " truncated at " + f + " (byte " + std::to_string(pos_) +
                     " of " + std::to_string(b_.size()) + ")");
  }
  std::span<const std::uint8_t> b_;
  std::string what_;
  std::size_t pos_ = 0;
};

void CheckPort(std::uint8_t port, std::uint8_t max, const char* what) {
  if (port > max) throw NxtError(std::string("nxt: ") + what + " port " + std::to_string(port));
}

void ExpectOk(const Reply& r, std::uint8_t opcode, const char* what) {
  if (r.opcode != opcode)
    throw NxtError(std::string("nxt: ") + what + ": the reply is to opcode " +
                   std::to_string(r.opcode));
  if (r.status != kSuccess)
    throw NxtError(std::string("nxt: ") + what + ": " + StatusText(r.status));
}

}  // namespace

std::string StatusText(std::uint8_t s) {
  switch (s) {
    case 0x00:
      return "success";
    case 0x20:
      return "pending communication transaction in progress";
    case 0x40:
      return "specified mailbox queue is empty";
    case 0xBD:
      return "request failed (e.g. specified file not found)";
    case 0xBE:
      return "unknown command opcode";
    case 0xBF:
      return "insane packet";
    case 0xC0:
      return "data contains out-of-range values";
    case 0xDD:
      return "communication bus error";
    case 0xDE:
      return "no free memory in communication buffer";
    case 0xDF:
      return "specified channel/connection is not valid";
    case 0xE0:
      return "specified channel/connection not configured or busy";
    case 0xEC:
      return "no active program";
    case 0xED:
      return "illegal size specified";
    case 0xEE:
      return "illegal mailbox queue ID specified";
    case 0xEF:
      return "attempted to access invalid field of a structure";
    case 0xF0:
      return "bad input or output specified";
    case 0xFB:
      return "insufficient memory available";
    case 0xFF:
      return "bad arguments";
    default:
      return "status 0x" + std::string(1, "0123456789ABCDEF"[s >> 4]) +
             std::string(1, "0123456789ABCDEF"[s & 15]);
  }
}

std::vector<std::uint8_t> PlayTone(std::uint16_t frequency_hz, std::uint16_t duration_ms,
                                   bool reply) {
  if (frequency_hz < 200 || frequency_hz > 14000)
    throw NxtError("nxt: tone frequency " + std::to_string(frequency_hz) + " Hz (200..14000)");
  std::vector<std::uint8_t> b = Start({Type(reply), kPlayTone}, 4);
  Put16(b, frequency_hz);
  Put16(b, duration_ms);
  return b;
}

std::vector<std::uint8_t> SetOutputState(const OutputState& s, bool reply) {
  if (s.port > 2 && s.port != 0xFF) CheckPort(s.port, 2, "output");
  if (s.power < -100 || s.power > 100) throw NxtError("nxt: power beyond -100..100");
  if (s.turn_ratio < -100 || s.turn_ratio > 100) throw NxtError("nxt: turn ratio beyond +-100");
  std::vector<std::uint8_t> b =
      Start({Type(reply), kSetOutputState, s.port, static_cast<std::uint8_t>(s.power), s.mode,
             s.regulation, static_cast<std::uint8_t>(s.turn_ratio), s.run_state},
            4);
  Put32(b, s.tacho_limit);
  return b;
}

std::vector<std::uint8_t> SetInputMode(std::uint8_t port, std::uint8_t type, std::uint8_t mode,
                                       bool reply) {
  CheckPort(port, 3, "input");
  return {Type(reply), kSetInputMode, port, type, mode};
}

std::vector<std::uint8_t> GetOutputState(std::uint8_t port) {
  CheckPort(port, 2, "output");
  return {kDirect, kGetOutputState, port};
}

std::vector<std::uint8_t> GetInputValues(std::uint8_t port) {
  CheckPort(port, 3, "input");
  return {kDirect, kGetInputValues, port};
}

std::vector<std::uint8_t> ResetMotorPosition(std::uint8_t port, bool relative, bool reply) {
  CheckPort(port, 2, "output");
  return {Type(reply), kResetMotorPosition, port, static_cast<std::uint8_t>(relative ? 1 : 0)};
}

std::vector<std::uint8_t> GetBatteryLevel() { return {kDirect, kGetBatteryLevel}; }
std::vector<std::uint8_t> KeepAlive(bool reply) { return {Type(reply), kKeepAlive}; }

std::vector<std::uint8_t> LsGetStatus(std::uint8_t port) {
  CheckPort(port, 3, "input");
  return {kDirect, kLsGetStatus, port};
}

std::vector<std::uint8_t> LsWrite(std::uint8_t port, const std::vector<std::uint8_t>& tx,
                                  std::uint8_t rx_length, bool reply) {
  CheckPort(port, 3, "input");
  if (tx.size() > 16 || rx_length > 16) throw NxtError("nxt: LSWRITE of more than 16 bytes");
  std::vector<std::uint8_t> b = Start(
      {Type(reply), kLsWrite, port, static_cast<std::uint8_t>(tx.size()), rx_length}, tx.size());
  b.insert(b.end(), tx.begin(), tx.end());
  return b;
}

std::vector<std::uint8_t> LsRead(std::uint8_t port) {
  CheckPort(port, 3, "input");
  return {kDirect, kLsRead, port};
}

Reply DecodeReply(std::span<const std::uint8_t> t) {
  if (t.size() < 3) throw NxtError("nxt: reply of " + std::to_string(t.size()) + " bytes");
  if (t[0] != kReplyType)
    throw NxtError("nxt: not a reply telegram (type " + std::to_string(t[0]) + ")");
  return {t[1], t[2], std::vector<std::uint8_t>(t.begin() + 3, t.end())};
}

std::vector<std::uint8_t> EncodeReply(std::uint8_t opcode, std::uint8_t status,
                                      const std::vector<std::uint8_t>& values) {
  std::vector<std::uint8_t> b = Start({kReplyType, opcode, status}, values.size());
  b.insert(b.end(), values.begin(), values.end());
  return b;
}

OutputStateReply DecodeOutputState(const Reply& r) {
  ExpectOk(r, kGetOutputState, "GETOUTPUTSTATE");
  Cursor c(r.values, "GETOUTPUTSTATE reply");
  OutputStateReply o;
  o.state.port = c.U8("port");
  o.state.power = static_cast<std::int8_t>(c.U8("power"));
  o.state.mode = c.U8("mode");
  o.state.regulation = c.U8("regulation mode");
  o.state.turn_ratio = static_cast<std::int8_t>(c.U8("turn ratio"));
  o.state.run_state = c.U8("run state");
  o.state.tacho_limit = c.U32("tacho limit");
  o.tacho_count = static_cast<std::int32_t>(c.U32("tacho count"));
  o.block_tacho_count = static_cast<std::int32_t>(c.U32("block tacho count"));
  o.rotation_count = static_cast<std::int32_t>(c.U32("rotation count"));
  return o;
}

std::vector<std::uint8_t> EncodeOutputStateValues(const OutputStateReply& s) {
  std::vector<std::uint8_t> b{
      s.state.port,       static_cast<std::uint8_t>(s.state.power),      s.state.mode,
      s.state.regulation, static_cast<std::uint8_t>(s.state.turn_ratio), s.state.run_state};
  Put32(b, s.state.tacho_limit);
  Put32(b, static_cast<std::uint32_t>(s.tacho_count));
  Put32(b, static_cast<std::uint32_t>(s.block_tacho_count));
  Put32(b, static_cast<std::uint32_t>(s.rotation_count));
  return b;
}

InputValues DecodeInputValues(const Reply& r) {
  ExpectOk(r, kGetInputValues, "GETINPUTVALUES");
  Cursor c(r.values, "GETINPUTVALUES reply");
  InputValues v;
  v.port = c.U8("port");
  v.valid = c.U8("valid") != 0;
  v.calibrated = c.U8("calibrated") != 0;
  v.type = c.U8("sensor type");
  v.mode = c.U8("sensor mode");
  v.raw = c.U16("raw value");
  v.normalized = c.U16("normalized value");
  v.scaled = static_cast<std::int16_t>(c.U16("scaled value"));
  v.calibrated_value = static_cast<std::int16_t>(c.U16("calibrated value"));
  return v;
}

std::vector<std::uint8_t> EncodeInputValuesValues(const InputValues& v) {
  std::vector<std::uint8_t> b = Start({v.port, static_cast<std::uint8_t>(v.valid),
                                       static_cast<std::uint8_t>(v.calibrated), v.type, v.mode},
                                      8);
  Put16(b, v.raw);
  Put16(b, v.normalized);
  Put16(b, static_cast<std::uint16_t>(v.scaled));
  Put16(b, static_cast<std::uint16_t>(v.calibrated_value));
  return b;
}

std::uint16_t DecodeBatteryMillivolts(const Reply& r) {
  ExpectOk(r, kGetBatteryLevel, "GETBATTERYLEVEL");
  return Cursor(r.values, "GETBATTERYLEVEL reply").U16("voltage");
}

std::uint32_t DecodeKeepAliveMs(const Reply& r) {
  ExpectOk(r, kKeepAlive, "KEEPALIVE");
  return Cursor(r.values, "KEEPALIVE reply").U32("sleep time limit");
}

std::uint8_t DecodeLsBytesReady(const Reply& r) {
  ExpectOk(r, kLsGetStatus, "LSGETSTATUS");
  return Cursor(r.values, "LSGETSTATUS reply").U8("bytes ready");
}

std::vector<std::uint8_t> DecodeLsRead(const Reply& r) {
  ExpectOk(r, kLsRead, "LSREAD");
  Cursor c(r.values, "LSREAD reply");
  const std::uint8_t n = c.U8("bytes read");
  if (n > 16) throw NxtError("nxt: LSREAD reply says " + std::to_string(n) + " bytes (max 16)");
  std::vector<std::uint8_t> out;
  for (int i = 0; i < 16; ++i) {
    const std::uint8_t b = c.U8("rx data");
    if (i < n) out.push_back(b);
  }
  return out;
}

Command DecodeCommand(std::span<const std::uint8_t> t) {
  if (t.size() < 2) throw NxtError("nxt: telegram of " + std::to_string(t.size()) + " bytes");
  Command c;
  const std::uint8_t type = t[0];
  if (type != kDirect && type != kDirectNoReply && type != kSystem && type != kSystemNoReply)
    throw NxtError("nxt: unknown command type " + std::to_string(type));
  c.reply_required = (type & 0x80) == 0;
  c.system = (type & 0x01) != 0;
  c.opcode = t[1];
  c.args.assign(t.begin() + 2, t.end());
  return c;
}

OutputState DecodeSetOutputState(const Command& c) {
  Cursor k(c.args, "SETOUTPUTSTATE");
  OutputState s;
  s.port = k.U8("port");
  s.power = static_cast<std::int8_t>(k.U8("power"));
  s.mode = k.U8("mode");
  s.regulation = k.U8("regulation mode");
  s.turn_ratio = static_cast<std::int8_t>(k.U8("turn ratio"));
  s.run_state = k.U8("run state");
  s.tacho_limit = k.U32("tacho limit");
  return s;
}

std::vector<std::uint8_t> FrameBluetooth(std::span<const std::uint8_t> telegram) {
  if (telegram.empty() || telegram.size() > kMaxTelegram)
    throw NxtError("nxt: telegram of " + std::to_string(telegram.size()) + " bytes (1..64)");
  std::vector<std::uint8_t> b(telegram.size() + 2);
  b[0] = static_cast<std::uint8_t>(telegram.size() & 0xff);
  b[1] = static_cast<std::uint8_t>(telegram.size() >> 8);
  std::copy(telegram.begin(), telegram.end(), b.begin() + 2);
  return b;
}

void BluetoothReader::Feed(std::span<const std::uint8_t> bytes) {
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
}

std::optional<std::vector<std::uint8_t>> BluetoothReader::Next() {
  if (buf_.size() < 2) return std::nullopt;
  const std::size_t n = buf_[0] | (buf_[1] << 8);
  if (n == 0 || n > kMaxTelegram) {
    buf_.clear();  // no header to hunt for: what follows cannot be trusted
    throw NxtError("nxt: Bluetooth length " + std::to_string(n) + " (1..64)");
  }
  if (buf_.size() < 2 + n) return std::nullopt;
  std::vector<std::uint8_t> t(buf_.begin() + 2, buf_.begin() + 2 + static_cast<long>(n));
  buf_.erase(buf_.begin(), buf_.begin() + 2 + static_cast<long>(n));
  return t;
}

}  // namespace sv::nxt
