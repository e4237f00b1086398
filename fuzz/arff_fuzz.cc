// libFuzzer target: the ARFF and CSV parsers on arbitrary bytes and on Weka's example data sets
// with a few bytes changed (the seed corpus). Any input must parse or throw InputError; nothing
// may crash, hang or read out of bounds. What parses must survive a round trip: ToArff's text
// parses again and prints the same text.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sonarvision/core/error.h"
#include "sonarvision/eval/arff.h"

namespace {

void RoundTrip(const sv::Dataset& d) {
  const std::string once = sv::ToArff(d);
  std::string twice;
  try {
    twice = sv::ToArff(sv::ParseArff(once, "roundtrip.arff"));
  } catch (const sv::InputError& e) {
    std::fprintf(stderr, "ToArff wrote text that ParseArff rejects: %s\n", e.what());
    std::abort();
  }
  if (twice != once) {
    std::fprintf(stderr, "the round trip changed the data set:\n%s\n--- became ---\n%s\n",
                 once.c_str(), twice.c_str());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 256 * 1024) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    RoundTrip(sv::ParseArff(text, "fuzz.arff"));
  } catch (const sv::InputError&) {
  }
  try {
    RoundTrip(sv::ParseCsv(text, "fuzz.csv"));
  } catch (const sv::InputError&) {
  }
  return 0;
}
