// The live view's server against Beast clients on loopback, hostile ones included.
#include "sonarvision/live/live_server.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;

std::vector<ChannelSpec> Table() {
  return {{"/a", "sv.A", "jsonschema", "{}", "json", {}},
          {"/b", "sv.B", "jsonschema", "{}", "json", {}}};
}

FoxgloveServerOptions Any() {
  FoxgloveServerOptions o;
  o.port = 0;
  return o;
}

void ReceiveTimeout(int fd, int ms) {
  timeval tv{ms / 1000, (ms % 1000) * 1000};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
}

/// A synchronous client; each read gives up after 5 s.
struct Client {
  asio::io_context ioc;
  websocket::stream<tcp::socket> ws{ioc};
  explicit Client(int port, const std::string& proto = "foxglove.websocket.v1") {
    ws.next_layer().connect(
        {asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)});
    ReceiveTimeout(ws.next_layer().native_handle(), 5000);
    ws.set_option(websocket::stream_base::decorator([proto](websocket::request_type& req) {
      req.set(beast::http::field::sec_websocket_protocol, proto);
    }));
    ws.handshake("127.0.0.1", "/");
  }
  /// The next message: text, or binary.
  std::pair<bool, std::string> Read() {
    beast::flat_buffer b;
    ws.read(b);
    return {ws.got_text(), beast::buffers_to_string(b.data())};
  }
  /// The next text message whose op is `op` (others skipped).
  json Op(const std::string& op) {
    for (int i = 0; i < 10000; ++i) {
      auto [text, m] = Read();
      if (!text) continue;
      json j = json::parse(m);
      if (j["op"] == op) return j;
    }
    return {};
  }
  /// The next messageData: subscription id, log time, payload.
  std::tuple<std::uint32_t, std::uint64_t, std::string> Data() {
    for (int i = 0; i < 10000; ++i) {
      auto [text, m] = Read();
      if (text || m.empty() || m[0] != 1) continue;
      std::uint32_t id = 0;
      std::uint64_t t = 0;
      for (int k = 0; k < 4; ++k) id |= std::uint32_t(std::uint8_t(m[1 + k])) << (8 * k);
      for (int k = 0; k < 8; ++k) t |= std::uint64_t(std::uint8_t(m[5 + k])) << (8 * k);
      return {id, t, m.substr(13)};
    }
    return {};
  }
  void Send(const std::string& text) {
    ws.text(true);
    ws.write(asio::buffer(text));
  }
  void Subscribe(int id, int channel) {
    Send(json{{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channel}}}}}
             .dump());
  }
};

/// Waits (up to 5 s) for `pred`.
template <class F>
bool Eventually(F pred) {
  for (int i = 0; i < 500; ++i) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred();
}

TEST(LiveServer, AdvertisesOnTheFirstMessageAndStreamsToSubscribers) {
  FoxgloveServer server(Table(), Any());
  Client c(server.port());
  const json info = c.Op("serverInfo");
  EXPECT_EQ(info["capabilities"], json::array({"time"}));
  EXPECT_TRUE(c.Op("advertise")["channels"].empty());  // nothing sent yet
  server.Put(1, 1500000000, R"({"b":1})");
  server.Flush();
  const json ad = c.Op("advertise");
  ASSERT_EQ(ad["channels"].size(), 1u);
  EXPECT_EQ(ad["channels"][0]["id"], 1);
  EXPECT_EQ(ad["channels"][0]["topic"], "/b");
  c.Subscribe(9, 1);  // the latest message at once, with its log time
  auto [id, t, payload] = c.Data();
  EXPECT_EQ(id, 9u);
  EXPECT_EQ(t, 1500000000u);
  EXPECT_EQ(payload, R"({"b":1})");
  server.Put(1, 1600000000, R"({"b":2})");
  server.Flush();
  std::tie(id, t, payload) = c.Data();
  EXPECT_EQ(t, 1600000000u);
  EXPECT_EQ(payload, R"({"b":2})");
  // A second client sees the channel advertised at once.
  Client d(server.port(), "foxglove.sdk.v1");
  d.Op("serverInfo");
  EXPECT_EQ(d.Op("advertise")["channels"].size(), 1u);
  EXPECT_TRUE(Eventually([&] { return server.stats().clients == 2; }));
}

// How many of this process's threads run at nice value `nice` (field 19 of
// /proc/self/task/TID/stat, counted after the command name's closing parenthesis).
int ThreadsAtNice(int nice) {
  int n = 0;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream in(task.path() / "stat");
    const std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(stat.substr(close + 1));
    std::string f;
    for (int k = 3; k <= 19 && fields >> f; ++k) {
    }
    if (f == std::to_string(nice)) ++n;
  }
  return n;
}

TEST(LiveServer, ItsThreadYieldsToTheThreadThatStartedIt) {
  const int own = ::getpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()));
  const int lower = std::min(19, own + 10);
  const int before = ThreadsAtNice(lower);
  FoxgloveServer server(Table(), Any());
  EXPECT_TRUE(Eventually([&] { return ThreadsAtNice(lower) == before + 1; }));
  EXPECT_EQ(::getpriority(PRIO_PROCESS, static_cast<id_t>(::gettid())), own);
}

TEST(LiveServer, ManyMessagesArriveWholeAndInOrder) {
  FoxgloveServer server(Table(), Any());
  Client c(server.port());
  c.Op("advertise");
  server.Put(0, 0, "\"a0\"");
  server.Put(1, 0, "\"b0\"");
  server.Flush();
  c.Op("advertise");
  c.Subscribe(10, 0);
  c.Subscribe(11, 1);
  for (int k = 0; k < 2; ++k) c.Data();  // the latest of each
  // Batches of various sizes, written by the server in one go each.
  constexpr int kMessages = 1000;
  for (int i = 1; i <= kMessages; ++i) {
    server.Put(static_cast<std::size_t>(i % 2), std::uint64_t(i), "\"" + std::to_string(i) + "\"");
    if (i % 37 == 0) server.Flush();
  }
  server.Flush();
  for (int i = 1; i <= kMessages; ++i) {
    const auto [id, t, payload] = c.Data();
    ASSERT_EQ(t, std::uint64_t(i));
    EXPECT_EQ(id, i % 2 ? 11u : 10u);
    EXPECT_EQ(payload, "\"" + std::to_string(i) + "\"");
  }
  EXPECT_EQ(server.stats().dropped, 0u);
}

TEST(LiveServer, PingsArePongedAndACloseIsAnswered) {
  FoxgloveServer server(Table(), Any());
  Client c(server.port());
  c.Op("advertise");
  server.Put(0, 1, "{}");
  server.Flush();
  c.Op("advertise");
  c.Subscribe(1, 0);
  c.Data();
  bool pong = false;
  c.ws.control_callback([&](websocket::frame_type kind, beast::string_view payload) {
    if (kind == websocket::frame_type::pong && payload == "p") pong = true;
  });
  c.ws.ping("p");
  for (std::uint64_t i = 2; i < 200 && !pong; ++i) {  // the pong comes among the data
    server.Put(0, i, "{}");
    server.Flush();
    c.Data();
  }
  EXPECT_TRUE(pong);
  c.ws.close(websocket::close_code::normal);  // throws unless the server answers and closes
  EXPECT_TRUE(Eventually([&] { return server.stats().clients == 0; }));
}

TEST(LiveServer, SendsTimeMessagesInTheRunsTime) {
  FoxgloveServerOptions o = Any();
  o.time_period_s = 0.5;
  FoxgloveServer server(Table(), o);
  Client c(server.port());
  c.Op("advertise");
  for (int i = 0; i <= 10; ++i) server.Put(0, std::uint64_t(i) * 100000000, "{}");
  server.Flush();
  std::vector<std::uint64_t> times;
  while (times.size() < 3) {
    auto [text, m] = c.Read();
    if (!text && m.size() == 9 && m[0] == 2) {
      std::uint64_t t = 0;
      for (int k = 0; k < 8; ++k) t |= std::uint64_t(std::uint8_t(m[1 + k])) << (8 * k);
      times.push_back(t);
    }
  }
  EXPECT_EQ(times, (std::vector<std::uint64_t>{0, 500000000, 1000000000}));
}

TEST(LiveServer, ProtocolErrorsGetAStatusAndTheConnectionServesOn) {
  FoxgloveServer server(Table(), Any());
  server.Put(0, 1, "{}");
  server.Flush();
  Client c(server.port());
  c.Op("serverInfo");
  for (const char* bad :
       {"garbage", R"({"op":"fly"})", R"({"op":"subscribe","subscriptions":7})"}) {
    c.Send(bad);
    const json st = c.Op("status");
    EXPECT_EQ(st["level"], 2) << bad;
  }
  c.Subscribe(1, 1);  // advertised in the table, but it has had no message
  EXPECT_EQ(c.Op("status")["message"], "subscribe: channel 1 is not advertised");
  c.Subscribe(2, 77);
  EXPECT_EQ(c.Op("status")["message"], "subscribe: channel 77 is not advertised");
  c.ws.binary(true);
  c.ws.write(asio::buffer(std::string("\x07zz")));
  EXPECT_EQ(c.Op("status")["message"], "binary opcode 7 is not clientMessageData (1)");
  c.Send(
      R"({"op":"advertise","channels":[{"id":1,"topic":"/cmd_vel","encoding":"json","schemaName":"geometry_msgs/Twist"}]})");
  EXPECT_NE(c.Op("status")["message"].get<std::string>().find("teleop is off"), std::string::npos);
  c.Subscribe(3, 0);
  EXPECT_EQ(std::get<0>(c.Data()), 3u);
  c.Subscribe(3, 0);
  EXPECT_EQ(c.Op("status")["message"], "subscribe: subscription id 3 is in use");
  EXPECT_GE(server.stats().protocol_errors, 7u);
}

TEST(LiveServer, AnOversizedFrameIsClosedAndOthersServeOn) {
  FoxgloveServerOptions o = Any();
  o.max_message_bytes = 1024;
  FoxgloveServer server(Table(), o);
  Client big(server.port()), good(server.port());
  big.Op("advertise");
  good.Op("advertise");
  big.Send(std::string(4096, ' '));
  beast::error_code ec;
  beast::flat_buffer b;
  for (int i = 0; i < 10 && !ec; ++i) big.ws.read(b, ec);
  // A close frame with 1009 (too big), or, when the unread rest of the frame made the server's
  // kernel reset the connection first, a reset: the connection ends either way.
  EXPECT_TRUE(ec) << "the connection stayed open";
  if (ec == websocket::error::closed) {
    EXPECT_EQ(big.ws.reason().code, websocket::close_code::too_big);
  }
  EXPECT_TRUE(Eventually([&] { return server.stats().protocol_errors == 1; }));
  EXPECT_TRUE(Eventually([&] { return server.stats().clients == 1; }));
  server.Put(0, 5, "{}");
  server.Flush();
  good.Op("advertise");
  good.Subscribe(1, 0);
  EXPECT_EQ(std::get<1>(good.Data()), 5u);
}

TEST(LiveServer, BadHandshakesAreRefused) {
  FoxgloveServer server(Table(), Any());
  auto raw = [&](const std::string& bytes) {
    asio::io_context ioc;
    tcp::socket s(ioc);
    s.connect({asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(server.port())});
    ReceiveTimeout(s.native_handle(), 5000);
    asio::write(s, asio::buffer(bytes));
    std::string got;
    beast::error_code ec;
    char buf[512];
    for (;;) {
      const std::size_t n = s.read_some(asio::buffer(buf), ec);
      if (ec) break;
      got.append(buf, n);
    }
    return got;  // read to the server's close
  };
  EXPECT_EQ(raw("\x16\x03\x01 not http at all\r\n\r\n"), "");
  EXPECT_NE(raw("GET / HTTP/1.1\r\nHost: x\r\n\r\n").find("400 Bad Request"), std::string::npos);
  EXPECT_NE(raw("GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
                "Sec-WebSocket-Protocol: chat\r\n\r\n")
                .find("no supported subprotocol"),
            std::string::npos);
  EXPECT_EQ(raw("GET / HTTP/1.1\r\nX: " + std::string(20000, 'a') + "\r\n\r\n").find("101"),
            std::string::npos);
  Client c(server.port());
  EXPECT_EQ(c.Op("serverInfo")["op"], "serverInfo");
  EXPECT_GE(server.stats().refused, 4u);
}

TEST(LiveServer, AHundredConnectionsAtOnceGetTheLimitAndThe503) {
  FoxgloveServerOptions o = Any();
  o.max_clients = 8;
  FoxgloveServer server(Table(), o);
  asio::io_context ioc;
  std::vector<std::unique_ptr<tcp::socket>> socks;
  for (int i = 0; i < 100; ++i) {
    socks.push_back(std::make_unique<tcp::socket>(ioc));
    socks.back()->connect(
        {asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(server.port())});
    ReceiveTimeout(socks.back()->native_handle(), 5000);
  }
  int busy = 0;
  for (int i = 8; i < 100; ++i) {
    char buf[64];
    beast::error_code ec;
    const std::size_t n = socks[static_cast<std::size_t>(i)]->read_some(asio::buffer(buf), ec);
    if (!ec && std::string(buf, n).find("503") != std::string::npos) ++busy;
  }
  EXPECT_EQ(busy, 92);
  EXPECT_LE(server.stats().clients, 8u);
  socks.clear();  // the 8 that were waiting for a handshake go away
  EXPECT_TRUE(Eventually([&] {
    try {
      Client c(server.port());
      return c.Op("serverInfo")["op"] == "serverInfo";
    } catch (const std::exception&) {
      return false;
    }
  }));
}

TEST(LiveServer, AClientThatNeverReadsLosesItsOwnMessagesAndIsClosed) {
  FoxgloveServerOptions o = Any();
  o.queue_messages = 64;
  o.stall_timeout_s = 0.5;
  FoxgloveServer server(Table(), o);
  server.Put(0, 0, "{}");
  server.Flush();
  Client stuck(server.port()), good(server.port());
  ReceiveTimeout(stuck.ws.next_layer().native_handle(), 200);
  ::setsockopt(stuck.ws.next_layer().native_handle(), SOL_SOCKET, SO_RCVBUF,
               std::array<int, 1>{4096}.data(), sizeof(int));
  stuck.Subscribe(1, 0);
  good.Subscribe(1, 0);
  good.Op("advertise");
  std::atomic<bool> done{false};
  std::uint64_t last = 0;
  std::thread reader([&] {
    while (!done) {
      const auto [id, t, p] = good.Data();
      last = std::max(last, t);
    }
  });
  const std::string payload(16 << 10, 'x');
  for (std::uint64_t i = 1; i <= 4000; ++i) {
    server.Put(0, i, "\"" + payload + "\"");
    server.Flush();
    if (i % 100 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_TRUE(Eventually([&] { return server.stats().closed_stalled == 1; }));
  server.Put(0, 5000, "{}");
  server.Flush();
  EXPECT_TRUE(Eventually([&] { return last == 5000; }));
  done = true;
  server.Put(0, 5001, "{}");
  server.Flush();
  reader.join();
  EXPECT_GT(server.stats().dropped, 0u);
  EXPECT_EQ(server.stats().clients, 1u);
}

TEST(LiveServer, TeleopTwistsReachTheCallback) {
  FoxgloveServerOptions o = Any();
  std::atomic<int> got{0};
  std::atomic<double> forward{0};
  o.teleop = [&](const DriveCommand& c) {
    forward = c.forward_mps;
    ++got;
  };
  FoxgloveServer server(Table(), o);
  Client c(server.port());
  EXPECT_EQ(c.Op("serverInfo")["capabilities"], json::array({"time", "clientPublish"}));
  c.Send(
      R"({"op":"advertise","channels":[{"id":4,"topic":"/cmd_vel","encoding":"json","schemaName":"geometry_msgs/Twist"},{"id":5,"topic":"/x","encoding":"json","schemaName":"sv.X"}]})");
  EXPECT_NE(c.Op("status")["message"].get<std::string>().find("channel 5"), std::string::npos);
  c.ws.binary(true);
  c.ws.write(asio::buffer(std::string("\x01\x04\0\0\0", 5) + R"({"linear":{"x":0.3}})"));
  EXPECT_TRUE(Eventually([&] { return got == 1; }));
  EXPECT_DOUBLE_EQ(forward, 0.3);
  c.ws.write(asio::buffer(std::string("\x01\x05\0\0\0{}", 7)));
  EXPECT_NE(c.Op("status")["message"].get<std::string>().find("channel 5 is not advertised"),
            std::string::npos);
}

TEST(LiveServer, BadAddressesAreOneLineErrors) {
  std::string host;
  int port = 0;
  ParseListenAddress("8765", "--foxglove", &host, &port);
  EXPECT_EQ(host, "127.0.0.1");
  EXPECT_EQ(port, 8765);
  ParseListenAddress("0.0.0.0:9000", "--foxglove", &host, &port);
  EXPECT_EQ(host, "0.0.0.0");
  ParseListenAddress("[::1]:9001", "--foxglove", &host, &port);
  EXPECT_EQ(host, "::1");
  EXPECT_EQ(port, 9001);
  EXPECT_THROW_WITH(ParseListenAddress("99999", "--foxglove", &host, &port), InputError,
                    "--foxglove: port 99999 is over 65535");
  EXPECT_THROW_WITH(ParseListenAddress("host:x1", "--foxglove", &host, &port), InputError,
                    "--foxglove: 'x1' is not a port");
  FoxgloveServerOptions o = Any();
  o.host = "not-an-address";
  EXPECT_THROW_WITH(FoxgloveServer(Table(), o), InputError,
                    "--foxglove: 'not-an-address' is not an IP address");
  FoxgloveServer first(Table(), Any());
  o.host = "127.0.0.1";
  o.port = first.port();
  EXPECT_THROW_WITH(FoxgloveServer(Table(), o), InputError,
                    "--foxglove: cannot listen at 127.0.0.1:" + std::to_string(first.port()));
}

}  // namespace
}  // namespace sv
