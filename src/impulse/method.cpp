#include "kanedyn/impulse/method.hpp"

#include "kanedyn/error.hpp"

#include <array>
#include <utility>

namespace kanedyn::impulse {

namespace {
constexpr std::array<std::pair<Method, const char*>, 2> kMethods{{
    {Method::nonminimal, "nonminimal"},
    {Method::minimal, "minimal"},
}};
}  // namespace

const char* method_name(Method m) {
  for (const auto& [method, name] : kMethods)
    if (method == m) return name;
  KANEDYN_THROW_UNLESS(false, static_cast<int>(m));
  return "";
}

std::vector<std::string> method_names() {
  std::vector<std::string> out;
  for (const auto& entry : kMethods) out.emplace_back(entry.second);
  return out;
}

Method parse_method(std::string_view name) { return parse_method(name, Location{}); }

Method parse_method(std::string_view name, const Location& where) {
  for (const auto& [method, spelling] : kMethods)
    if (name == spelling) return method;
  std::string choices;
  for (std::size_t i = 0; i < kMethods.size(); ++i)
    choices += std::string(i == 0 ? "" : i + 1 == kMethods.size() ? " or " : ", ") + "'" + kMethods[i].second + "'";
  throw Error(where, "impulse method '" + std::string(name) + "': expected " + choices);
}

}  // namespace kanedyn::impulse
