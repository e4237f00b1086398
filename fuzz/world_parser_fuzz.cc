// Fuzzes the world parser: any input must either parse or raise InputError, never crash,
// hang or raise anything else.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sonarvision/core/error.h"
#include "sonarvision/sim/world_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const sv::World w = sv::ParseWorldYaml(text, "fuzz.yaml", "/nonexistent-fuzz-dir");
    (void)w;
  } catch (const sv::InputError&) {
  }
  return 0;
}
