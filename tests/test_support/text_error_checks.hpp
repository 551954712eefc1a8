#pragma once
// Checks of the text readers' errors: a TextFormatError at an exact file:line:column whose message
// holds given fragments, and the column of a token in a line (to state expected columns).

#include <cstddef>
#include <functional>
#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

#include "liespline/io/io_errors.hpp"

namespace liespline::test {

// Runs f and expects a TextFormatError at (line, column) whose message holds every fragment.
inline void expect_text_error(const std::function<void()>& f, std::size_t line, std::size_t column,
                              std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one at line " << line << " column " << column;
  } catch (const io::TextFormatError& e) {
    const std::string message = e.what();
    EXPECT_EQ(e.line(), line) << message;
    EXPECT_EQ(e.column(), column) << message;
    const std::string prefix = e.source() + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << "message: " << message << "\nlacks prefix: " << prefix;
    for (const std::string& fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos) << "message: " << message << "\nlacks: " << fragment;
    }
  }
}

// 1-based column of `token` in `line` (its first occurrence).
inline std::size_t column_of(const std::string& line, const std::string& token) {
  const std::size_t at = line.find(token);
  EXPECT_NE(at, std::string::npos) << token << " not in " << line;
  return at + 1;
}

}  // namespace liespline::test
