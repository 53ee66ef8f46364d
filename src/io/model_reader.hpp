// Internal to the model loader (not installed): the reader of one model file. Its members are
// defined by stage: yaml_primitives.cpp (expressions, vectors, names, numbers), one
// <section>_section.cpp per section of the file (parameters, coordinates, speeds, definitions,
// frames, points, particles, bodies, constraints, state, impulse, loads, simulate, linearize), and
// model_loader.cpp (the order of the sections).
#pragma once

#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/io/yaml.hpp"
#include "kanedyn/symbolic/number_text.hpp"
#include "kanedyn/symbolic/parse.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace kanedyn::io::detail {

using model::Description;
using model::Expr;
using symbolic::Kind;
using symbolic::mask;

// What an expression of each role may depend on.
constexpr symbolic::KindMask kGeometry =
    mask(Kind::coordinate) | mask(Kind::time) | mask(Kind::parameter) | mask(Kind::definition) | mask(Kind::constant);
constexpr symbolic::KindMask kConstant = mask(Kind::parameter) | mask(Kind::definition) | mask(Kind::constant);
inline const std::string kDiscContactForm =
    "{center: P, axis: [x, y, z], frame: F, radius: r, normal: [x, y, z]} (the disc's centre, its axis fixed in F, "
    "the plane's normal in the inertial frame pointing away from the plane)";

// True for a scalar that is a plain number (strtod reads all of it), and for anything that is not a
// scalar (read_number then says what is wrong); false for an expression.
inline bool is_number(const YAML::Node& node) {
  if (!node.IsScalar()) return true;
  const std::string& text = node.Scalar();
  char* end = nullptr;
  symbolic::strtod_c(text.c_str(), &end);
  return !text.empty() && *end == '\0';
}

class ModelReader {
 public:
  ModelReader(std::string file, const Overrides& overrides);
  Description load(const YAML::Node& root);

 private:
  std::string file_;
  Description d_;                                                 // filled section by section
  std::vector<std::tuple<std::string, double, bool>> overrides_;  // name, value, used

  // ---- primitives (yaml_primitives.cpp) ----
  Location at(const YAML::Node& n) const { return location_of(n, file_); }
  // The --set value for `name` (marking it used), or nullptr.
  const double* override_for(const std::string& name);
  Expr expression(const YAML::Node& node, symbolic::KindMask allowed, const std::string& what);
  model::Vector vector(const YAML::Node& node, const YAML::Node& frame, symbolic::KindMask allowed,
                       const std::string& what);
  std::array<double, 3> unit_axis(const YAML::Node& node, const std::string& what);
  // The name in `node`, which must be one of `names`; otherwise an error with the nearest one.
  std::string known_name(const YAML::Node& node, const std::vector<std::string>& names, const std::string& kind,
                         const std::string& what);
  template <typename Item>
  static std::vector<std::string> names_of(const std::vector<Item>& items) {
    std::vector<std::string> names;
    for (const auto& item : items) names.push_back(item.name);
    return names;
  }
  std::string frame_name(const YAML::Node& node, const std::string& what) {
    return known_name(node, names_of(d_.frames), "frame", what);
  }
  std::string point_name(const YAML::Node& node, const std::string& what) {
    return known_name(node, names_of(d_.points), "point", what);
  }
  std::string speed_name(const YAML::Node& node, const std::string& what) {
    return known_name(node, d_.speed_names, "speed", what);
  }
  std::string body_name(const YAML::Node& node, const std::string& what) {
    return known_name(node, names_of(d_.bodies), "body", what);
  }
  void add_symbol(const YAML::Node& where, const std::string& name, const GiNaC::ex& value, Kind kind, int index = -1);
  // The value of a constant expression at the parameter values.
  double value_of(const Expr& e);
  // The text of a scalar, with its value when it is an expression ("e = 1.5"; "1.5" as it is).
  static std::string value_text(const YAML::Node& node, double value);
  void required(const YAML::Node& map, const char* key, const std::string& what, const std::string& form);
  std::string reference(const YAML::Node& node, const std::string& what, const std::string& kind) const;
  void check_nonzero_normal(const YAML::Node& node, const model::Vector& normal, const std::string& what) const;
  std::vector<std::size_t> topological(const std::vector<std::string>& names, const std::vector<std::string>& deps,
                                       const std::vector<Location>& where, const std::string& kind,
                                       const std::vector<std::string>& known_before);
  Expr mass(const YAML::Node& node, const std::string& what);

  // ---- parameters: (parameters_section.cpp) ----
  void parameters(const YAML::Node& node);

  // ---- coordinates: (coordinates_section.cpp) ----
  void coordinates(const YAML::Node& node);

  // ---- speeds: and kinematics: (speeds_section.cpp) ----
  void add_speed(const YAML::Node& where, const std::string& name);
  void speed_names(const YAML::Node& root);
  void speed_definitions(const YAML::Node& root);
  static bool has_body_node(const YAML::Node& root, const std::string& name);

  // ---- definitions: (definitions_section.cpp) ----
  void definitions(const YAML::Node& node);
  void check_expanded_size(const YAML::Node& node, const std::string& name, const GiNaC::ex& value) const;

  // ---- frames: (frames_section.cpp) ----
  void frames(const YAML::Node& node);
  model::Rotation rotation(const YAML::Node& node, const std::string& what);

  // ---- points: (points_section.cpp) ----
  void points(const YAML::Node& node);
  model::DiscContact disc_contact(const YAML::Node& node, const std::string& what);

  // ---- particles: (particles_section.cpp) ----
  void particles(const YAML::Node& node);

  // ---- bodies: (bodies_section.cpp) ----
  void bodies(const YAML::Node& node);
  void inertia(const YAML::Node& node, model::Body& b, const std::string& what);

  // ---- constraints: (constraints_section.cpp) ----
  model::ConstraintSet constraint_set(const YAML::Node& node, const std::string& what, bool is_base);
  std::vector<model::Constraint> constraint_list(const YAML::Node& node, const std::string& kind,
                                                 symbolic::KindMask allowed, std::size_t first_number);
  void statement_constraints(const YAML::Node& node, const std::string& name, bool named, const std::string& kind,
                             std::size_t first_number, std::vector<model::Constraint>& out);

  // ---- state: (state_section.cpp) ----
  void state(const YAML::Node& node);
  // A state value given as an expression (y3: L1*sin(q1)): its value at the parameters and the
  // state coordinates known so far (`known`); `solved` are found later by the Newton solve. The
  // expression itself into *expr when given.
  double state_value(const YAML::Node& node, const std::string& what, const std::map<std::string, double>& known,
                     const std::vector<std::string>& solved, Expr* expr = nullptr);

  // ---- linearize: (linearize_section.cpp) ----
  void linearize(const YAML::Node& node);

  // ---- impulse: (impulse_section.cpp) ----
  void impulse(const YAML::Node& node);

  // ---- loads: (loads_section.cpp) ----
  void loads(const YAML::Node& node);

  // ---- simulate: (simulate_section.cpp) ----
  void simulate(const YAML::Node& node);
  void integrator(const YAML::Node& in, model::SimulateSpec& s);
  std::string fixed_point();
  model::Contact contact(const YAML::Node& v, std::size_t i);
  model::Event event(const YAML::Node& v, std::size_t i, const YAML::Node& all);
};

}  // namespace kanedyn::io::detail
