// YAML primitives of the model reader: located expressions, vectors, unit axes, known names and
// references, symbols, constant values and masses, nonzero normals, and the order of items that
// refer to each other. (The public building blocks shared with other readers are in
// yaml.cpp.)
#include "model_reader.hpp"

#include "kanedyn/io/yaml.hpp"
#include "kanedyn/model/validate.hpp"
#include "kanedyn/suggest.hpp"
#include "kanedyn/symbolic/guard.hpp"
#include "kanedyn/symbolic/number_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

namespace kanedyn::io::detail {

const double* ModelReader::override_for(const std::string& name) {
  for (auto& [n, v, used] : overrides_)
    if (n == name) {
      used = true;
      return &v;
    }
  return nullptr;
}

Expr ModelReader::expression(const YAML::Node& node, symbolic::KindMask allowed, const std::string& what) {
  if (!node || !node.IsScalar()) throw Error(at(node), what + " must be an expression (a string or a number)");
  symbolic::ParseContext ctx{&d_.symbols, at(node), allowed, what};
  // A quoted scalar's mark is at the quote; the expression starts one column later.
  if (node.Tag() == "!") ctx.where.column += 1;
  GiNaC::ex value;
  try {
    value = symbolic::parse(node.Scalar(), ctx);
  } catch (const Error& error) {
    // "atan2(q2, 1)" unquoted inside [...] or {...}: YAML split it at the comma.
    const std::string& s = node.Scalar();
    if (std::count(s.begin(), s.end(), '(') > std::count(s.begin(), s.end(), ')'))
      throw Error(error.where(), error.message() + comma_hint(s));
    throw;
  }
  Expr e{value, node.Scalar(), at(node)};
  // Definitions are inlined, so check what they brought in too.
  auto forbid = [&](const std::vector<GiNaC::symbol>& syms, Kind kind, const std::vector<std::string>& names) {
    if (allowed & mask(kind)) return;
    for (std::size_t i = 0; i < syms.size(); ++i)
      if (e.value.has(syms[i]))
        throw Error(e.where, what + " may not depend on " + symbolic::kind_name(kind) + " '" + names[i] +
                                 "' (it enters through a definition) in \"" + e.text + "\"");
  };
  forbid(d_.speeds, Kind::speed, d_.speed_names);
  std::vector<std::string> rate_names;
  for (const auto& n : d_.coordinate_names) rate_names.push_back(n + "'");
  forbid(d_.rates, Kind::rate, rate_names);
  forbid(d_.coordinates, Kind::coordinate, d_.coordinate_names);
  if (!(allowed & mask(Kind::time)) && e.value.has(d_.time))
    throw Error(e.where, what + " may not depend on time 't' in \"" + e.text + "\"");
  return e;
}

model::Vector ModelReader::vector(const YAML::Node& node, const YAML::Node& frame, symbolic::KindMask allowed,
                                  const std::string& what) {
  if (!node || !node.IsSequence() || node.size() != 3) {
    if (node && node.IsSequence())  // more than 3 items: maybe an expression split at its comma
      for (const auto& item : node)
        if (item.IsScalar() && std::count(item.Scalar().begin(), item.Scalar().end(), '(') >
                                   std::count(item.Scalar().begin(), item.Scalar().end(), ')'))
          throw Error(at(item),
                      what + " has " + std::to_string(node.size()) + " components" + comma_hint(item.Scalar()));
    throw Error(at(node), what + " must be a list of 3 components [x, y, z]");
  }
  model::Vector v;
  for (std::size_t i = 0; i < 3; ++i)
    v.components[i] = expression(node[i], allowed, what + " component " + std::to_string(i + 1));
  v.where = at(node);
  if (frame) v.frame = frame_name(frame, what);
  return v;
}

std::array<double, 3> ModelReader::unit_axis(const YAML::Node& node, const std::string& what) {
  if (!node || !node.IsSequence() || node.size() != 3)
    throw Error(at(node), what + " must be a list of 3 numbers [x, y, z]");
  std::array<double, 3> a{};
  for (std::size_t i = 0; i < 3; ++i) a[i] = read_number(node[i], what, file_);
  // Scaled by the largest component first: the squared norm of [1e200, 1e200, 0] overflows, and
  // dividing by it made the axis zero.
  const double largest = std::max({std::fabs(a[0]), std::fabs(a[1]), std::fabs(a[2])});
  const double norm = largest * std::sqrt(largest > 0 ? std::pow(a[0] / largest, 2) + std::pow(a[1] / largest, 2) +
                                                            std::pow(a[2] / largest, 2)
                                                      : 0.0);
  if (!(norm >= 1e-12)) throw Error(at(node), what + " must not be the zero vector");
  for (double& c : a) c /= norm;
  return a;
}

std::string ModelReader::known_name(const YAML::Node& node, const std::vector<std::string>& names,
                                    const std::string& kind, const std::string& what) {
  return kanedyn::known_name(node.as<std::string>(), names, kind, what, at(node));
}

void ModelReader::add_symbol(const YAML::Node& where, const std::string& name, const GiNaC::ex& value, Kind kind,
                             int index) {
  // Every parameter, coordinate, speed and definition is declared here; a rate is its coordinate's
  // name and a quote, checked with the coordinate.
  if (kind != Kind::rate) check_name(name, NameRule::identifier, symbolic::kind_name(kind), at(where));
  try {
    d_.symbols.add(name, value, kind, index);
  } catch (const Error& e) {
    throw Error(at(where), e.message());
  }
}

double ModelReader::value_of(const Expr& e) {
  GiNaC::exmap values;
  for (std::size_t i = 0; i < d_.parameters.size(); ++i) values[d_.parameters[i]] = d_.parameter_values[i];
  const double v = symbolic::number_at(e.value, values, e.where, "\"" + e.text + "\"");
  if (std::isnan(v)) throw Error(e.where, "\"" + e.text + "\" must evaluate to a number");
  return v;
}

std::string ModelReader::value_text(const YAML::Node& node, double value) {
  const std::string& text = node.Scalar();
  char* end = nullptr;
  symbolic::strtod_c(text.c_str(), &end);
  if (!text.empty() && *end == '\0') return text;
  std::ostringstream os;
  os << text << " = " << value;
  return os.str();
}

void ModelReader::required(const YAML::Node& map, const char* key, const std::string& what, const std::string& form) {
  if (!map[key]) throw Error(at(map), what + " needs '" + key + ":' (expected " + form + ")");
}

// The name of another frame or point: a non-empty scalar (an empty one would read as "no parent").
std::string ModelReader::reference(const YAML::Node& node, const std::string& what, const std::string& kind) const {
  if (!node.IsScalar() || node.Scalar().empty())
    throw Error(at(node), what + " must name a " + kind + ", got an empty value");
  return node.Scalar();
}

// A normal that is identically zero has no direction to normalise (the impulse solver divides by
// its length): refuse it here, where its line is known.
void ModelReader::check_nonzero_normal(const YAML::Node& node, const model::Vector& normal,
                                       const std::string& what) const {
  for (const auto& c : normal.components)
    if (!c.value.is_zero()) return;
  throw Error(at(node), what + ": the normal is zero; give its direction, e.g. [0, 1, 0]");
}

// Order in which items can be built so that each one's dependency comes first; reports unknown
// names and cycles. (Indices only: yaml-cpp nodes must never be assigned, which rewrites them.)
std::vector<std::size_t> ModelReader::topological(const std::vector<std::string>& names,
                                                  const std::vector<std::string>& deps,
                                                  const std::vector<Location>& where, const std::string& kind,
                                                  const std::vector<std::string>& known_before) {
  std::vector<std::size_t> order;
  std::set<std::string> placed(known_before.begin(), known_before.end());
  std::vector<bool> done(names.size(), false);
  std::vector<std::string> all = known_before;
  all.insert(all.end(), names.begin(), names.end());
  while (order.size() < names.size()) {
    bool progress = false;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (done[i] || !(deps[i].empty() || placed.count(deps[i]))) continue;
      done[i] = true;
      placed.insert(names[i]);
      order.push_back(i);
      progress = true;
    }
    if (progress) continue;
    std::size_t i = 0;
    while (done[i]) ++i;
    if (std::find(all.begin(), all.end(), deps[i]) == all.end())
      throw Error(where[i], kind + " '" + names[i] + "' refers to unknown " + kind + " '" + deps[i] + "'" +
                                did_you_mean(deps[i], all));
    throw Error(where[i], kind + " '" + names[i] + "' is part of a cycle of " + kind + "s (through '" + deps[i] + "')");
  }
  return order;
}

Expr ModelReader::mass(const YAML::Node& node, const std::string& what) {
  Expr e = expression(node, kConstant, what);
  GiNaC::exmap values;
  for (std::size_t i = 0; i < d_.parameters.size(); ++i) values[d_.parameters[i]] = d_.parameter_values[i];
  const double x = symbolic::number_at(e.value, values, e.where, what);
  if (std::isnan(x)) throw Error(e.where, what + " must evaluate to a number");
  if (const std::string problem = model::mass_problem(x); !problem.empty())
    throw Error(e.where, what + problem + ", got " + std::to_string(x) + " (\"" + e.text + "\")");
  return e;
}

}  // namespace kanedyn::io::detail
