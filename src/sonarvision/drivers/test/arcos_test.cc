#include "sonarvision/drivers/arcos.h"

#include <gtest/gtest.h>
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

using Bytes = std::vector<std::uint8_t>;

// The worked examples of docs/arcos.md section 1, accepted by ARIA.
TEST(Arcos, DocumentedPackets) {
  EXPECT_EQ(EncodeCommand(arcos::kSync0), (Bytes{0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00}));
  EXPECT_EQ(EncodeCommand(arcos::kSync1), (Bytes{0xFA, 0xFB, 0x03, 0x01, 0x00, 0x01}));
  EXPECT_EQ(EncodeCommand(arcos::kSync2), (Bytes{0xFA, 0xFB, 0x03, 0x02, 0x00, 0x02}));
  EXPECT_EQ(EncodeCommand(arcos::kEnable, 1),
            (Bytes{0xFA, 0xFB, 0x06, 0x04, 0x3B, 0x01, 0x00, 0x05, 0x3B}));
  EXPECT_EQ(EncodeCommand(arcos::kVel, 200),
            (Bytes{0xFA, 0xFB, 0x06, 0x0B, 0x3B, 0xC8, 0x00, 0xD3, 0x3B}));
  EXPECT_EQ(EncodeCommand(arcos::kVel, -200),
            (Bytes{0xFA, 0xFB, 0x06, 0x0B, 0x1B, 0xC8, 0x00, 0xD3, 0x1B}));
  // Odd length: the last byte XORed into the low byte.
  const Bytes hi = EncodeCommand(arcos::kSimMessage, std::string("hi"));
  EXPECT_EQ(hi, (Bytes{0xFA, 0xFB, 0x07, 0xEE, 0x2B, 0x02, 0x68, 0x69, 0xF0, 0xFA}));
  // -300 as an argument: 1B 2C 01.
  const Bytes m300 = EncodeCommand(arcos::kRVel, -300);
  EXPECT_EQ(Bytes(m300.begin() + 4, m300.begin() + 7), (Bytes{0x1B, 0x2C, 0x01}));
}

TEST(Arcos, CommandsRoundTrip) {
  PacketReader r;
  for (const Bytes& p :
       {EncodeCommand(arcos::kVel, -300), EncodeCommand(arcos::kPolling, std::string("12345678")),
        EncodeCommand(arcos::kStop)}) {
    r.Feed(p);
  }
  const auto a = DecodeCommand(*r.Next());
  EXPECT_EQ(a.id, arcos::kVel);
  EXPECT_EQ(a.arg, ArcosCommand::Arg::kInt);
  EXPECT_EQ(a.value, -300);
  const auto b = DecodeCommand(*r.Next());
  EXPECT_EQ(b.arg, ArcosCommand::Arg::kString);
  EXPECT_EQ(b.text, "12345678");
  const auto c = DecodeCommand(*r.Next());
  EXPECT_EQ(c.id, arcos::kStop);
  EXPECT_EQ(c.arg, ArcosCommand::Arg::kNone);
  EXPECT_FALSE(r.Next().has_value());
}

TEST(Arcos, ReaderResynchronisesOnGarbageBadChecksumsAndSplits) {
  PacketReader r;
  Bytes bad = EncodeCommand(arcos::kVel, 100);
  bad.back() ^= 0xff;                                   // a bad checksum
  Bytes stream{0x00, 0xFA, 0x13, 0xFB};                 // garbage
  stream.insert(stream.end(), bad.begin(), bad.end());  // dropped
  stream.insert(stream.end(), {0xFA, 0xFB, 0x01});      // a false header (N < 3)
  const Bytes good = EncodeCommand(arcos::kEnable, 1);
  stream.insert(stream.end(), good.begin(), good.end());
  // Fed one byte at a time: a packet split anywhere still comes out whole.
  std::vector<Bytes> out;
  for (std::uint8_t b : stream) {
    r.Feed(std::span<const std::uint8_t>(&b, 1));
    while (auto body = r.Next()) out.push_back(*body);
  }
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(DecodeCommand(out[0]).id, arcos::kEnable);
  EXPECT_EQ(r.bad_checksums(), 1u);
  EXPECT_EQ(r.bad_lengths(), 1u);
  EXPECT_GT(r.skipped_bytes(), 3u);
  // A truncated packet waits for the rest.
  const Bytes vel = EncodeCommand(arcos::kVel, 5);
  r.Feed(std::span<const std::uint8_t>(vel.data(), 5));
  EXPECT_FALSE(r.Next().has_value());
  r.Feed(std::span<const std::uint8_t>(vel.data() + 5, vel.size() - 5));
  EXPECT_EQ(DecodeCommand(*r.Next()).value, 5);
}

TEST(Arcos, SipRoundTripAndTruncation) {
  Sip s;
  s.moving = true;
  s.x = 0x7ff0;
  s.y = 12;
  s.th = -1024;
  s.left_vel = -150;
  s.right_vel = 160;
  s.flags = 0x1f;
  s.sonar = {{0, 5000}, {3, 1234}, {7, 222}};
  s.rot_vel = -35;
  const Bytes body = EncodeSipBody(s);
  const Sip d = DecodeSip(body);
  EXPECT_TRUE(d.moving);
  EXPECT_EQ(d.x, 0x7ff0);
  EXPECT_EQ(d.th, -1024);
  EXPECT_EQ(d.left_vel, -150);
  EXPECT_EQ(d.right_vel, 160);
  EXPECT_EQ(d.sonar, s.sonar);
  ASSERT_TRUE(d.rot_vel.has_value());
  EXPECT_EQ(*d.rot_vel, -35);
  // Every truncation is an error naming the field.
  for (std::size_t n = 1; n < 1 + 2 * 5 + 1 + 2 * 3 + 1 + 1; ++n) {
    SCOPED_TRACE(n);
    EXPECT_THROW_WITH(DecodeSip(std::span<const std::uint8_t>(body.data(), n)), ArcosError,
                      "truncated at");
  }
  try {
    DecodeSip(std::span<const std::uint8_t>(body.data(), 3));
    FAIL();
  } catch (const ArcosError& e) {
    EXPECT_NE(std::string(e.what()).find("YPOS"), std::string::npos) << e.what();
  }
  EXPECT_EQ(EncodeSync2Body("MobileSim", "Pioneer", "p3at").size(), 1u + 10 + 8 + 5);
  EXPECT_THROW_WITH(DecodeCommand(Bytes{arcos::kVel, 0x3B, 0x01}), ArcosError,
                    "command 11: integer argument truncated");
  EXPECT_THROW_WITH(DecodeCommand(Bytes{arcos::kSimMessage, 0x2B, 0x05, 'a'}), ArcosError,
                    "string argument truncated");
  EXPECT_THROW_WITH(EncodeCommand(arcos::kVel, 70000), ArcosError,
                    "integer argument 70000 beyond +-65535");
}

}  // namespace
}  // namespace sv
