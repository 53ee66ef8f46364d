// The constraints: section of a model file (and the activated sets of impulse:): holonomic and
// nonholonomic constraints, as expressions or as statements about a point, and the dependent speeds.
#include "model_reader.hpp"

namespace kanedyn::io::detail {

model::ConstraintSet ModelReader::constraint_set(const YAML::Node& node, const std::string& what, bool is_base) {
  if (!node.IsMap()) throw Error(at(node), what + " must be a mapping with holonomic:, nonholonomic: and dependent:");
  check_keys(node, {"holonomic", "nonholonomic", "dependent"}, what, file_);
  model::ConstraintSet set;
  set.where = at(node);
  std::size_t offset_h = is_base ? 1 : d_.constraints.holonomic.size() + 1;
  std::size_t offset_n = is_base ? 1 : d_.constraints.nonholonomic.size() + 1;
  set.holonomic = constraint_list(node["holonomic"], "holonomic", kGeometry, offset_h);
  set.nonholonomic = constraint_list(node["nonholonomic"], "nonholonomic", kGeometry | mask(Kind::speed), offset_n);
  const std::size_t count = set.holonomic.size() + set.nonholonomic.size();
  const YAML::Node dep = node["dependent"];
  if (count > 0 && (!dep || !dep.IsSequence()))
    throw Error(at(node), what + ": list the " + std::to_string(count) +
                              " dependent speed(s) the constraints eliminate under 'dependent:'");
  if (dep) {
    if (!dep.IsSequence()) throw Error(at(dep), what + ": 'dependent:' must be a list of speed names");
    for (const auto& s : dep) {
      std::string name = speed_name(s, what + " dependent");
      if (std::find(set.dependent.begin(), set.dependent.end(), name) != set.dependent.end())
        throw Error(at(s), what + ": speed '" + name + "' is listed twice under 'dependent:'");
      if (!is_base && std::find(d_.constraints.dependent.begin(), d_.constraints.dependent.end(), name) !=
                          d_.constraints.dependent.end())
        throw Error(at(s), what + ": speed '" + name +
                               "' is already dependent before the activation; choose an independent speed");
      set.dependent.push_back(name);
    }
    if (set.dependent.size() != count)
      throw Error(at(dep), what + ": " + std::to_string(count) + " constraint(s) need exactly " +
                               std::to_string(count) + " dependent speed(s), got " +
                               std::to_string(set.dependent.size()));
  }
  return set;
}

std::vector<model::Constraint> ModelReader::constraint_list(const YAML::Node& node, const std::string& kind,
                                                            symbolic::KindMask allowed, std::size_t first_number) {
  std::vector<model::Constraint> out;
  if (!node) return out;
  if (!node.IsSequence()) throw Error(at(node), kind + " constraints must be a list of expressions or {name, expr}");
  const bool holonomic = kind == "holonomic";
  const char* statement_key = holonomic ? "position_zero" : "velocity_zero";
  for (std::size_t i = 0; i < node.size(); ++i) {
    model::Constraint c;
    c.name = kind + "[" + std::to_string(first_number + out.size()) + "]";
    const YAML::Node item = node[i];
    if (item.IsMap()) {
      check_keys(item, {"name", "expr", statement_key}, kind + " constraint", file_);
      if (!item["expr"] && !item[statement_key])
        throw Error(at(item), kind + " constraint needs 'expr:' or '" + statement_key + ":'");
      if (item["expr"] && item[statement_key])
        throw Error(at(item), kind + " constraint: give either 'expr:' or '" + statement_key + ":', not both");
      if (item["name"]) c.name = read_name(item["name"], NameRule::label, "constraint", file_);
      if (item[statement_key]) {
        statement_constraints(item[statement_key], c.name, item["name"].IsDefined(), kind, first_number, out);
        continue;
      }
    }
    c.expr = expression(item.IsMap() ? item["expr"] : item, allowed, kind + " constraint '" + c.name + "'");
    out.push_back(std::move(c));
  }
  return out;
}

// {point: P, body: B, along: direction or list of directions, frame: F}: one constraint per
// direction (the three axes of the inertial frame when `along:` is omitted), named `name` for one
// direction and name.1, name.2, ... for several (unnamed ones continue kind[k]).
void ModelReader::statement_constraints(const YAML::Node& node, const std::string& name, bool named,
                                        const std::string& kind, std::size_t first_number,
                                        std::vector<model::Constraint>& out) {
  const bool holonomic = kind == "holonomic";
  const std::string form = holonomic ? "{point: P, along: [x, y, z], frame: F}"
                                     : "{point: P, body: B, along: [x, y, z] or a list of directions, frame: F}";
  const std::string what = kind + " constraint '" + name + "'";
  if (!node.IsMap()) throw Error(at(node), what + " must be " + form);
  if (holonomic) check_keys(node, {"point", "along", "frame"}, what, file_);
  else check_keys(node, {"point", "body", "along", "frame"}, what, file_);
  required(node, "point", what, form);
  model::KinematicStatement st;
  st.where = at(node);
  st.point = point_name(node["point"], what + " point");
  if (node["body"]) st.body = body_name(node["body"], what + " body");
  const int p = d_.point_index(st.point);
  if (d_.points[static_cast<std::size_t>(p)].disc_contact && st.body.empty() && !holonomic)
    throw Error(at(node["point"]), what + ": '" + st.point +
                                       "' is a disc's contact point, which moves over the rim; name the disc's body "
                                       "(body: B) to constrain its material point there");
  std::vector<model::Vector> directions;
  const YAML::Node along = node["along"];
  if (!along) {
    for (int k = 0; k < 3; ++k) {
      model::Vector e;
      for (int i = 0; i < 3; ++i) e.components[i] = Expr{i == k ? 1 : 0, i == k ? "1" : "0", st.where};
      e.where = st.where;
      directions.push_back(std::move(e));
    }
  } else if (along.IsSequence() && along.size() > 0 && along[0].IsSequence()) {
    for (std::size_t k = 0; k < along.size(); ++k)
      directions.push_back(vector(along[k], node["frame"], kGeometry, what + " along"));
  } else {
    directions.push_back(vector(along, node["frame"], kGeometry, what + " along"));
  }
  for (std::size_t k = 0; k < directions.size(); ++k) {
    bool zero = true;
    for (const auto& e : directions[k].components) zero = zero && e.value.is_zero();
    if (zero) throw Error(directions[k].where, what + ": the direction 'along:' is zero; give one, e.g. [0, 1, 0]");
    model::Constraint c;
    if (directions.size() == 1) c.name = named ? name : kind + "[" + std::to_string(first_number + out.size()) + "]";
    else
      c.name =
          named ? name + "." + std::to_string(k + 1) : kind + "[" + std::to_string(first_number + out.size()) + "]";
    st.along = directions[k];
    c.expr.where = st.where;
    c.expr.text = (holonomic ? "position_zero of " : "velocity_zero of ") + st.point;
    c.statement = st;
    out.push_back(std::move(c));
  }
}

}  // namespace kanedyn::io::detail
