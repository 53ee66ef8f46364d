// Errors a user can act on: where (file:line:column), what (the offending name), and what was
// expected. Every failure that reaches the command line is one of these.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace kanedyn {

struct Location {
  std::string file;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based; 0 when unknown
  std::string str() const;
};

class Error : public std::runtime_error {
 public:
  Error(Location where, std::string message);
  explicit Error(std::string message) : Error(Location{}, std::move(message)) {}
  const Location& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  Location where_;
  std::string message_;
};

namespace detail {
[[noreturn]] void throw_unless_failed(const char* condition, const char* file, int line, const std::string& values);
template <typename... Args>
std::string join_values(const Args&... args) {
  std::ostringstream os;
  ((os << args), ...);
  return os.str();
}
}  // namespace detail

}  // namespace kanedyn

// Internal invariant check in the manner of DRAKE_THROW_UNLESS: prints the failing condition and
// the values given after it.
#define KANEDYN_THROW_UNLESS(condition, ...)                                               \
  do {                                                                                     \
    if (!(condition))                                                                      \
      ::kanedyn::detail::throw_unless_failed(#condition, __FILE__, __LINE__,               \
                                             ::kanedyn::detail::join_values(__VA_ARGS__)); \
  } while (false)
