#pragma once
// The pieces of MCAP records that the writer (mcap_writer.cc) and the reader (mcap_reader.cc)
// share: the magic, the opcodes, the little-endian field writers and the Cursor that reads a
// record's fields without running past its end. Private to the log module.

#include <cstdint>
#include <string>
#include <string_view>

#include "sonarvision/log/mcap.h"

namespace sv::mcap {

constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
constexpr std::uint64_t kMaxChunk = 256ull << 20;

inline void U8(std::string& b, std::uint8_t v) { b.push_back(static_cast<char>(v)); }
template <typename T>
void Le(std::string& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
inline void Str(std::string& b, std::string_view s) {
  Le<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
  b.append(s);
}
inline std::string Record(std::uint8_t op, const std::string& content) {
  std::string r;
  r.reserve(content.size() + 9);
  U8(r, op);
  Le<std::uint64_t>(r, content.size());
  r += content;
  return r;
}

// Reads little-endian fields from a record's content, refusing to run past its end.
class Cursor {
 public:
  Cursor(std::string_view b, const std::string* where, std::uint64_t base)
      : b_(b), where_(where), base_(base) {}
  std::uint8_t U8(const char* f) { return static_cast<std::uint8_t>(Take(1, f)[0]); }
  template <typename T>
  T Le(const char* f) {
    const std::string_view s = Take(sizeof(T), f);
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      v |= static_cast<T>(static_cast<T>(static_cast<unsigned char>(s[i])) << (8 * i));
    return v;
  }
  std::string_view Str(const char* f) { return Take(Le<std::uint32_t>(f), f); }
  std::string_view Take(std::uint64_t n, const char* f) {
    if (n > b_.size() - pos_)
      throw McapError(*where_ + ": offset " + std::to_string(base_ + pos_) + ": " + f +
                      " runs past the end of its record");
    const std::string_view s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::string_view Rest() {
    const std::string_view s = b_.substr(pos_);
    pos_ = b_.size();
    return s;
  }
  std::uint64_t pos() const { return pos_; }
  bool done() const { return pos_ >= b_.size(); }

 private:
  std::string_view b_;
  const std::string* where_;
  std::uint64_t base_;
  std::uint64_t pos_ = 0;
};

}  // namespace sv::mcap
