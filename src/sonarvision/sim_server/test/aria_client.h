#pragma once
// What the ArcosServer tests of simulator commands and of several robots share: an ARIA-style
// client over the codec, and a served world of N robots (robot i on its own port, at a free
// pose of its own).

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include "sonarvision/drivers/arcos.h"
#include "sonarvision/drivers/byte_stream.h"
#include "sonarvision/nav/nav_worlds.h"
#include "sonarvision/sim_server/arcos_server.h"

namespace sv::test {

using Packets = std::vector<std::vector<std::uint8_t>>;

/// A client speaking ARCOS the way ARIA does, reading packets with deadlines.
class AriaClient {
 public:
  explicit AriaClient(int port)
      : link_(ConnectTcp("127.0.0.1", port, std::chrono::milliseconds(2000))) {}
  void Send(const std::vector<std::uint8_t>& pkt) { link_->Write(pkt); }
  /// The next packet within `within`, or nullopt.
  std::optional<std::vector<std::uint8_t>> Next(std::chrono::milliseconds within) {
    const auto end = std::chrono::steady_clock::now() + within;
    while (true) {
      if (auto b = reader_.Next()) return b;
      if (std::chrono::steady_clock::now() >= end) return std::nullopt;
      reader_.Feed(link_->Read(4096, std::chrono::milliseconds(20)));
    }
  }
  /// The next packet with this ID within `within` (others are skipped), or nullopt.
  std::optional<std::vector<std::uint8_t>> NextWithId(std::uint8_t id,
                                                      std::chrono::milliseconds within) {
    const auto end = std::chrono::steady_clock::now() + within;
    while (std::chrono::steady_clock::now() < end) {
      auto b = Next(std::chrono::milliseconds(20));
      if (b && (*b)[0] == id) return b;
    }
    return std::nullopt;
  }
  /// The packets of the next `d` of wall time.
  Packets During(std::chrono::milliseconds d) {
    Packets out;
    const auto end = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < end)
      if (auto b = Next(std::chrono::milliseconds(20))) out.push_back(*b);
    return out;
  }
  /// SYNC0, SYNC1, SYNC2, then OPEN 1: the robot streams SIPs from here.
  void Open() {
    for (std::uint8_t k : {arcos::kSync0, arcos::kSync1, arcos::kSync2}) {
      Send(EncodeCommand(k));
      auto b = Next(std::chrono::milliseconds(1000));
      ASSERT_TRUE(b.has_value()) << "no answer to SYNC" << int(k);
      ASSERT_EQ((*b)[0], k);
    }
    Send(EncodeCommand(arcos::kOpen, 1));
  }
  ByteStream& link() { return *link_; }

 private:
  std::unique_ptr<ByteStream> link_;
  PacketReader reader_;
};

/// The door world with `robots` robots, each at a free pose of its own, served on any free
/// ports by a thread of its own until Stop().
struct ServedWorld {
  Simulator sim;
  ArcosServerConfig cfg;
  std::unique_ptr<ArcosServer> server;
  std::atomic<bool> stop{false};
  std::thread thread;
  explicit ServedWorld(int robots = 1, const SimConfig& sim_config = SimConfig{})
      : sim(LoadNavWorld("builtin:door"), sim_config, 1) {
    // Robot 0 keeps the world's start; the others stand in a row across the room.
    for (int i = sim.robot_count(); i < robots; ++i)
      sim.AddRobot({"r" + std::to_string(i), "p3at", {1.0 + 1.0 * i, 2.5, 0.0}});
    cfg.port = 0;
  }
  /// Serves; `setup` runs on the server before its thread starts (hooks).
  void Start(const std::function<void(ArcosServer&)>& setup = {}) {
    server = std::make_unique<ArcosServer>(sim, cfg);
    if (setup) setup(*server);
    thread = std::thread([this] { server->Run(stop); });
  }
  ~ServedWorld() { Stop(); }
  void Stop() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
};

inline std::vector<Sip> SipsOf(const Packets& pkts) {
  std::vector<Sip> out;
  for (const auto& p : pkts)
    if (p[0] == arcos::kSipStopped || p[0] == arcos::kSipMoving) out.push_back(DecodeSip(p));
  return out;
}

}  // namespace sv::test
