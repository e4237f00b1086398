#pragma once
// A Foxglove WebSocket server (docs/live-view.md) for a run's channels: the table of
// RunChannelTable(), advertised as each channel gets its first message, and streamed to the
// clients that subscribe. A new subscriber gets the channel's latest message at once (the world
// and the static transforms come once, at the start of a run).
//
// Nothing here blocks the caller for long: Put() copies the message into a bounded inbox and a
// server thread of its own, woken once per Flush(), does the rest (framing, each client's queue,
// the sockets: all of a client's queued frames go in one socket write). Each
// client's queue is bounded and drops its oldest messages (counted, and told to the client in a
// status message); a client that reads nothing for `stall_timeout_s` is closed. A client's
// protocol errors (garbage, unknown ops, unknown channels) get a status message; a frame over
// `max_message_bytes` or a broken handshake gets a close. None of it touches the other clients.
//
// @code
//   FoxgloveServer server(RunChannelTable(profile, scene, {}), {.port = 8765});
//   RunLogOptions lo;
//   lo.also = &server;                 // the log's writer thread feeds the server
//   RunLog log("", scene, "", lo);     // no file: the live view alone
// @endcode

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sonarvision/log/run_channels.h"
#include "sonarvision/robot/robot.h"

namespace sv {

struct FoxgloveServerOptions {
  std::string host = "127.0.0.1";
  int port = 8765;  ///< 0: any free port (port() tells which)
  std::string name = "sonarvision";
  std::size_t max_clients = 32;              ///< connections beyond get HTTP 503 and a close
  std::size_t queue_messages = 2048;         ///< per client, before the oldest are dropped
  std::size_t queue_bytes = 8 << 20;         ///< per client, before the oldest are dropped
  std::size_t max_message_bytes = 64 << 10;  ///< a client's message; larger ones close it
  double stall_timeout_s = 10.0;             ///< a write pending this long closes the client
  double handshake_timeout_s = 5.0;
  double time_period_s = 0.1;  ///< time messages, in the run's (virtual) time
  /// Non-null: clientPublish is offered and each JSON Twist a client publishes is given here
  /// (on the server's thread).
  std::function<void(const DriveCommand&)> teleop;
};

/// What the server did, for tests and the run's summary.
struct FoxgloveServerStats {
  std::uint64_t connections = 0;    ///< accepted WebSocket sessions
  std::uint64_t refused = 0;        ///< over max_clients, or a failed handshake
  std::uint64_t clients = 0;        ///< open now
  std::uint64_t messages_in = 0;    ///< given to Put()
  std::uint64_t sent = 0;           ///< messageData frames written
  std::uint64_t dropped = 0;        ///< dropped from a client's queue (all clients)
  std::uint64_t inbox_dropped = 0;  ///< dropped before the server thread saw them
  std::uint64_t protocol_errors = 0;
  std::uint64_t closed_stalled = 0;
  std::uint64_t teleop_messages = 0;
};

/// The live view's server, on a thread of its own. Thread-safe.
class FoxgloveServer final : public MessageSink {
 public:
  /// Listens at once; throws InputError naming host:port when it cannot.
  FoxgloveServer(std::vector<ChannelSpec> channels, FoxgloveServerOptions options);
  /// Closes every connection and stops the thread.
  ~FoxgloveServer() override;
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// The port listened on.
  int port() const;
  /// "ws://HOST:PORT".
  std::string url() const;
  /// A message of channel `channel` (an index of the table). Never waits for a client. It goes
  /// out at the next Flush(), or within 0.1 s without one.
  void Put(std::size_t channel, std::uint64_t log_time_ns, std::string_view data) override;
  /// Wakes the server's thread for the messages Put() so far (once per batch of them).
  void Flush() override;
  FoxgloveServerStats stats() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/// "[HOST:]PORT" (HOST an IP address, "[v6]" or localhost; 127.0.0.1 when left out; PORT 0 to
/// 65535). Throws InputError naming `flag`.
void ParseListenAddress(const std::string& spec, const std::string& flag, std::string* host,
                        int* port);

}  // namespace sv
