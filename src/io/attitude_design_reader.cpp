// Stage: reading a gain-design file (docs/attitude.md, "Gain design"). Every error names the
// file, line and column, the key and what was expected.
#include "kanedyn/io/attitude_readers.hpp"

#include "kanedyn/attitude/design.hpp"

#include "kanedyn/io/yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <array>

namespace kanedyn::io {
namespace {

using namespace kanedyn::attitude;  // the reader builds attitude types throughout

class DesignReader {
 public:
  explicit DesignReader(std::string file) : file_(std::move(file)) {}

  DesignSpec load(const YAML::Node& root) {
    if (!root.IsMap())
      throw Error(Location{file_, 1, 1}, "a design file is a YAML map with 'kanedyn: 1' and 'design:'");
    io::check_keys(root, {"kanedyn", "name", "description", "design"}, "the design file", file_);
    if (!root["kanedyn"] || io::read_number(root["kanedyn"], "kanedyn (format version)", file_) != 1)
      throw Error(root["kanedyn"] ? at(root["kanedyn"]) : Location{file_, 1, 1},
                  "expected 'kanedyn: 1' (the format version) at the top of the design file");
    const YAML::Node& n = root["design"];
    if (!n || !n.IsMap())
      throw Error(Location{file_, 1, 1},
                  "missing 'design:' section (a map with principal_moments or largest_moment, disturbance, "
                  "torque_limit, settling_time)");
    io::check_keys(n,
                   {"principal_moments", "largest_moment", "disturbance", "torque_limit", "settling_time", "margin",
                    "damping", "filter_ratio", "rates", "settling", "pd"},
                   "the design section", file_);
    DesignSpec s;
    s.file = file_;
    if (root["name"]) s.name = read_free_text(root["name"], "the design's name", file_);
    if (n["principal_moments"] && n["largest_moment"])
      throw Error(at(n["largest_moment"]), "give either principal_moments [lo, hi] or largest_moment, not both");
    if (const YAML::Node& p = n["principal_moments"]) {
      if (!p.IsSequence() || p.size() != 2)
        throw Error(at(p), "principal_moments must be [lo, hi] (kg m^2, the range of the principal moments)");
      s.principal_moments = {positive(p[0], "principal_moments lo (kg m^2)"),
                             positive(p[1], "principal_moments hi (kg m^2)")};
      if (s.principal_moments[1] < s.principal_moments[0])
        throw Error(at(p), "principal_moments: lo must not exceed hi");
    } else if (const YAML::Node& l = n["largest_moment"]) {
      // A body's other moments may be far smaller (a rod): a decade below is the range looked at.
      const double hi = positive(l, "largest_moment (kg m^2)");
      s.principal_moments = {0.1 * hi, hi};
    } else {
      throw Error(at(n), "missing 'principal_moments: [lo, hi]' or 'largest_moment' (kg m^2) in the design section");
    }
    s.where["principal_moments"] = at(n["principal_moments"] ? n["principal_moments"] : n["largest_moment"]);
    s.disturbance = nonnegative(required(n, "disturbance"), "disturbance (N m, bound per axis)");
    s.torque_limit = positive(required(n, "torque_limit"), "torque_limit (N m per axis)");
    if (const YAML::Node& pd = n["pd"]) {
      io::check_keys(pd, {"kp", "kd", "a", "b"}, "pd (the PD part to keep)", file_);
      std::array<double, 4> v{};
      const char* names[] = {"kp", "kd", "a", "b"};
      for (int i = 0; i < 4; ++i) {
        if (!pd[names[i]])
          throw Error(at(pd), std::string("pd is missing gain '") + names[i] + "' (needs kp, kd, a, b)");
        v[static_cast<std::size_t>(i)] = positive(pd[names[i]], std::string("pd.") + names[i]);
      }
      s.pd = VelocityFreePd{v[0], v[1], v[2], v[3]};
      s.where["pd"] = at(pd);
      for (const char* key : {"damping", "filter_ratio"})
        if (n[key])
          throw Error(at(n[key]), std::string(key) + " shapes the recipe's PD part; it has no effect with 'pd'");
      if (n["settling_time"]) s.settling_time = positive(n["settling_time"], "settling_time (s)");
    } else {
      s.settling_time = positive(required(n, "settling_time"), "settling_time (s)");
    }
    if (n["margin"]) {
      s.margin = positive(n["margin"], "margin (largest moment / J_max)");
      if (!(s.margin < 1))
        throw Error(at(n["margin"]), "margin must be below 1 (largest moment / J_max), got " + n["margin"].Scalar());
    }
    if (n["damping"]) s.damping = positive(n["damping"], "damping (zeta of the PD part)");
    if (n["filter_ratio"]) s.filter_ratio = positive(n["filter_ratio"], "filter_ratio (a / omega_n)");
    if (n["rates"]) s.max_rate = nonnegative(n["rates"], "rates (rad/s, bound per axis of the initial rate)");
    if (const YAML::Node& st = n["settling"]) {
      io::check_keys(st, {"angle_deg", "rate"}, "settling", file_);
      if (st["angle_deg"]) s.settling.angle_deg = positive(st["angle_deg"], "settling.angle_deg");
      if (st["rate"]) s.settling.rate = positive(st["rate"], "settling.rate (rad/s)");
    }
    for (const char* key : {"disturbance", "torque_limit", "settling_time"})
      if (n[key]) s.where[key] = at(n[key]);
    return s;
  }

 private:
  std::string file_;

  Location at(const YAML::Node& n) const { return io::location_of(n, file_); }
  YAML::Node required(const YAML::Node& map, const char* key) {
    if (!map[key]) throw Error(at(map), "missing '" + std::string(key) + "' in the design section");
    return map[key];
  }
  double positive(const YAML::Node& n, const std::string& what) {
    const double v = io::read_number(n, what, file_);
    if (!(v > 0)) throw Error(at(n), what + " must be positive, got " + n.Scalar());
    return v;
  }
  double nonnegative(const YAML::Node& n, const std::string& what) {
    const double v = io::read_number(n, what, file_);
    if (!(v >= 0)) throw Error(at(n), what + " must not be negative, got " + n.Scalar());
    return v;
  }
};

}  // namespace

attitude::DesignSpec load_design_spec_from_string(const std::string& yaml, const std::string& name_for_errors) {
  attitude::DesignSpec result;
  read_document(yaml, name_for_errors,
                [&](const YAML::Node& root) { result = DesignReader(name_for_errors).load(root); });
  return result;
}

attitude::DesignSpec load_design_spec(const std::string& path) {
  return load_design_spec_from_string(read_text_file(path, "design file"), path);
}

}  // namespace kanedyn::io
