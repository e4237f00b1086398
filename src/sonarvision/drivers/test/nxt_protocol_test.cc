#include "sonarvision/drivers/nxt_protocol.h"

#include <gtest/gtest.h>
#include "sonarvision/core/test/expect_error.h"

namespace sv::nxt {
namespace {

using Bytes = std::vector<std::uint8_t>;

// The Bluetooth Developer Kit's own example: play a 523 Hz tone for 500 ms, no reply.
TEST(NxtProtocol, PlayToneMatchesTheDocumentedExample) {
  EXPECT_EQ(FrameBluetooth(PlayTone(523, 500, false)),
            (Bytes{0x06, 0x00, 0x80, 0x03, 0x0B, 0x02, 0xF4, 0x01}));
  EXPECT_THROW_WITH(PlayTone(100, 10, false), NxtError, "tone frequency 100 Hz");  // below 200 Hz
}

TEST(NxtProtocol, SetOutputStateLaysOutItsArguments) {
  OutputState s;
  s.port = 1;  // B
  s.power = 75;
  s.mode = kMotorOn | kRegulated;
  s.regulation = kRegulationSpeed;
  s.run_state = kRunRunning;
  s.tacho_limit = 360;
  EXPECT_EQ(
      FrameBluetooth(SetOutputState(s, false)),
      (Bytes{0x0C, 0x00, 0x80, 0x04, 0x01, 0x4B, 0x05, 0x01, 0x00, 0x20, 0x68, 0x01, 0x00, 0x00}));
  s.power = -100;
  EXPECT_EQ(SetOutputState(s, true)[0], 0x00);  // reply required
  EXPECT_EQ(SetOutputState(s, true)[3], 0x9C);  // -100 as a signed byte
  Command c = DecodeCommand(SetOutputState(s, true));
  EXPECT_TRUE(c.reply_required);
  EXPECT_EQ(DecodeSetOutputState(c), s);
  s.power = 101;
  EXPECT_THROW_WITH(SetOutputState(s, false), NxtError, "power beyond -100..100");
  s.power = 0;
  s.port = 3;  // there is no output D
  EXPECT_THROW_WITH(SetOutputState(s, false), NxtError, "port 3");
}

// The ultrasonic sensor: input 4 as LOWSPEED_9V raw, then "read byte 0" over I2C.
TEST(NxtProtocol, UltrasonicSequenceBytes) {
  EXPECT_EQ(SetInputMode(3, kLowSpeed9V, kRawMode, true), (Bytes{0x00, 0x05, 0x03, 0x0B, 0x00}));
  EXPECT_EQ(LsWrite(3, {0x02, 0x42}, 1, true), (Bytes{0x00, 0x0F, 0x03, 0x02, 0x01, 0x02, 0x42}));
  EXPECT_EQ(LsGetStatus(3), (Bytes{0x00, 0x0E, 0x03}));
  EXPECT_EQ(LsRead(3), (Bytes{0x00, 0x10, 0x03}));
  EXPECT_EQ(KeepAlive(false), (Bytes{0x80, 0x0D}));
  EXPECT_EQ(GetBatteryLevel(), (Bytes{0x00, 0x0B}));
  EXPECT_EQ(GetOutputState(2), (Bytes{0x00, 0x06, 0x02}));
  EXPECT_EQ(GetInputValues(0), (Bytes{0x00, 0x07, 0x00}));
  EXPECT_EQ(ResetMotorPosition(0, true, false), (Bytes{0x80, 0x0A, 0x00, 0x01}));
  EXPECT_THROW_WITH(LsWrite(4, {}, 1, true), NxtError, "port 4");
  EXPECT_THROW_WITH(LsWrite(3, Bytes(17, 0), 1, true), NxtError, "LSWRITE of more than 16 bytes");
}

// Replies have the documented sizes: GETOUTPUTSTATE 25 bytes, GETINPUTVALUES 16, LSREAD 20,
// LSGETSTATUS 4, KEEPALIVE 7, GETBATTERYLEVEL 5.
TEST(NxtProtocol, RepliesDecodeAtTheirDocumentedSizes) {
  OutputStateReply o;
  o.state.port = 2;
  o.state.power = -30;
  o.state.run_state = kRunRunning;
  o.tacho_count = -1234;
  o.rotation_count = 99999;
  const Bytes os = EncodeReply(kGetOutputState, kSuccess, EncodeOutputStateValues(o));
  ASSERT_EQ(os.size(), 25u);
  const OutputStateReply back = DecodeOutputState(DecodeReply(os));
  EXPECT_EQ(back.state, o.state);
  EXPECT_EQ(back.tacho_count, -1234);
  EXPECT_EQ(back.rotation_count, 99999);

  InputValues v;
  v.port = 3;
  v.valid = true;
  v.type = kLowSpeed9V;
  v.scaled = -7;
  const Bytes iv = EncodeReply(kGetInputValues, kSuccess, EncodeInputValuesValues(v));
  ASSERT_EQ(iv.size(), 16u);
  EXPECT_EQ(DecodeInputValues(DecodeReply(iv)).scaled, -7);

  Bytes ls = {0x02, kLsRead, 0x00, 0x01, 0x2A};
  ls.resize(20, 0);
  EXPECT_EQ(DecodeLsRead(DecodeReply(ls)), (Bytes{0x2A}));
  EXPECT_EQ(DecodeLsBytesReady(DecodeReply(Bytes{0x02, kLsGetStatus, 0x00, 0x01})), 1);
  EXPECT_EQ(DecodeKeepAliveMs(DecodeReply(Bytes{0x02, kKeepAlive, 0x00, 0x40, 0x77, 0x1B, 0x00})),
            1800000u);  // 30 minutes
  EXPECT_EQ(DecodeBatteryMillivolts(DecodeReply(Bytes{0x02, kGetBatteryLevel, 0x00, 0x1C, 0x20})),
            8220);
}

TEST(NxtProtocol, BadRepliesNameTheFieldOrTheStatus) {
  const Bytes os = EncodeReply(kGetOutputState, kSuccess, EncodeOutputStateValues({}));
  for (std::size_t n = 3; n < os.size(); ++n) {
    SCOPED_TRACE(n);
    EXPECT_THROW_WITH(DecodeOutputState(DecodeReply(Bytes(os.begin(), os.begin() + long(n)))),
                      NxtError, "truncated at");
  }
  try {
    DecodeOutputState(DecodeReply(Bytes(os.begin(), os.end() - 2)));
  } catch (const NxtError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated at rotation count"), std::string::npos)
        << e.what();
  }
  try {
    DecodeLsBytesReady(DecodeReply(Bytes{0x02, kLsGetStatus, kBusError}));
    FAIL();
  } catch (const NxtError& e) {
    EXPECT_NE(std::string(e.what()).find("communication bus error"), std::string::npos);
  }
  EXPECT_THROW_WITH(DecodeReply(Bytes{0x00, 0x06}), NxtError, "reply of 2 bytes");
  EXPECT_THROW_WITH(DecodeReply(Bytes{0x00, 0x06, 0x00}), NxtError,
                    "not a reply telegram (type 0)");
  EXPECT_THROW_WITH(DecodeKeepAliveMs(DecodeReply(Bytes{0x02, kLsRead, 0})), NxtError,
                    "the reply is to opcode 16");
  Bytes lsbad = {0x02, kLsRead, 0x00, 17};
  lsbad.resize(20, 0);
  EXPECT_THROW_WITH(DecodeLsRead(DecodeReply(lsbad)), NxtError, "LSREAD reply says 17 bytes");
  EXPECT_THROW_WITH(DecodeCommand(Bytes{0x55, 0x01}), NxtError, "unknown command type 85");
  EXPECT_EQ(StatusText(0xBE), "unknown command opcode");
}

TEST(NxtProtocol, BluetoothFramingSplitsTelegramsAndRefusesBadLengths) {
  BluetoothReader r;
  Bytes stream = FrameBluetooth(KeepAlive(true));
  const Bytes second = FrameBluetooth(LsRead(3));
  stream.insert(stream.end(), second.begin(), second.end());
  std::vector<Bytes> got;
  for (std::uint8_t b : stream) {
    r.Feed(Bytes{b});
    while (auto t = r.Next()) got.push_back(*t);
  }
  EXPECT_EQ(got, (std::vector<Bytes>{KeepAlive(true), LsRead(3)}));
  r.Feed(Bytes{0x41, 0x00});  // 65 bytes: beyond the 64-byte maximum
  EXPECT_THROW_WITH(r.Next(), NxtError, "Bluetooth length 65 (1..64)");
  r.Feed(Bytes{0x02, 0x00, 0x80, 0x0D});  // after the error the reader starts afresh
  EXPECT_EQ(r.Next(), KeepAlive(false));
  EXPECT_THROW_WITH(FrameBluetooth(Bytes(65, 0)), NxtError, "telegram of 65 bytes (1..64)");
}

}  // namespace
}  // namespace sv::nxt
