#include "kanedyn/io/linearize_report.hpp"

#include "kanedyn/io/escape.hpp"
#include "table_number.hpp"

#include "kanedyn/io/plot.hpp"

#include "json_matrix.hpp"

#include <cmath>
#include <iomanip>
#include <ostream>

namespace kanedyn::io {

using Eigen::Index;

using detail::matrix_json;

// Above this |u'| or kept rate the state is reported as not steady: a steady motion prepared from
// the file is steady to round-off of the accelerations (1e-12 and below in the examples).
constexpr double kSteady = 1e-9;

namespace {
nlohmann::json eigen_json(const Eigen::VectorXcd& ev) {
  nlohmann::json out = nlohmann::json::array();
  for (Index i = 0; i < ev.size(); ++i)
    out.push_back({{"re", ev[i].real()},
                   {"im", ev[i].imag()},
                   {"damping_ratio", linearize::damping_ratio(ev[i])},
                   {"frequency", std::abs(ev[i].imag())}});
  return out;
}

void print_matrix(std::ostream& os, const std::string& title, const Eigen::MatrixXd& m,
                  const std::vector<std::string>& rows, const std::vector<std::string>& cols) {
  os << title << "\n" << std::setw(12) << "";
  for (const auto& c : cols) os << std::setw(16) << c;
  os << "\n";
  for (Index i = 0; i < m.rows(); ++i) {
    os << std::setw(12) << rows[static_cast<std::size_t>(i)];
    for (Index j = 0; j < m.cols(); ++j)
      os << std::setw(16) << detail::table_number(m(i, j), 16, 9, detail::Notation::general);
    os << "\n";
  }
  os << "\n";
}
}  // namespace

void print_linearization(std::ostream& os, const std::string& model_name, const linearize::LinearModel& lm) {
  os << "linearization of " << model_name << "\n  states: ";
  for (const auto& s : lm.states) os << s << " ";
  if (!lm.dropped.empty()) {
    os << "\n  dropped (cyclic or decoupled): ";
    for (const auto& s : lm.dropped) os << s << " ";
  }
  os << "\n  steady: max |u'| = " << std::setprecision(3) << lm.acceleration_residual << ", largest kept rate "
     << lm.kept_rate_residual << " (" << lm.kept_rate_worst << ")"
     << (std::max(lm.acceleration_residual, lm.kept_rate_residual) > kSteady
             ? "\n  warning: the state is not steady; the linearization is the Jacobian there, its eigenvalues "
               "describe no motion"
             : "")
     << "\n\n";
  print_matrix(os, "A (x' = A x + B w)", lm.A, lm.states, lm.states);
  if (lm.B.cols() > 0) print_matrix(os, "B", lm.B, lm.states, lm.inputs);
  if (lm.second_order) {
    print_matrix(os, "M (M q'' + C q' + K q = F w)", lm.M, lm.coordinates, lm.coordinates);
    print_matrix(os, "C", lm.C, lm.coordinates, lm.coordinates);
    print_matrix(os, "K", lm.K, lm.coordinates, lm.coordinates);
    if (lm.F.cols() > 0) print_matrix(os, "F", lm.F, lm.coordinates, lm.inputs);
  }
  os << "eigenvalues" << std::setw(17) << "re" << std::setw(16) << "im" << std::setw(16) << "damping" << std::setw(16)
     << "freq (rad/s)\n";
  for (Index i = 0; i < lm.eigenvalues.size(); ++i) {
    const auto e = lm.eigenvalues[i];
    os << std::setw(12) << i + 1 << std::setw(16) << detail::table_number(e.real(), 16, 9, detail::Notation::general)
       << std::setw(16) << detail::table_number(e.imag(), 16, 9, detail::Notation::general) << std::setw(16)
       << std::setprecision(6) << linearize::damping_ratio(e) << std::setw(16) << std::abs(e.imag()) << "\n";
  }
}

nlohmann::json linearization_json(const std::string& model_name, const linearize::LinearModel& lm) {
  nlohmann::json j{{"model", model_name},
                   {"states", lm.states},
                   {"inputs", lm.inputs},
                   {"dropped", lm.dropped},
                   {"A", matrix_json(lm.A)},
                   {"B", matrix_json(lm.B)},
                   {"eigenvalues", eigen_json(lm.eigenvalues)},
                   {"steady",
                    {{"acceleration_residual", lm.acceleration_residual},
                     {"kept_rate_residual", lm.kept_rate_residual},
                     {"kept_rate_worst", lm.kept_rate_worst}}}};
  if (lm.second_order)
    j["second_order"] = {{"coordinates", lm.coordinates},
                         {"M", matrix_json(lm.M)},
                         {"C", matrix_json(lm.C)},
                         {"K", matrix_json(lm.K)},
                         {"F", matrix_json(lm.F)}};
  return j;
}

void write_linearization_csv(std::ostream& os, const linearize::LinearModel& lm) {
  os << std::setprecision(17) << "matrix,row,column,value\n";
  auto put = [&](const char* name, const Eigen::MatrixXd& m, const std::vector<std::string>& rows,
                 const std::vector<std::string>& cols) {
    for (Index i = 0; i < m.rows(); ++i)
      for (Index j = 0; j < m.cols(); ++j)
        os << name << "," << csv_field(rows[static_cast<std::size_t>(i)]) << ","
           << csv_field(cols[static_cast<std::size_t>(j)]) << "," << m(i, j) << "\n";
  };
  put("A", lm.A, lm.states, lm.states);
  put("B", lm.B, lm.states, lm.inputs);
  if (lm.second_order) {
    put("M", lm.M, lm.coordinates, lm.coordinates);
    put("C", lm.C, lm.coordinates, lm.coordinates);
    put("K", lm.K, lm.coordinates, lm.coordinates);
    put("F", lm.F, lm.coordinates, lm.inputs);
  }
  for (Index i = 0; i < lm.eigenvalues.size(); ++i)
    os << "eigenvalue_re," << i + 1 << ",," << lm.eigenvalues[i].real() << "\n"
       << "eigenvalue_im," << i + 1 << ",," << lm.eigenvalues[i].imag() << "\n";
}

void print_crossings(std::ostream& os, const linearize::VaryResult& r) {
  if (r.crossings.empty()) {
    os << "no real part crosses zero over " << r.name << " in [" << r.values.front() << ", " << r.values.back()
       << "]\n";
    return;
  }
  for (const auto& c : r.crossings)
    os << std::setprecision(11) << r.name << " = " << c.value << ": "
       << (c.frequency > 0 ? "a complex pair" : "a real eigenvalue") << " crosses the imaginary axis"
       << (c.frequency > 0 ? " at frequency " : "") << std::setprecision(6)
       << (c.frequency > 0 ? std::to_string(c.frequency) + " rad/s" : "") << " (unstable eigenvalues "
       << c.unstable_before << " -> " << c.unstable_after << ")\n";
}

nlohmann::json vary_json(const std::string& model_name, const linearize::VaryResult& r) {
  nlohmann::json points = nlohmann::json::array(), crossings = nlohmann::json::array();
  for (std::size_t i = 0; i < r.values.size(); ++i)
    points.push_back({{"value", r.values[i]}, {"eigenvalues", eigen_json(r.models[i].eigenvalues)}});
  for (const auto& c : r.crossings)
    crossings.push_back({{"value", c.value},
                         {"frequency", c.frequency},
                         {"unstable_before", c.unstable_before},
                         {"unstable_after", c.unstable_after}});
  return {{"model", model_name},
          {"variable", r.name},
          {"states", r.models.empty() ? std::vector<std::string>{} : r.models.front().states},
          {"points", points},
          {"crossings", crossings}};
}

void write_vary_csv(std::ostream& os, const linearize::VaryResult& r) {
  os << std::setprecision(17) << csv_field(r.name);
  const Index n = r.models.empty() ? 0 : r.models.front().eigenvalues.size();
  for (Index k = 0; k < n; ++k) os << ",re" << k + 1 << ",im" << k + 1;
  os << "\n";
  for (std::size_t i = 0; i < r.values.size(); ++i) {
    os << r.values[i];
    for (Index k = 0; k < n; ++k)
      os << "," << r.models[i].eigenvalues[k].real() << "," << r.models[i].eigenvalues[k].imag();
    os << "\n";
  }
}

void plot_eigenvalues(const std::string& output, const std::string& model_name, const linearize::VaryResult& r) {
  // Eigenvalues are not tracked from one value to the next, so each panel is one point cloud.
  Series re{"eigenvalues", {}, {}}, im = re;
  for (std::size_t i = 0; i < r.values.size(); ++i)
    for (Index k = 0; k < r.models[i].eigenvalues.size(); ++k) {
      re.x.push_back(r.values[i]), re.y.push_back(r.models[i].eigenvalues[k].real());
      im.x.push_back(r.values[i]), im.y.push_back(r.models[i].eigenvalues[k].imag());
    }
  Series zero{"Re = 0 (bisection)", {}, {}};
  for (const auto& c : r.crossings) zero.x.push_back(c.value), zero.y.push_back(0);
  Panel real{"real parts", r.name, "Re(lambda), 1/s", {re}, PlotStyle::points};
  if (!zero.x.empty()) real.series.push_back(std::move(zero));
  Figure fig;
  fig.title = model_name;
  fig.panels = {real, Panel{"imaginary parts", r.name, "Im(lambda), rad/s", {im}, PlotStyle::points}};
  fig.columns = 1;
  write_plot(fig, output);
}

}  // namespace kanedyn::io
