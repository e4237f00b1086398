#include "sonarvision/drivers/byte_stream.h"

#include <gtest/gtest.h>

#include <thread>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

using namespace std::chrono_literals;

std::vector<std::uint8_t> ReadAll(ByteStream& s, std::size_t n) {
  std::vector<std::uint8_t> got;
  for (int i = 0; i < 100 && got.size() < n; ++i) {
    const auto part = s.Read(n - got.size(), 50ms);
    got.insert(got.end(), part.begin(), part.end());
  }
  return got;
}

void Exchange(ByteStream& a, ByteStream& b) {
  const std::vector<std::uint8_t> msg{0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00, 0x42};
  a.Write(msg);
  EXPECT_EQ(ReadAll(b, msg.size()), msg);
  b.Write({1, 2, 3});
  EXPECT_EQ(ReadAll(a, 3), (std::vector<std::uint8_t>{1, 2, 3}));
  EXPECT_TRUE(b.Read(16, 10ms).empty());  // nothing more: a timeout, not an error
}

TEST(ByteStream, MemoryPair) {
  auto [a, b] = MemoryStreamPair();
  Exchange(*a, *b);
  a->Close();
  EXPECT_THROW_WITH(b->Read(1, 10ms), IoError, "memory:b: closed by the peer");
  EXPECT_THROW_WITH(b->Write({1}), IoError, "memory:b: closed");
}

TEST(ByteStream, PseudoTerminalPair) {
  auto [master, slave_path] = OpenPtyMaster();
  auto slave = OpenSerial(slave_path, 9600);
  Exchange(*master, *slave);
  EXPECT_NE(slave->Describe().find("/dev/pts"), std::string::npos);
}

TEST(ByteStream, TcpLoopback) {
  TcpListener listener("127.0.0.1", 0);
  ASSERT_GT(listener.port(), 0);
  std::unique_ptr<ByteStream> server;
  std::thread t([&] { server = listener.Accept(2000ms); });
  auto client = ConnectTcp("127.0.0.1", listener.port(), 2000ms);
  t.join();
  ASSERT_NE(server, nullptr);
  Exchange(*client, *server);
  client->Close();
  EXPECT_THROW_WITH(ReadAll(*server, 1), IoError, "closed by the peer");
}

TEST(ByteStream, BadLinksAreClearErrors) {
  EXPECT_THROW_WITH(OpenLink("udp:1.2.3.4:5"), InputError, "--connect: expected tcp:HOST:PORT");
  EXPECT_THROW_WITH(OpenLink("udp:1.2.3.4:5"), InputError, "'udp:1.2.3.4:5'");
  EXPECT_THROW_WITH(OpenLink("tcp:localhost"), InputError,
                    "--connect: expected tcp:HOST:PORT, got 'tcp:localhost'");
  EXPECT_THROW_WITH(OpenLink("tcp:127.0.0.1:70000"), InputError,
                    "--connect: bad port in 'tcp:127.0.0.1:70000'");
  EXPECT_THROW_WITH(OpenLink("serial:/dev/no-such-port"), IoError, "/dev/no-such-port");
  EXPECT_THROW_WITH(OpenLink("serial:/dev/null@fast"), InputError,
                    "--connect: bad baud rate in 'serial:/dev/null@fast'");
  EXPECT_THROW_WITH(OpenLink("serial:/dev/null@1234"), InputError,
                    "/dev/null: unsupported baud rate 1234");
  EXPECT_THROW_WITH(TcpListener("not-an-ip", 0), InputError, "not an IPv4 address: 'not-an-ip'");
}

}  // namespace
}  // namespace sv
