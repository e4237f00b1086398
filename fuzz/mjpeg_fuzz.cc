// libFuzzer target: the MJPEG (multipart HTTP) stream parser on arbitrary bytes, fed in two
// pieces. Any input must parse or throw InputError; bounded memory, no crash.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sonarvision/core/error.h"
#include "sonarvision/drivers/mjpeg.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  sv::MultipartReader r;
  const std::size_t half = size / 2;
  try {
    r.Feed(std::vector<std::uint8_t>(data, data + half));
    while (r.Next()) {
    }
    r.Feed(std::vector<std::uint8_t>(data + half, data + size));
    while (r.Next()) {
    }
  } catch (const sv::InputError&) {
  }
  return 0;
}
