// The message of the kanedyn::Error a call throws, for tests that compare messages between doors.
#pragma once

#include "kanedyn/error.hpp"

#include <string>

namespace kanedyn::testing_support {

// e.what() of the kanedyn::Error f throws, or "" when it returns.
template <typename F>
std::string error_of(F&& f) {
  try {
    (void)f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace kanedyn::testing_support
