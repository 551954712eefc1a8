#pragma once
// message_of<E>(f): the what() of the E that f() throws; a test failure (and "") when f() throws
// nothing or another exception type.

#include <exception>
#include <string>

#include <gtest/gtest.h>

namespace liespline::test {

template <class Exception, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const Exception& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no exception thrown";
  return {};
}

}  // namespace liespline::test
