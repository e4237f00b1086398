// Fuzzes the ARIA map reader: any input must either become a world or raise InputError, never
// crash, hang or raise anything else.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sonarvision/core/error.h"
#include "sonarvision/sim/aria_map.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const sv::AriaMap m = sv::ParseAriaMap(text, "fuzz.map");
    const sv::World w = sv::AriaMapToWorld(m, "fuzz");
    (void)w;
    (void)sv::AriaMapToYaml(m, "fuzz");
  } catch (const sv::InputError&) {
  }
  return 0;
}
