#pragma once
// A small JSON writer for the frequent messages of the JSON profile: numbers by std::to_chars,
// nothing allocated beyond the output. Non-finite numbers are written as null (JSON has no
// NaN). Private to the log module.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <string_view>

namespace sv::logjson {

// A small JSON writer for the per-reading messages: every piece is copied into a buffer whose
// size is managed here (no call into std::string per piece), nothing allocated beyond the
// output. Non-finite numbers are written as null (JSON has no NaN).
class Json {
 public:
  Json() {
    s_.resize(256);
    s_[0] = '{';
  }
  Json& Key(std::string_view k) {
    char* p = Room(k.size() + 4);
    if (n_ > k.size() + 5) {  // not the first key
      *p++ = ',';
    } else {
      --n_;
    }
    *p++ = '"';
    std::memcpy(p, k.data(), k.size());
    p += k.size();
    p[0] = '"';
    p[1] = ':';
    return *this;
  }
  // Six decimals (micrometres, microradians, microseconds), by integer arithmetic with the
  // trailing zeros dropped: a fifth of the instructions of the shortest round-trip form,
  // which only magnitudes from 1e12 up still get.
  Json& Num(double v) {
    if (!std::isfinite(v)) return Raw("null");
    if (std::fabs(v) >= 1e12) {
      char* p = Room(32);
      n_ -= static_cast<std::size_t>(32 - (std::to_chars(p, p + 32, v).ptr - p));
      return *this;
    }
    long long q = RoundHalfAway(v * 1e6);
    char* p = Room(28);
    char* const start = p;
    if (q < 0) {
      *p++ = '-';
      q = -q;
    }
    p = std::to_chars(p, p + 24, q / 1000000).ptr;
    long long frac = q % 1000000;
    if (frac != 0) {
      char digits[7] = {'.', '0', '0', '0', '0', '0', '0'};
      int last = 6;
      for (int i = 6; i >= 1; --i, frac /= 10) digits[i] = static_cast<char>('0' + frac % 10);
      while (digits[last] == '0') --last;
      std::memcpy(p, digits, 7);
      p += last + 1;
    }
    n_ -= static_cast<std::size_t>(28 - (p - start));
    return *this;
  }
  Json& Int(long long v) {
    char* p = Room(24);
    n_ -= static_cast<std::size_t>(24 - (std::to_chars(p, p + 24, v).ptr - p));
    return *this;
  }
  Json& Bool(bool v) { return v ? Raw("true") : Raw("false"); }
  Json& Raw(std::string_view v) {
    std::memcpy(Room(v.size()), v.data(), v.size());
    return *this;
  }
  Json& Str(std::string_view v) {  // names and base64 only: nothing to escape
    char* p = Room(v.size() + 2);
    *p = '"';
    std::memcpy(p + 1, v.data(), v.size());
    p[v.size() + 1] = '"';
    return *this;
  }
  Json& Time(double t) {
    const double c = std::max(0.0, t);
    const auto sec = static_cast<long long>(c);  // floor, as c >= 0
    const long long nsec =
        std::min<long long>(999999999, RoundHalfAway((c - static_cast<double>(sec)) * 1e9));
    Raw("{\"sec\":");
    Int(sec);
    Raw(",\"nsec\":");
    Int(nsec);
    return Raw("}");
  }
  Json& Pose(double x, double y, double heading) {
    Raw("{\"position\":{\"x\":");
    Num(x);
    Raw(",\"y\":");
    Num(y);
    Raw(",\"z\":0},\"orientation\":{\"x\":0,\"y\":0,\"z\":");
    Num(std::sin(heading / 2));
    Raw(",\"w\":");
    Num(std::cos(heading / 2));
    return Raw("}}");
  }
  std::string Done() {
    Raw("}");
    s_.resize(n_);
    return std::move(s_);
  }
  /// std::llround's result (halves away from zero) for |x| < 2^63, without its library call:
  /// below 2^52 the fraction x - trunc(x) is exact, above it x is whole.
  static long long RoundHalfAway(double x) {
    long long i = static_cast<long long>(x);
    const double f = x - static_cast<double>(i);
    if (f >= 0.5) {
      ++i;
    } else if (f <= -0.5) {
      --i;
    }
    return i;
  }

 private:
  // k more bytes at the end, returned for writing (the buffer at least doubles when it grows).
  __attribute__((always_inline)) char* Room(std::size_t k) {
    if (n_ + k > s_.size()) [[unlikely]]
      Grow(k);
    char* p = s_.data() + n_;
    n_ += k;
    return p;
  }
  void Grow(std::size_t k) { s_.resize(std::max(2 * s_.size(), n_ + k)); }
  std::string s_;
  std::size_t n_ = 1;
};

}  // namespace sv::logjson
