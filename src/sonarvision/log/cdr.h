#pragma once
// A CDR writer for ROS 2's messages: XCDR1 (plain CDR), little-endian, with the 4-byte
// encapsulation header (00 01 00 00: CDR_LE, no options); every primitive aligned to its size
// counted from after the header, strings as a uint32 length that counts a terminating NUL,
// sequences as a uint32 count, fixed arrays without a count. Enough for the flat standard
// types the ros2 profile writes.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "sonarvision/core/error.h"

namespace sv {

static_assert(std::endian::native == std::endian::little, "CdrWriter copies native bytes");

/// Builds one CDR-encoded message.
class CdrWriter {
 public:
  CdrWriter() {
    b_.resize(256);
    std::memcpy(b_.data(), "\x00\x01\x00\x00", 4);
  }
  CdrWriter& U8(std::uint8_t v) { return Put(v); }
  CdrWriter& Bool(bool v) { return Put(static_cast<std::uint8_t>(v ? 1 : 0)); }
  CdrWriter& I32(std::int32_t v) { return Put(v); }
  CdrWriter& U32(std::uint32_t v) { return Put(v); }
  CdrWriter& F32(float v) { return Put(v); }
  CdrWriter& F64(double v) { return Put(v); }
  CdrWriter& Str(std::string_view s) {
    U32(static_cast<std::uint32_t>(s.size() + 1));
    char* p = Room(s.size() + 1);
    std::memcpy(p, s.data(), s.size());
    p[s.size()] = '\0';
    return *this;
  }
  /// A sequence<uint8> (the count, then the bytes).
  CdrWriter& Bytes(std::string_view s) {
    U32(static_cast<std::uint32_t>(s.size()));
    std::memcpy(Room(s.size()), s.data(), s.size());
    return *this;
  }
  /// builtin_interfaces/Time of a run time in seconds (negative: 0).
  CdrWriter& Time(double t_s) {
    const double s = std::max(0.0, t_s);
    const double sec = std::floor(s);
    const auto nsec =
        static_cast<std::uint32_t>(std::min(999999999LL, std::llround((s - sec) * 1e9)));
    return I32(static_cast<std::int32_t>(sec)).U32(nsec);
  }
  /// std_msgs/Header: the stamp, then the frame.
  CdrWriter& Header(double t_s, std::string_view frame_id) { return Time(t_s).Str(frame_id); }
  std::string Done() {
    b_.resize(n_);
    return std::move(b_);
  }
  std::size_t size() const { return n_; }

 private:
  template <typename T>
  CdrWriter& Put(T v) {
    // Alignment counts from the end of the encapsulation header.
    const std::size_t pad = (sizeof(T) - (n_ - 4) % sizeof(T)) % sizeof(T);
    char* p = Room(pad + sizeof(T));
    std::memset(p, 0, pad);
    std::memcpy(p + pad, &v, sizeof(T));
    return *this;
  }
  // k more bytes at the end, returned for writing (the buffer at least doubles when it grows).
  char* Room(std::size_t k) {
    if (n_ + k > b_.size()) b_.resize(std::max(2 * b_.size(), n_ + k));
    char* p = b_.data() + n_;
    n_ += k;
    return p;
  }
  std::string b_;
  std::size_t n_ = 4;
};

/// Reads one CDR-encoded message as CdrWriter writes it; a field past the end, or an
/// encapsulation other than CDR_LE, throws InputError naming `what` and the field.
class CdrReader {
 public:
  CdrReader(std::string_view b, std::string what) : b_(b), what_(std::move(what)) {
    if (b_.size() < 4 || b_[0] != 0 || b_[1] != 1)
      throw InputError(what_ + ": not little-endian CDR (encapsulation header)");
    pos_ = 4;
  }
  std::uint8_t U8(const char* f) { return Get<std::uint8_t>(f); }
  std::int32_t I32(const char* f) { return Get<std::int32_t>(f); }
  std::uint32_t U32(const char* f) { return Get<std::uint32_t>(f); }
  float F32(const char* f) { return Get<float>(f); }
  double F64(const char* f) { return Get<double>(f); }
  std::string Str(const char* f) {
    const std::uint32_t n = U32(f);
    if (n == 0 || n > b_.size() - pos_) throw InputError(what_ + ": " + f + ": past the end");
    std::string s(b_.substr(pos_, n - 1));
    pos_ += n;
    return s;
  }
  /// builtin_interfaces/Time in seconds.
  double Time(const char* f) {
    const double sec = I32(f);
    return sec + U32(f) * 1e-9;
  }

 private:
  template <typename T>
  T Get(const char* f) {
    const std::size_t at = pos_ + (sizeof(T) - (pos_ - 4) % sizeof(T)) % sizeof(T);
    if (at + sizeof(T) > b_.size()) throw InputError(what_ + ": " + f + ": past the end");
    T v;
    std::memcpy(&v, b_.data() + at, sizeof(T));
    pos_ = at + sizeof(T);
    return v;
  }
  std::string_view b_;
  std::string what_;
  std::size_t pos_ = 4;
};

}  // namespace sv
