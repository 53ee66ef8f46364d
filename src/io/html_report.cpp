#include "kanedyn/io/html_report.hpp"

#include "kanedyn/attitude/closed_loop.hpp"
#include "kanedyn/attitude/controllers.hpp"
#include "kanedyn/attitude/quaternion.hpp"
#include "kanedyn/io/escape.hpp"
#include "kanedyn/io/view_poses.hpp"
#include "kanedyn/model/description.hpp"
#include "view_template.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>

namespace kanedyn::io {

using nlohmann::json;

namespace {
// Per-sample poses of every point and body from the compiled kinematics.
struct Poses {
  std::vector<double> t;
  std::vector<std::vector<double>> points;  // per point: 3n
  std::vector<std::vector<double>> R_NB;    // per body: 9n, row-major
  std::vector<double> first_outputs;        // pose tape outputs at the first sample (contacts)
};

class PoseSampler {
 public:
  explicit PoseSampler(const CompiledModel& m)
      : system_(m.system()), poses_(compile_view_poses(m)), ws_(system_), slots_(poses_.tape.make_slots()) {
    out_.points.resize(system_.points().size());
    out_.R_NB.resize(system_.bodies().size());
  }
  const ViewPoses& view_poses() const { return poses_; }

  void add(double t, const Eigen::VectorXd& q, const kane::State& base) {
    kane::State s = base;
    s.t = t;
    s.q = q;
    kane::evaluate_kinematics(system_, ws_, s);  // loads ws_.inputs too
    evaluate_view_poses(poses_, ws_, slots_, pose_out_);
    if (out_.t.empty()) out_.first_outputs = pose_out_;
    out_.t.push_back(t);
    for (std::size_t k = 0; k < out_.points.size(); ++k)
      out_.points[k].insert(out_.points[k].end(), pose_out_.begin() + 3 * k, pose_out_.begin() + 3 * k + 3);
    for (std::size_t b = 0; b < out_.R_NB.size(); ++b) {
      const std::size_t at = system_.bodies()[b].R_NB;  // column-major in the tape
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) out_.R_NB[b].push_back(ws_.kin[static_cast<Eigen::Index>(at + 3 * j + i)]);
    }
  }
  // Drops the last sample (a repeated time is replaced by its later sample).
  void drop_last() {
    out_.t.pop_back();
    for (auto& p : out_.points) p.resize(p.size() - 3);
    for (auto& R : out_.R_NB) R.resize(R.size() - 9);
  }
  const Poses& poses() const { return out_; }
  kane::KinematicsWorkspace& workspace() { return ws_; }

 private:
  const kane::System& system_;
  ViewPoses poses_;
  kane::KinematicsWorkspace ws_;
  std::vector<double> slots_, pose_out_;
  Poses out_;
};

// Largest distance of any point from the first point over the run: the scale of display sizes.
double extent(const Poses& p) {
  double e = 0;
  for (const auto& x : p.points)
    for (std::size_t i = 0; i + 2 < x.size(); i += 3)
      e = std::max(e, std::hypot(x[i] - p.points[0][0], x[i + 1] - p.points[0][1], x[i + 2] - p.points[0][2]));
  return e > 0 ? e : 1.0;
}

// In the N x-y plane throughout: every z equal to the first point's first z, every rotation about z.
bool planar(const Poses& p, double scale) {
  const double tol = 1e-9 * scale;  // rounding of positions built from rotations of O(scale) vectors
  for (const auto& x : p.points)
    for (std::size_t i = 2; i < x.size(); i += 3)
      if (std::abs(x[i] - p.points[0][2]) > tol) return false;
  for (const auto& R : p.R_NB)
    for (std::size_t i = 0; i < R.size(); i += 9)
      if (std::abs(R[i + 2]) > 1e-9 || std::abs(R[i + 5]) > 1e-9 || std::abs(R[i + 6]) > 1e-9 ||
          std::abs(R[i + 7]) > 1e-9)
        return false;  // 1e-9: rounding of unit-vector components
  return true;
}

// FORMAT.md `model` and `frames` of the sampled poses.
json model_and_frames(const CompiledModel& m, PoseSampler& sampler, json& doc) {
  const model::Description& d = m.description();
  const kane::System& sys = m.system();
  const Poses& p = sampler.poses();
  const double scale = extent(p);
  const bool is_planar = planar(p, scale);
  json points = json::array();
  for (std::size_t k = 0; k < d.points.size(); ++k) {
    json pj = {{"name", d.points[k].name}};
    if (!d.points[k].from.empty()) pj["from"] = d.points[k].from;
    if (sampler.view_poses().fixed[k]) pj["fixed"] = true;
    for (std::size_t i = 0; i < sys.particles().size(); ++i)
      if (sys.particles()[i].point == k)
        // The display radius: 2 % of the model's extent (FORMAT.md leaves it to the writer).
        pj["particle"] = {{"mass", sampler.workspace().kin[static_cast<Eigen::Index>(sys.particles()[i].mass)]},
                          {"radius", 0.02 * scale}};
    points.push_back(pj);
  }
  json bodies = json::array();
  for (std::size_t b = 0; b < d.bodies.size(); ++b) {
    const auto& layout = sys.bodies()[b];
    const Eigen::VectorXd& kin = sampler.workspace().kin;
    const double mass = kin[static_cast<Eigen::Index>(layout.mass)];
    const auto I = [&](int i) { return kin[static_cast<Eigen::Index>(layout.inertia + 4 * i)]; };  // diagonal
    // Inertia-equivalent box (FORMAT.md): a = sqrt(6 (Iyy + Izz - Ixx) / m), cyclically.
    json size = json::array();
    for (int i = 0; i < 3; ++i)
      size.push_back(std::sqrt(std::max(0.0, 6 * (I((i + 1) % 3) + I((i + 2) % 3) - I(i)) / mass)));
    bodies.push_back({{"name", d.bodies[b].name}, {"center", d.bodies[b].mass_center}, {"size", size}});
  }
  json contacts = json::array();
  if (d.simulate)
    for (std::size_t c = 0; c < d.simulate->contacts.size(); ++c) {
      const model::Contact& contact = d.simulate->contacts[c];
      const auto& out = p.first_outputs;
      Eigen::Vector3d n(out[sampler.view_poses().contact_normal[c]], out[sampler.view_poses().contact_normal[c] + 1],
                        out[sampler.view_poses().contact_normal[c] + 2]);
      if (n.norm() == 0) continue;
      n.normalize();
      // The plane the gap is measured from, taking the gap as the distance along the unit normal:
      // A's position at the first sample moved back by its gap.
      const std::size_t a = static_cast<std::size_t>(d.point_index(contact.point_a));
      const Eigen::Vector3d on =
          Eigen::Vector3d(out[3 * a], out[3 * a + 1], out[3 * a + 2]) - out[sampler.view_poses().contact_gap[c]] * n;
      contacts.push_back({{"name", contact.name},
                          {"point", contact.point_a},
                          {"plane", {{"point", {on[0], on[1], on[2]}}, {"normal", {n[0], n[1], n[2]}}}}});
    }
  json view = {{"planar", is_planar}};
  doc["model"] = {{"name", d.name}, {"view", view}, {"points", points}, {"bodies", bodies}, {"contacts", contacts}};
  json fp = json::object();
  for (std::size_t k = 0; k < d.points.size(); ++k) fp[d.points[k].name] = p.points[k];
  json fb = json::object();
  for (std::size_t b = 0; b < d.bodies.size(); ++b) fb[d.bodies[b].name] = {{"R_NB", p.R_NB[b]}};
  doc["frames"] = {{"t", p.t}, {"points", fp}, {"bodies", fb}};
  return doc;
}

json vec3(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }
}  // namespace

json simulate_view(const CompiledModel& m, const dynamics::Result& r, const std::vector<std::string>& signals) {
  const model::Description& d = m.description();
  PoseSampler sampler(m);
  const kane::State base = kane::make_state(m.system());
  std::vector<const dynamics::Sample*> kept;
  for (const auto& s : r.samples) {
    if (!kept.empty() && s.t <= kept.back()->t) {
      sampler.drop_last();
      kept.pop_back();
    }
    sampler.add(s.t, s.q, base);
    kept.push_back(&s);
  }
  json doc = {{"format", "kanedyn-view"}, {"version", 1}, {"kind", "simulate"}, {"title", d.name}};
  model_and_frames(m, sampler, doc);

  json sig = json::object(), units = json::object();
  const auto series = [&](const std::string& name, auto value) {
    std::vector<double> v;
    for (const auto* s : kept) v.push_back(value(*s));
    sig[name] = v;
  };
  for (std::size_t i = 0; i < d.coordinate_names.size(); ++i)
    series(d.coordinate_names[i], [i](const dynamics::Sample& s) { return s.q[static_cast<Eigen::Index>(i)]; });
  for (std::size_t i = 0; i < d.speed_names.size(); ++i)
    series(d.speed_names[i], [i](const dynamics::Sample& s) { return s.u[static_cast<Eigen::Index>(i)]; });
  series("energy", [](const dynamics::Sample& s) { return s.energy; });
  series("residual_position", [](const dynamics::Sample& s) { return s.residual.position; });
  series("residual_velocity", [](const dynamics::Sample& s) { return s.residual.velocity; });
  series("constraint_residual", [](const dynamics::Sample& s) { return s.residual.max(); });
  units["energy"] = "J";
  units["constraint_residual"] = "max(|f|, |C u + c|)";
  doc["signals"] = sig;
  doc["signal_units"] = units;
  json plotted = json::array();
  for (const auto& s : signals.empty() ? d.coordinate_names : signals) {
    if (!sig.contains(s)) throw Error("--signals: no signal '" + s + "' (a column of --csv)");
    plotted.push_back(s);
  }
  doc["plot_signals"] = plotted;

  json events = json::array();
  const double t_end = sampler.poses().t.back();
  for (const auto& e : r.events) {
    json ej = {{"t", std::min(e.time, t_end)}, {"name", e.name}, {"kind", e.kind}};
    if (d.simulate)
      for (const auto& c : d.simulate->contacts)
        if (c.name == e.name) ej["point"] = c.point_a;
    events.push_back(ej);
  }
  doc["events"] = events;
  return doc;
}

json impulse_view(const CompiledModel& m, const kane::State& state, const impulse::Problem& problem,
                  const impulse::Result& r) {
  const model::Description& d = m.description();
  const kane::System& sys = m.system();
  PoseSampler sampler(m);
  sampler.add(state.t, state.q, state);
  json doc = {{"format", "kanedyn-view"}, {"version", 1}, {"kind", "impulse"}, {"title", d.name + " (impulse)"}};
  model_and_frames(m, sampler, doc);

  const kane::KinematicsWorkspace& kin = sampler.workspace();  // evaluated at `state`
  json velocities = json::object();
  for (std::size_t k = 0; k < d.points.size(); ++k) {
    const auto J = kane::J(sys, kin, k);
    const auto v_t = kane::v_t(sys, kin, k);
    velocities[d.points[k].name] = {{"before", vec3(J * r.u_before + v_t)}, {"after", vec3(J * r.u_after + v_t)}};
  }
  json impulses = json::array();
  for (std::size_t i = 0; i < problem.impacts().size(); ++i) {
    const auto& pair = problem.impacts()[i];
    const auto c = static_cast<Eigen::Index>(i);
    impulses.push_back({{"name", pair.name},
                        {"point", d.points[pair.point_a].name},
                        {"P_N", vec3(r.impulses[c] * r.n_N.col(c))}});  // A receives +lambda n
  }
  json speeds = json::array();
  for (std::size_t i = 0; i < d.speed_names.size(); ++i)
    speeds.push_back({{"name", d.speed_names[i]},
                      {"before", r.u_before[static_cast<Eigen::Index>(i)]},
                      {"after", r.u_after[static_cast<Eigen::Index>(i)]}});
  doc["impulse"] = {{"velocities", velocities},
                    {"impulses", impulses},
                    {"speeds", speeds},
                    {"energy", {{"before", r.kinetic_energy_before}, {"after", r.kinetic_energy_after}}}};
  return doc;
}

json attitude_view(const attitude::Scenario& sc, const std::vector<attitude::Study>& studies,
                   const attitude::MonteCarloSpec* spec, const std::vector<MonteCarloReport>* monte_carlo) {
  if (studies.empty()) throw Error(Location{sc.file}, "the attitude page needs at least one controller");
  // The samples shown: a repeated time keeps its last sample, so that t increases strictly.
  std::vector<double> t;
  std::vector<std::size_t> kept;
  const auto& first = studies.front().run.samples;
  for (std::size_t k = 0; k < first.size(); ++k) {
    if (!kept.empty() && first[k].t <= t.back()) {
      t.pop_back();
      kept.pop_back();
    }
    t.push_back(first[k].t);
    kept.push_back(k);
  }
  json controllers = json::array(), events = json::array();
  for (const auto& st : studies) {
    const auto& samples = st.run.samples;
    if (samples.size() != first.size())
      throw Error(Location{sc.file}, "the controllers' runs have different output times");
    std::vector<double> q_NB, torque_N, error, V;
    for (const std::size_t k : kept) {
      if (samples[k].t != first[k].t)
        throw Error(Location{sc.file}, "the controllers' runs have different output times");
      if (st.lyapunov) V.push_back(st.lyapunov->V[k]);
      const attitude::Quaternion q = attitude::quaternion_of(samples[k].s);
      q_NB.insert(q_NB.end(), {q.eta, q.eps[0], q.eps[1], q.eps[2]});
      const Eigen::Vector3d u_N = attitude::rotation_matrix(q) * samples[k].u_B;
      torque_N.insert(torque_N.end(), {u_N[0], u_N[1], u_N[2]});
      error.push_back(attitude::principal_angle(q));  // the target is N: the error is q_NB itself
    }
    json c = {{"name", st.name}, {"q_NB", q_NB}, {"torque_N", torque_N}, {"error", error}};
    c["V"] = st.lyapunov ? json(V) : json(nullptr);  // null: the law has no Lyapunov function
    controllers.push_back(c);
    if (st.metrics.settling_time && *st.metrics.settling_time <= t.back())
      events.push_back({{"t", *st.metrics.settling_time}, {"name", st.name + " settles"}, {"kind", "settle"}});
  }
  // Inertia-equivalent box of J_B's principal moments. The scenario has no mass: the box is drawn
  // for the mass that makes its longest edge 1 m (only its proportions carry information).
  const Eigen::Vector3d J = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(sc.plant.body.J_B).eigenvalues();
  Eigen::Vector3d size;
  for (int i = 0; i < 3; ++i) size[i] = std::sqrt(std::max(0.0, 6 * (J[(i + 1) % 3] + J[(i + 2) % 3] - J[i])));
  size /= size.maxCoeff();
  json att = {{"body", {{"size", {size[0], size[1], size[2]}}}},
              {"target", {{"R_NT", {1, 0, 0, 0, 1, 0, 0, 0, 1}}}},
              {"controllers", controllers}};
  if (monte_carlo) {
    // The scatter's J_max line: the smallest inertia bound of the controllers that have one.
    std::optional<double> J_max;
    json runs = json::array();
    for (const auto& r : *monte_carlo) {
      if (const auto bound = attitude::inertia_bound_formula(r.law)) J_max = std::min(J_max.value_or(*bound), *bound);
      for (const auto& s : r.samples)
        runs.push_back({{"controller", r.name},
                        {"J_principal_max", s.lambda_max},
                        {"settling_time", s.metrics.settling_time ? json(*s.metrics.settling_time) : json(nullptr)}});
    }
    att["monte_carlo"] = {{"J_max", J_max.value_or(spec ? spec->principal_moments[1] : 0.0)}, {"runs", runs}};
  }
  return {{"format", "kanedyn-view"}, {"version", 1},
          {"kind", "attitude"},       {"title", sc.name},
          {"model", json::object()},  {"frames", {{"t", t}, {"points", json::object()}, {"bodies", json::object()}}},
          {"events", events},         {"attitude", att}};
}

std::string view_page(const json& document) {
  // No `<` at all in the embedded JSON: a name holding `</script>` or `<!--` cannot leave the script.
  const std::string safe = json_for_script(document.dump(-1, ' ', false, json::error_handler_t::replace));
  static constexpr std::string_view kPlaceholder = "/*KANEDYN_DATA*/null";
  std::string html(view_template());
  const std::size_t at = html.find(kPlaceholder);
  if (at == std::string::npos || html.find(kPlaceholder, at + 1) != std::string::npos)
    throw Error("the embedded viewer template must contain /*KANEDYN_DATA*/null exactly once");
  html.replace(at, kPlaceholder.size(), safe);
  return html;
}

void write_view_page(const std::string& path, const json& document) {
  const std::string html = view_page(document);
  std::ofstream out(path, std::ios::binary);
  if (!out || !(out << html)) throw Error("--html: cannot write '" + path + "'");
}

}  // namespace kanedyn::io
