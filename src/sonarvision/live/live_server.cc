// The live view's server on Boost.Beast: the one translation unit of the project that includes
// Beast (its compile time is kept to this file).
#include "sonarvision/live/live_server.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cerrno>
#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <sys/resource.h>
#include <unistd.h>

#include "sonarvision/core/error.h"
#include "sonarvision/live/foxglove_protocol.h"

namespace sv {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using SteadyClock = std::chrono::steady_clock;
using Bytes = std::shared_ptr<const std::string>;

// The server's thread yields to the control loop when both want a CPU: it runs this many nice
// steps above the thread that started it (Linux keeps the nice value per thread). It still
// takes every idle cycle, so a viewer loses nothing while a CPU is free.
constexpr int kNiceAboveCaller = 10;

int ThreadNice() {
  errno = 0;
  const int n = ::getpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()));
  return errno == 0 ? n : 0;
}

void SetThreadNice(int nice) {
  ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), std::min(19, nice));
}

/// One frame to write: a text or binary message, or a messageData header and its payload.
struct Frame {
  bool text = false;
  bool has_header = false;
  std::array<char, 13> header{};
  Bytes payload;
  std::size_t size() const { return payload->size() + (has_header ? header.size() : 0); }
};

std::string_view ToStd(beast::string_view s) { return {s.data(), s.size()}; }

Bytes Share(std::string s) { return std::make_shared<const std::string>(std::move(s)); }

constexpr std::size_t kInboxMax = 8192;   // messages waiting for the server thread
constexpr std::size_t kInboxWake = 512;   // messages that wake it before a Flush()
constexpr std::size_t kControlMax = 256;  // control frames queued for one client
constexpr std::size_t kMaxClientChannels = 64;
constexpr std::size_t kRequestHeaderMax = 8 << 10;
// One socket write of a client carries up to this many frames and bytes (the rest stays in the
// client's queue, where the oldest can still be dropped).
constexpr std::size_t kBatchFrames = 256;
constexpr std::size_t kBatchBytes = 256 << 10;

// The Sec-WebSocket-Protocol value the server answers with, or "" when the client offers none
// it speaks.
std::string ChooseSubprotocol(std::string_view offered) {
  std::set<std::string_view> tokens;
  while (!offered.empty()) {
    const std::size_t comma = offered.find(',');
    std::string_view t = offered.substr(0, comma);
    while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
    while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
    tokens.insert(t);
    if (comma == std::string_view::npos) break;
    offered.remove_prefix(comma + 1);
  }
  for (std::string_view p : foxglove::kSubprotocols)
    if (tokens.count(p)) return std::string(p);
  return "";
}

/// Work to run once the bytes kept before it have gone to the socket.
class Task {
 public:
  virtual ~Task() = default;
  virtual void Run(beast::error_code ec) = 0;
};
template <class F>
class TaskOf final : public Task {
 public:
  explicit TaskOf(F f) : f_(std::move(f)) {}
  void Run(beast::error_code ec) override { f_(ec); }

 private:
  F f_;
};
template <class F>
std::unique_ptr<Task> MakeTask(F f) {
  return std::make_unique<TaskOf<F>>(std::move(f));
}

/// The layer under a session's WebSocket stream that gathers its frames into one system call.
/// A synchronous write (the session framing its queued messages) is kept and returns at once; an
/// asynchronous one (the stream's own pongs and close) completes when its bytes are on the
/// socket. After() writes all that is kept in one socket write. One socket write is in flight
/// at a time, so the bytes keep their order and a slow client holds its writers up as before.
/// Reads pass through; nothing here blocks.
class GatherStream {
 public:
  using executor_type = beast::tcp_stream::executor_type;
  using next_layer_type = beast::tcp_stream;

  explicit GatherStream(tcp::socket socket) : next_(std::move(socket)) {}

  executor_type get_executor() noexcept { return next_.get_executor(); }
  next_layer_type& next_layer() noexcept { return next_; }

  template <class Buffers, class Handler>
  auto async_read_some(const Buffers& buffers, Handler&& handler) {
    return next_.async_read_some(buffers, std::forward<Handler>(handler));
  }
  template <class Buffers>
  std::size_t read_some(const Buffers& buffers, beast::error_code& ec) {
    return next_.socket().read_some(buffers, ec);
  }
  template <class Buffers>
  std::size_t read_some(const Buffers& buffers) {
    return next_.socket().read_some(buffers);
  }

  template <class Buffers>
  std::size_t write_some(const Buffers& buffers, beast::error_code& ec) {
    ec = {};
    return Keep(buffers);
  }
  template <class Buffers>
  std::size_t write_some(const Buffers& buffers) {
    return Keep(buffers);
  }
  template <class Buffers, class Handler>
  auto async_write_some(const Buffers& buffers, Handler&& handler) {
    return asio::async_initiate<Handler, void(beast::error_code, std::size_t)>(
        [this](auto h, const Buffers& b) {
          const std::size_t n = Keep(b);
          After([h = std::move(h), n](beast::error_code ec) mutable { h(ec, ec ? 0 : n); });
        },
        handler, buffers);
  }

  /// Runs `f(ec)` when the bytes kept so far are on the socket (soon if none are).
  template <class F>
  void After(F f) {
    waiting_.push_back(MakeTask(std::move(f)));
    Send();
  }

 private:
  template <class Buffers>
  std::size_t Keep(const Buffers& b) {
    const std::size_t n = asio::buffer_size(b);
    const std::size_t at = kept_.size();
    kept_.resize(at + n);
    asio::buffer_copy(asio::buffer(kept_.data() + at, n), b);
    return n;
  }

  // The tasks go with the write that carries their bytes: they hold the session (and so this
  // stream) while it is in flight.
  void Send() {
    if (busy_ || waiting_.empty()) return;
    std::vector<std::unique_ptr<Task>> tasks;
    tasks.swap(waiting_);
    if (kept_.empty()) {
      Run(std::move(tasks), {});
      return;
    }
    busy_ = true;
    sending_.swap(kept_);
    kept_.clear();
    asio::async_write(next_.socket(), asio::buffer(sending_),
                      [this, tasks = std::move(tasks)](beast::error_code ec, std::size_t) mutable {
                        busy_ = false;
                        sending_.clear();
                        Run(std::move(tasks), ec);
                        Send();
                      });
  }

  // Each task as a handler of its own (never inside the call that queued it).
  void Run(std::vector<std::unique_ptr<Task>> tasks, beast::error_code ec) {
    for (auto& t : tasks)
      asio::post(get_executor(), [t = std::move(t), ec]() mutable { t->Run(ec); });
  }

  beast::tcp_stream next_;
  std::string kept_, sending_;
  std::vector<std::unique_ptr<Task>> waiting_;
  bool busy_ = false;
};

// The WebSocket stream's teardown of its next layer (found by argument-dependent lookup), after
// what is kept (the close frame) is sent.
[[maybe_unused]] void teardown(beast::role_type role, GatherStream& s, beast::error_code& ec) {
  using beast::websocket::teardown;
  teardown(role, s.next_layer(), ec);
}
template <class Handler>
void async_teardown(beast::role_type role, GatherStream& s, Handler&& handler) {
  s.After([role, &s, h = std::forward<Handler>(handler)](beast::error_code) mutable {
    using beast::websocket::async_teardown;
    async_teardown(role, s.next_layer(), std::move(h));
  });
}

}  // namespace

class FoxgloveServer::Impl {
 public:
  class Session;

  Impl(std::vector<ChannelSpec> channels, FoxgloveServerOptions options)
      : channels_(std::move(channels)),
        options_(std::move(options)),
        acceptor_(ioc_),
        timer_(ioc_),
        advertised_(channels_.size(), false),
        latest_(channels_.size()) {
    Listen();
    session_id_ = std::to_string(
        std::chrono::duration_cast<std::chrono::milliseconds>(SteadyClock::now().time_since_epoch())
            .count());
  }

  void Start() {
    Accept();
    Tick();
    thread_ = std::thread([this, nice = ThreadNice() + kNiceAboveCaller] {
      SetThreadNice(nice);
      ioc_.run();
    });
  }

  void Stop() {
    asio::post(ioc_, [this] { Shutdown(); });
    if (thread_.joinable()) thread_.join();
  }

  int port() const { return port_; }
  const std::string& host() const { return options_.host; }

  void Put(std::size_t channel, std::uint64_t t_ns, std::string_view data) {
    if (channel >= channels_.size()) return;
    ++stats_.messages_in;
    Inbound in{channel, t_ns, Share(std::string(data))};
    bool post = false;
    {
      std::lock_guard<std::mutex> lock(inbox_mu_);
      if (inbox_.size() >= kInboxMax) {
        inbox_.pop_front();
        ++stats_.inbox_dropped;
      }
      inbox_.push_back(std::move(in));
      // A long batch is handed over in parts, before the inbox is full.
      post = inbox_.size() >= kInboxWake && !drain_posted_;
      if (post) drain_posted_ = true;
    }
    if (post) asio::post(ioc_, [this] { Drain(); });
  }

  void Flush() {
    {
      std::lock_guard<std::mutex> lock(inbox_mu_);
      if (inbox_.empty() || drain_posted_) return;
      drain_posted_ = true;
    }
    asio::post(ioc_, [this] { Drain(); });
  }

  FoxgloveServerStats stats() const {
    FoxgloveServerStats s;
    s.connections = stats_.connections;
    s.refused = stats_.refused;
    s.clients = stats_.clients;
    s.messages_in = stats_.messages_in;
    s.sent = stats_.sent;
    s.dropped = stats_.dropped;
    s.inbox_dropped = stats_.inbox_dropped;
    s.protocol_errors = stats_.protocol_errors;
    s.closed_stalled = stats_.closed_stalled;
    s.teleop_messages = stats_.teleop_messages;
    return s;
  }

  // ---- on the server thread ----
  const FoxgloveServerOptions& options() const { return options_; }
  const std::vector<ChannelSpec>& channels() const { return channels_; }
  bool advertised(std::uint32_t channel) const {
    return channel < advertised_.size() && advertised_[channel];
  }
  struct Latest {
    std::uint64_t t_ns = 0;
    Bytes data;
  };
  const Latest& latest(std::uint32_t channel) const { return latest_[channel]; }
  std::string AdvertiseAll() const {
    std::vector<std::pair<std::uint32_t, const ChannelSpec*>> list;
    for (std::size_t i = 0; i < channels_.size(); ++i)
      if (advertised_[i]) list.emplace_back(static_cast<std::uint32_t>(i), &channels_[i]);
    return foxglove::AdvertiseMessage(list);
  }
  std::string ServerInfo() const {
    return foxglove::ServerInfoMessage(
        {options_.name, session_id_, static_cast<bool>(options_.teleop)});
  }
  void Opened(const std::shared_ptr<Session>& s) {
    sessions_.insert(s);
    ++stats_.connections;
    stats_.clients = sessions_.size();
  }
  void Closed(const std::shared_ptr<Session>& s) {
    if (sessions_.erase(s)) stats_.clients = sessions_.size();
    --pending_;
  }
  void Refused() { ++stats_.refused; }

  struct Counters {
    std::atomic<std::uint64_t> connections{0}, refused{0}, clients{0}, messages_in{0}, sent{0},
        dropped{0}, inbox_dropped{0}, protocol_errors{0}, closed_stalled{0}, teleop_messages{0};
  };
  Counters& counters() { return stats_; }

 private:
  struct Inbound {
    std::size_t channel;
    std::uint64_t t_ns;
    Bytes data;
  };

  void Listen();
  void Accept();
  void Refuse(tcp::socket socket);
  void Tick();
  void Drain();
  void Shutdown();

  std::vector<ChannelSpec> channels_;
  FoxgloveServerOptions options_;
  asio::io_context ioc_{1};
  tcp::acceptor acceptor_;
  asio::steady_timer timer_;
  std::thread thread_;
  int port_ = 0;
  std::string session_id_;
  Counters stats_;
  std::mutex inbox_mu_;
  std::deque<Inbound> inbox_;  // guarded by inbox_mu_
  bool drain_posted_ = false;  // guarded by inbox_mu_
  // The server thread's own.
  std::vector<bool> advertised_;
  std::vector<Latest> latest_;
  std::set<std::shared_ptr<Session>> sessions_;
  std::size_t pending_ = 0;  // sessions started (handshaking or open)
  std::uint64_t last_time_ns_ = 0;
  bool time_sent_ = false;
  bool stopping_ = false;
};

/// One client: its handshake, its subscriptions, its queues and its socket.
class FoxgloveServer::Impl::Session : public std::enable_shared_from_this<Session> {
 public:
  Session(Impl* server, tcp::socket socket) : server_(server), ws_(std::move(socket)) {}

  void Start() {
    parser_.emplace();
    parser_->header_limit(kRequestHeaderMax);
    parser_->body_limit(0);
    beast::get_lowest_layer(ws_).expires_after(
        std::chrono::milliseconds(static_cast<long>(server_->options().handshake_timeout_s * 1e3)));
    http::async_read(
        beast::get_lowest_layer(ws_), hbuf_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->OnRequest(ec); });
  }

  /// A message of a channel: queued if the client subscribes to it.
  void Data(std::size_t channel, std::uint64_t t_ns, const Bytes& data) {
    const auto it = sub_of_channel_.find(static_cast<std::uint32_t>(channel));
    if (!open_ || it == sub_of_channel_.end()) return;
    QueueData(it->second, t_ns, data);
  }
  void Binary(const Bytes& data) {
    if (!open_) return;
    Frame f;
    f.payload = data;
    PushData(std::move(f));
  }
  /// Writes what Data() and Binary() queued (one socket write for all of it).
  void Send() { Write(); }
  void Text(std::string text) {
    if (!open_) return;
    if (control_.size() >= kControlMax) {  // a client that sends and never reads
      Kill();
      return;
    }
    Frame f;
    f.text = true;
    f.payload = Share(std::move(text));
    control_.push_back(std::move(f));
    Write();
  }
  /// The periodic check: a stalled writer is closed, drops are told.
  void Check(SteadyClock::time_point now) {
    if (!open_) return;
    if (writing_ &&
        now - write_started_ > std::chrono::duration<double>(server_->options().stall_timeout_s)) {
      ++server_->counters().closed_stalled;
      Kill();
      return;
    }
    if (dropped_ > told_dropped_ && now - told_at_ > std::chrono::seconds(1)) {
      Text(foxglove::StatusMessage(
          foxglove::StatusLevel::kWarning,
          std::to_string(dropped_ - told_dropped_) +
              " messages dropped: this connection reads slower than the run sends"));
      told_dropped_ = dropped_;
      told_at_ = now;
    }
  }
  /// Closes the socket at once (pending operations end with operation_aborted).
  void Kill() {
    if (dead_) return;
    dead_ = true;
    open_ = false;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).socket().close(ec);
    server_->Closed(shared_from_this());
  }

 private:
  void Respond(http::status status, std::string body) {
    auto res = std::make_shared<http::response<http::string_body>>(status, 11);
    res->set(http::field::server, "sonarvision");
    res->set(http::field::content_type, "text/plain");
    res->keep_alive(false);
    res->body() = std::move(body) + "\n";
    res->prepare_payload();
    server_->Refused();
    http::async_write(
        beast::get_lowest_layer(ws_), *res,
        [self = shared_from_this(), res](beast::error_code, std::size_t) { self->Kill(); });
  }

  void OnRequest(beast::error_code ec) {
    if (ec) {  // garbage, too long a header, a timeout: closed
      server_->Refused();
      Kill();
      return;
    }
    const auto& req = parser_->get();
    if (!websocket::is_upgrade(req)) {
      Respond(http::status::bad_request,
              "a Foxglove WebSocket server: connect with Foxglove or Lichtblick to ws://HOST:PORT");
      return;
    }
    const std::string proto = ChooseSubprotocol(ToStd(req[http::field::sec_websocket_protocol]));
    if (proto.empty()) {
      Respond(http::status::bad_request,
              "no supported subprotocol offered (foxglove.sdk.v1, foxglove.websocket.v1)");
      return;
    }
    beast::get_lowest_layer(ws_).expires_never();
    websocket::stream_base::timeout t{};
    t.handshake_timeout =
        std::chrono::milliseconds(static_cast<long>(server_->options().handshake_timeout_s * 1e3));
    t.idle_timeout = websocket::stream_base::none();
    t.keep_alive_pings = false;
    ws_.set_option(t);
    ws_.read_message_max(server_->options().max_message_bytes);
    ws_.set_option(websocket::stream_base::decorator([proto](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, proto);
      res.set(http::field::server, "sonarvision");
    }));
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code e) { self->OnAccept(e); });
  }

  void OnAccept(beast::error_code ec) {
    if (ec || dead_) {
      server_->Refused();
      Kill();
      return;
    }
    open_ = true;
    server_->Opened(shared_from_this());
    Text(server_->ServerInfo());
    Text(server_->AdvertiseAll());
    Read();
  }

  void Read() {
    ws_.async_read(rbuf_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->OnRead(ec);
    });
  }

  void OnRead(beast::error_code ec) {
    if (ec) {  // closed by the client, a frame too big or broken: Beast has answered with a close
      if (ec == websocket::error::message_too_big) ++server_->counters().protocol_errors;
      Kill();
      return;
    }
    const std::string_view msg(static_cast<const char*>(rbuf_.cdata().data()), rbuf_.size());
    try {
      if (ws_.got_text())
        OnText(msg);
      else
        OnBinary(msg);
    } catch (const foxglove::ProtocolError& e) {
      Error(e.what());
    }
    rbuf_.consume(rbuf_.size());
    if (open_) Read();
  }

  void Error(const std::string& what) {
    ++server_->counters().protocol_errors;
    Text(foxglove::StatusMessage(foxglove::StatusLevel::kError, what));
  }

  void OnText(std::string_view msg) {
    std::visit([this](const auto& op) { On(op); }, foxglove::ParseClientText(msg));
  }

  void On(const foxglove::SubscribeOp& op) {
    for (const foxglove::Subscription& s : op.subscriptions) {
      if (!server_->advertised(s.channel_id)) {
        Error("subscribe: channel " + std::to_string(s.channel_id) + " is not advertised");
      } else if (channel_of_sub_.count(s.id)) {
        Error("subscribe: subscription id " + std::to_string(s.id) + " is in use");
      } else if (sub_of_channel_.count(s.channel_id)) {
        Error("subscribe: channel " + std::to_string(s.channel_id) + " is subscribed already");
      } else {
        channel_of_sub_[s.id] = s.channel_id;
        sub_of_channel_[s.channel_id] = s.id;
        const Latest& l = server_->latest(s.channel_id);
        if (l.data) QueueData(s.id, l.t_ns, l.data);
      }
    }
    Write();
  }
  void On(const foxglove::UnsubscribeOp& op) {
    for (std::uint32_t id : op.subscription_ids) {
      const auto it = channel_of_sub_.find(id);
      if (it == channel_of_sub_.end()) {
        Error("unsubscribe: no subscription " + std::to_string(id));
        continue;
      }
      sub_of_channel_.erase(it->second);
      channel_of_sub_.erase(it);
    }
  }
  void On(const foxglove::ClientAdvertiseOp& op) {
    if (!server_->options().teleop) {
      Error("advertise: this server takes no client messages (teleop is off: --foxglove-teleop)");
      return;
    }
    for (const foxglove::ClientChannel& c : op.channels) {
      if (!foxglove::IsTwistChannel(c)) {
        Error("advertise: channel " + std::to_string(c.id) + " (" + c.topic.substr(0, 64) +
              ") is not a JSON Twist, the one type this server takes");
      } else if (twist_channels_.size() >= kMaxClientChannels) {
        Error("advertise: more than " + std::to_string(kMaxClientChannels) + " client channels");
      } else {
        twist_channels_.insert(c.id);
      }
    }
  }
  void On(const foxglove::ClientUnadvertiseOp& op) {
    for (std::uint32_t id : op.channel_ids) twist_channels_.erase(id);
  }

  void OnBinary(std::string_view msg) {
    const foxglove::ClientData d = foxglove::ParseClientBinary(msg);
    if (!server_->options().teleop)
      throw foxglove::ProtocolError("clientMessageData: teleop is off (--foxglove-teleop)");
    if (!twist_channels_.count(d.channel_id))
      throw foxglove::ProtocolError("clientMessageData: channel " + std::to_string(d.channel_id) +
                                    " is not advertised as a JSON Twist");
    const DriveCommand cmd = foxglove::ParseTwist(d.payload);
    ++server_->counters().teleop_messages;
    server_->options().teleop(cmd);
  }

  void QueueData(std::uint32_t sub, std::uint64_t t_ns, const Bytes& data) {
    Frame f;
    f.has_header = true;
    f.header = foxglove::MessageDataHeader(sub, t_ns);
    f.payload = data;
    PushData(std::move(f));
  }

  void PushData(Frame f) {
    const auto& o = server_->options();
    while (!data_.empty() &&
           (data_.size() >= o.queue_messages || data_bytes_ + f.size() > o.queue_bytes)) {
      data_bytes_ -= data_.front().size();
      data_.pop_front();
      ++dropped_;
      ++server_->counters().dropped;
    }
    if (f.size() > o.queue_bytes) {  // larger than a whole queue: never sent
      ++dropped_;
      ++server_->counters().dropped;
      return;
    }
    data_bytes_ += f.size();
    data_.push_back(std::move(f));
  }

  // The control frames, then the oldest data frames, up to kBatchFrames and kBatchBytes: each
  // framed by the stream into its lower layer, then one socket write for them all. The stream's
  // synchronous write only copies (GatherStream); its own pongs and close go between frames.
  void Write() {
    if (writing_ || !open_ || (control_.empty() && data_.empty())) return;
    std::size_t frames = 0, bytes = 0;
    beast::error_code ec;
    in_flight_ = 0;
    while (!ec && !control_.empty() && frames < kBatchFrames) {
      Append(control_.front(), ec);
      control_.pop_front();
      ++frames;
    }
    while (!ec && !data_.empty() && frames < kBatchFrames &&
           (frames == 0 || bytes + data_.front().size() <= kBatchBytes)) {
      bytes += data_.front().size();
      data_bytes_ -= data_.front().size();
      in_flight_ += data_.front().has_header ? 1 : 0;
      Append(data_.front(), ec);
      data_.pop_front();
      ++frames;
    }
    if (ec) {  // the stream is closing
      Kill();
      return;
    }
    writing_ = true;
    write_started_ = SteadyClock::now();
    ws_.next_layer().After([self = shared_from_this()](beast::error_code e) { self->Sent(e); });
  }

  // One frame, framed by the stream into GatherStream's buffer.
  void Append(const Frame& f, beast::error_code& ec) {
    ws_.text(f.text);
    const std::array<asio::const_buffer, 2> buffers{
        asio::buffer(f.header.data(), f.has_header ? f.header.size() : 0),
        asio::buffer(*f.payload)};
    ws_.write(buffers, ec);
  }

  void Sent(beast::error_code ec) {
    writing_ = false;
    if (ec) {
      Kill();
      return;
    }
    server_->counters().sent += in_flight_;
    Write();
  }

  Impl* server_;
  websocket::stream<GatherStream> ws_;
  beast::flat_buffer hbuf_, rbuf_;
  std::optional<http::request_parser<http::empty_body>> parser_;
  bool open_ = false, dead_ = false, writing_ = false;
  SteadyClock::time_point write_started_, told_at_;
  std::deque<Frame> control_, data_;
  std::size_t data_bytes_ = 0;
  std::uint64_t in_flight_ = 0;  // messageData frames in the socket write
  std::uint64_t dropped_ = 0, told_dropped_ = 0;
  std::map<std::uint32_t, std::uint32_t> channel_of_sub_, sub_of_channel_;
  std::set<std::uint32_t> twist_channels_;
};

void FoxgloveServer::Impl::Listen() {
  const std::string where = options_.host + ":" + std::to_string(options_.port);
  beast::error_code ec;
  const auto address = asio::ip::make_address(options_.host, ec);
  if (ec) throw InputError("--foxglove: '" + options_.host + "' is not an IP address");
  const tcp::endpoint ep(address, static_cast<unsigned short>(options_.port));
  acceptor_.open(ep.protocol(), ec);
  if (!ec) acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(ep, ec);
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw InputError("--foxglove: cannot listen at " + where + ": " + ec.message());
  port_ = acceptor_.local_endpoint().port();
}

void FoxgloveServer::Impl::Accept() {
  acceptor_.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (stopping_) return;
    if (!ec) {
      if (pending_ >= options_.max_clients) {
        Refuse(std::move(socket));
      } else {
        ++pending_;
        std::make_shared<Session>(this, std::move(socket))->Start();
      }
    }
    Accept();
  });
}

void FoxgloveServer::Impl::Refuse(tcp::socket socket) {
  ++stats_.refused;
  static const std::string kBody = "too many clients: the server is at its limit\n";
  static const std::string kBusy =
      "HTTP/1.1 503 Service Unavailable\r\nContent-Type: text/plain\r\nConnection: close\r\n"
      "Content-Length: " +
      std::to_string(kBody.size()) + "\r\n\r\n" + kBody;
  auto s = std::make_shared<tcp::socket>(std::move(socket));
  asio::async_write(*s, asio::buffer(kBusy), [s](beast::error_code, std::size_t) {
    beast::error_code e;
    s->shutdown(tcp::socket::shutdown_both, e);
    s->close(e);
  });
}

void FoxgloveServer::Impl::Tick() {
  timer_.expires_after(std::chrono::milliseconds(100));
  timer_.async_wait([this](beast::error_code ec) {
    if (ec || stopping_) return;
    Drain();  // what was Put() and never flushed
    const auto now = SteadyClock::now();
    const auto sessions = sessions_;  // Check may close one
    for (const auto& s : sessions) s->Check(now);
    Tick();
  });
}

void FoxgloveServer::Impl::Drain() {
  std::deque<Inbound> batch;
  {
    std::lock_guard<std::mutex> lock(inbox_mu_);
    batch.swap(inbox_);
    drain_posted_ = false;
  }
  if (stopping_) return;
  const auto sessions = sessions_;
  for (Inbound& in : batch) {
    latest_[in.channel] = {in.t_ns, in.data};
    if (!advertised_[in.channel]) {
      advertised_[in.channel] = true;
      const std::string ad = foxglove::AdvertiseMessage(
          {{static_cast<std::uint32_t>(in.channel), &channels_[in.channel]}});
      for (const auto& s : sessions) s->Text(ad);
    }
    for (const auto& s : sessions) s->Data(in.channel, in.t_ns, in.data);
    const auto period = static_cast<std::uint64_t>(options_.time_period_s * 1e9);
    if (!time_sent_ || in.t_ns >= last_time_ns_ + period) {
      time_sent_ = true;
      last_time_ns_ = in.t_ns;
      const auto t = foxglove::TimeMessage(in.t_ns);
      const Bytes msg = Share(std::string(t.data(), t.size()));
      for (const auto& s : sessions) s->Binary(msg);
    }
  }
  for (const auto& s : sessions) s->Send();
}

void FoxgloveServer::Impl::Shutdown() {
  stopping_ = true;
  beast::error_code ec;
  acceptor_.close(ec);
  timer_.cancel();
  const auto sessions = sessions_;
  for (const auto& s : sessions) s->Kill();
  // Handshaking sessions hold their own references and end on the closed loop.
  ioc_.stop();
}

FoxgloveServer::FoxgloveServer(std::vector<ChannelSpec> channels, FoxgloveServerOptions options)
    : impl_(std::make_unique<Impl>(std::move(channels), std::move(options))) {
  impl_->Start();
}

FoxgloveServer::~FoxgloveServer() { impl_->Stop(); }

int FoxgloveServer::port() const { return impl_->port(); }

std::string FoxgloveServer::url() const {
  const std::string& h = impl_->host();
  const bool v6 = h.find(':') != std::string::npos;
  return "ws://" + (v6 ? "[" + h + "]" : h) + ":" + std::to_string(impl_->port());
}

void FoxgloveServer::Put(std::size_t channel, std::uint64_t log_time_ns, std::string_view data) {
  impl_->Put(channel, log_time_ns, data);
}

void FoxgloveServer::Flush() { impl_->Flush(); }

FoxgloveServerStats FoxgloveServer::stats() const { return impl_->stats(); }

}  // namespace sv
