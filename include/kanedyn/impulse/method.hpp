// How an impulse problem is solved: the nonminimal relations T u(t2) = E (Eq. 29-32) or the
// minimal form by nonholonomic partial velocities (Eq. 8-14, 72). The names below are the one
// spelling of each method for model files, the command line, Python and the reports. This header
// includes nothing of kanedyn (model/description.hpp includes it).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace kanedyn {
struct Location;
}

namespace kanedyn::impulse {

enum class Method { nonminimal, minimal };

// "nonminimal" or "minimal".
const char* method_name(Method m);
// Every method's name, in the enum's order: the choices a front end offers.
std::vector<std::string> method_names();
// The method named `name`. Throws kanedyn::Error (at `where`) listing the choices for any other
// name: "impulse method 'fastest': expected 'nonminimal' or 'minimal'".
Method parse_method(std::string_view name);
Method parse_method(std::string_view name, const Location& where);

}  // namespace kanedyn::impulse
