#pragma once
// EXPECT_THROW_WITH(statement, type, substring): the statement throws `type` and the message
// (what()) contains `substring` -- the file, line, field or flag the user typed. A test of a
// user-facing error checks both: that it fails, and that the one line says where.

#include <gtest/gtest.h>

#include <string>
#include <string_view>

namespace sv::test {

/// The predicate-formatter behind EXPECT_THROW_WITH: passes when `message` contains `part`.
inline ::testing::AssertionResult MessageContains(const char* /*message_expr*/,
                                                  const char* part_expr, std::string_view message,
                                                  std::string_view part) {
  if (message.find(part) != std::string_view::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "the error message \"" << message << "\" does not name "
                                       << part_expr << " (\"" << part << "\")";
}

}  // namespace sv::test

#define EXPECT_THROW_WITH(statement, type, substring)                                \
  do {                                                                               \
    bool sv_threw_ = false;                                                          \
    try {                                                                            \
      statement;                                                                     \
    } catch (const type& sv_error_) {                                                \
      sv_threw_ = true;                                                              \
      EXPECT_PRED_FORMAT2(::sv::test::MessageContains, sv_error_.what(), substring); \
    }                                                                                \
    if (!sv_threw_) ADD_FAILURE() << #statement " did not throw " #type;             \
  } while (0)
