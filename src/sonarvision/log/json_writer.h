#pragma once
// A small JSON writer for the frequent messages of the JSON profile: numbers by std::to_chars,
// nothing allocated beyond the output. Non-finite numbers are written as null (JSON has no
// NaN). Private to the log module.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

namespace sv::logjson {

// A small JSON writer for the per-reading messages: numbers by std::to_chars (the shortest
// form that reads back exactly), nothing allocated beyond the output. Non-finite numbers are
// written as null (JSON has no NaN).
class Json {
 public:
  Json() {
    s_.reserve(192);
    s_.push_back('{');
  }
  Json& Key(std::string_view k) {
    if (s_.size() > 1) s_.push_back(',');
    s_.push_back('"');
    s_.append(k);
    s_.append("\":");
    return *this;
  }
  // Six decimals (micrometres, microradians, microseconds), by integer arithmetic with the
  // trailing zeros dropped: a fifth of the instructions of the shortest round-trip form,
  // which only magnitudes from 1e12 up still get.
  Json& Num(double v) {
    if (!std::isfinite(v)) {
      s_.append("null");
      return *this;
    }
    char buf[32];
    if (std::fabs(v) >= 1e12) {
      const auto r = std::to_chars(buf, buf + sizeof buf, v);
      s_.append(buf, r.ptr);
      return *this;
    }
    long long q = std::llround(v * 1e6);
    if (q < 0) {
      s_.push_back('-');
      q = -q;
    }
    const auto r = std::to_chars(buf, buf + sizeof buf, q / 1000000);
    s_.append(buf, r.ptr);
    long long frac = q % 1000000;
    if (frac != 0) {
      char digits[7] = {'.', '0', '0', '0', '0', '0', '0'};
      int last = 6;
      for (int i = 6; i >= 1; --i, frac /= 10) digits[i] = static_cast<char>('0' + frac % 10);
      while (digits[last] == '0') --last;
      s_.append(digits, static_cast<std::size_t>(last) + 1);
    }
    return *this;
  }
  Json& Int(long long v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s_.append(buf, r.ptr);
    return *this;
  }
  Json& Bool(bool v) {
    s_.append(v ? "true" : "false");
    return *this;
  }
  Json& Raw(std::string_view v) {
    s_.append(v);
    return *this;
  }
  Json& Str(std::string_view v) {  // names and base64 only: nothing to escape
    s_.push_back('"');
    s_.append(v);
    s_.push_back('"');
    return *this;
  }
  Json& Time(double t) {
    const double c = std::max(0.0, t);
    const auto sec = static_cast<long long>(std::floor(c));
    const long long nsec = std::min<long long>(999999999, std::llround((c - sec) * 1e9));
    s_.append("{\"sec\":");
    Int(sec);
    s_.append(",\"nsec\":");
    Int(nsec);
    s_.push_back('}');
    return *this;
  }
  Json& Pose(double x, double y, double heading) {
    s_.append("{\"position\":{\"x\":");
    Num(x);
    s_.append(",\"y\":");
    Num(y);
    s_.append(",\"z\":0},\"orientation\":{\"x\":0,\"y\":0,\"z\":");
    Num(std::sin(heading / 2));
    s_.append(",\"w\":");
    Num(std::cos(heading / 2));
    s_.append("}}");
    return *this;
  }
  std::string Done() {
    s_.push_back('}');
    return std::move(s_);
  }

 private:
  std::string s_;
};

}  // namespace sv::logjson
