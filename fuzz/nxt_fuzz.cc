// libFuzzer target: the NXT Bluetooth framing and every reply and command decoder on arbitrary
// bytes. Any input must decode or throw NxtError; nothing may crash or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <span>

#include "sonarvision/drivers/nxt_protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace nxt = sv::nxt;
  nxt::BluetoothReader r;
  r.Feed(std::span<const std::uint8_t>(data, size));
  for (int i = 0; i < 64; ++i) {
    std::optional<std::vector<std::uint8_t>> t;
    try {
      t = r.Next();
    } catch (const nxt::NxtError&) {
      continue;  // the reader starts afresh
    }
    if (!t) break;
    try {
      const nxt::Command c = nxt::DecodeCommand(*t);
      (void)nxt::DecodeSetOutputState(c);
    } catch (const nxt::NxtError&) {
    }
    try {
      const nxt::Reply rep = nxt::DecodeReply(*t);
      auto attempt = [&](auto f) {
        try {
          f(rep);
        } catch (const nxt::NxtError&) {
        }
      };
      attempt([](const nxt::Reply& x) { (void)nxt::DecodeOutputState(x); });
      attempt([](const nxt::Reply& x) { (void)nxt::DecodeInputValues(x); });
      attempt([](const nxt::Reply& x) { (void)nxt::DecodeBatteryMillivolts(x); });
      attempt([](const nxt::Reply& x) { (void)nxt::DecodeKeepAliveMs(x); });
      attempt([](const nxt::Reply& x) { (void)nxt::DecodeLsBytesReady(x); });
      attempt([](const nxt::Reply& x) { (void)nxt::DecodeLsRead(x); });
      (void)nxt::StatusText(rep.status);
    } catch (const nxt::NxtError&) {
    }
  }
  return 0;
}
