#include "kanedyn/error.hpp"

namespace kanedyn {

std::string Location::str() const {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) s += ":" + std::to_string(line);
  if (line > 0 && column > 0) s += ":" + std::to_string(column);
  return s;
}

static std::string format(const Location& where, const std::string& message) {
  if (where.file.empty() && where.line == 0) return "error: " + message;
  return where.str() + ": error: " + message;
}

Error::Error(Location where, std::string message)
    : std::runtime_error(format(where, message)), where_(std::move(where)), message_(std::move(message)) {}

namespace detail {
void throw_unless_failed(const char* condition, const char* file, int line, const std::string& values) {
  std::string msg = std::string("internal check failed: ") + condition + " (" + file + ":" + std::to_string(line) + ")";
  if (!values.empty()) msg += ": " + values;
  throw Error(msg);
}
}  // namespace detail

}  // namespace kanedyn
