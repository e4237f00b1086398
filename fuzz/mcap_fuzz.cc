// libFuzzer target: the MCAP reader (every record, chunk and summary check) on arbitrary bytes,
// and on the bytes of a real log with a few of them changed (the mutator starts from the seed
// corpus). Any input must read or throw McapError; nothing may crash or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sonarvision/log/mcap.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const sv::McapReader r(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
    std::size_t n = 0;
    r.ForEachMessage([&](const sv::McapMessageView& m) { n += m.data.size(); });
    (void)r.Attachment("world.yaml");
  } catch (const sv::McapError&) {
  } catch (const sv::InputError&) {
  }
  return 0;
}
