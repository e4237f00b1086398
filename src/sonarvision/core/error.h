#pragma once
// Three levels of checks (see docs/architecture.md):
//  - SV_DASSERT: debug-only assertion of an internal invariant;
//  - SV_CHECK: always-on invariant; a failure is a bug in sonarvision (throws InternalError);
//  - InputError: bad user input (files, flags, packets), with a message naming where and why.

#include <cassert>
#include <stdexcept>
#include <string>

namespace sv {

/// Bad input from outside: a file, a flag, a packet. what() is one line naming the source
/// (file:line:column, flag or field) and the rule broken.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A broken internal invariant.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace sv

#define SV_DASSERT(cond) assert(cond)
#define SV_CHECK(cond)                                                                   \
  do {                                                                                   \
    if (!(cond))                                                                         \
      throw ::sv::InternalError(std::string(__FILE__) + ":" + std::to_string(__LINE__) + \
                                ": check failed: " #cond);                               \
  } while (0)
