// Analytic Jacobians against central finite differences of the full pipeline (Newton for the
// solved coordinates, dependent speeds before, impulse solve) on three mechanisms.
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/sensitivity/move.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <memory>
#include <optional>

namespace kanedyn {
namespace {

struct Outputs {
  Eigen::VectorXd u, lambda;
  double ke_before, ke_after;
};

class Fixture {
 public:
  explicit Fixture(const std::string& path, std::optional<impulse::Method> method = {})
      : d_(with_method(io::load_model(std::string(KANEDYN_SOURCE_DIR) + "/" + path), method)),
        model_(compile_model(d_, {.tangents = true})),
        system_(model_.system()),
        state_(file_state(model_)),
        spec_(*d_.impulse),
        problem_(&model_.impulse()),
        tangents_(&model_.tangents()) {
    sws_ = std::make_unique<sensitivity::SensitivityWorkspace>(system_, *problem_, *tangents_, 1);
  }

  static model::Description with_method(model::Description d, std::optional<impulse::Method> method) {
    if (method) d.impulse->method = *method;
    return d;
  }

  Outputs evaluate(const sensitivity::Variable& v, double value) {
    kane::State st = state_;
    model::ImpulseSpec spec = spec_;
    if (v.kind == sensitivity::VariableKind::restitution) {
      spec.impacts[v.index].restitution.value = value;
    } else if (v.kind == sensitivity::VariableKind::applied) {
      // Applied impulses in these models are given in N: the variable is the component itself.
      auto& comp = spec.applied[v.index].value.components[v.component].value;
      comp = comp + (value - nominal(v));
    } else {
      const double x = value;
      sensitivity::move_state(system_, *sws_, st, *tangents_, {&v, 1}, {&x, 1});
    }
    // The finite differences of restitutions and applied impulses recompile the changed problem:
    // an oracle independent of the tangents.
    const impulse::Result r = [&] {
      if (v.kind != sensitivity::VariableKind::restitution && v.kind != sensitivity::VariableKind::applied) {
        impulse::ImpulseWorkspace ws(system_, *problem_);
        return impulse::solve(system_, ws, st, *problem_);
      }
      model::Description changed = d_;
      changed.impulse = spec;
      return solve_impulse(compile_model(std::move(changed)), st);
    }();
    return {r.u_after, r.impulses, r.kinetic_energy_before, r.kinetic_energy_after};
  }

  double nominal(const sensitivity::Variable& v) const {
    switch (v.kind) {
      case sensitivity::VariableKind::speed_before:
        return state_.u[static_cast<Eigen::Index>(v.index)];
      case sensitivity::VariableKind::coordinate:
        return state_.q[static_cast<Eigen::Index>(v.index)];
      case sensitivity::VariableKind::parameter:
        return state_.parameters[static_cast<Eigen::Index>(v.index)];
      case sensitivity::VariableKind::restitution:  // these models give e as a number
        return GiNaC::ex_to<GiNaC::numeric>(spec_.impacts[v.index].restitution.value.evalf()).to_double();
      case sensitivity::VariableKind::applied: {
        // The N components at the state (the models give them in N).
        GiNaC::exmap values;
        for (std::size_t i = 0; i < d_.parameters.size(); ++i)
          values[d_.parameters[i]] = state_.parameters[static_cast<Eigen::Index>(i)];
        for (std::size_t i = 0; i < d_.coordinates.size(); ++i)
          values[d_.coordinates[i]] = state_.q[static_cast<Eigen::Index>(i)];
        return GiNaC::ex_to<GiNaC::numeric>(
                   spec_.applied[v.index].value.components[v.component].value.subs(values).evalf())
            .to_double();
      }
    }
    return 0;
  }

  // Central differences with one Richardson step: error O(h^4) in the truncation, so h = 1e-3
  // leaves ~1e-12; round-off is at most (Newton tolerance 1e-13 + solve round-off 1e-15) / h ~ 1e-10.
  void check_all(double tolerance = 1e-6) {
    const auto vars = sensitivity::all_variables(system_, *problem_, *tangents_);
    sensitivity::SensitivityWorkspace ws(system_, *problem_, *tangents_, vars.size());
    sensitivity::Jacobians J;
    sensitivity::jacobians(system_, ws, state_, *problem_, *tangents_, vars, J);
    ASSERT_GT(vars.size(), 0u);
    for (std::size_t j = 0; j < vars.size(); ++j) {
      const auto& v = vars[j];
      const double x0 = nominal(v), h = 1e-3 * std::max(1.0, std::abs(x0));
      auto central = [&](double step, auto get) {
        return (get(evaluate(v, x0 + step)) - get(evaluate(v, x0 - step))) / (2 * step);
      };
      auto fd = [&](auto get) { return (4 * central(h / 2, get) - central(h, get)) / 3; };
      auto expect_near = [&](double analytic, double numeric, const std::string& what) {
        // 1e-6 relative; the absolute floor 1e-8 sits above the finite-difference noise (~1e-10)
        // for entries that vanish.
        EXPECT_NEAR(analytic, numeric, tolerance * std::abs(numeric) + 1e-8) << what << " w.r.t. " << v.name;
      };
      const auto n = static_cast<Eigen::Index>(system_.nu());
      for (Eigen::Index r = 0; r < n; ++r)
        expect_near(J.d_speeds_after(r, static_cast<Eigen::Index>(j)), fd([&](const Outputs& o) { return o.u[r]; }),
                    "d " + d_.speed_names[r]);
      for (Eigen::Index c = 0; c < J.d_impulses.rows(); ++c)
        expect_near(J.d_impulses(c, static_cast<Eigen::Index>(j)), fd([&](const Outputs& o) { return o.lambda[c]; }),
                    "d lambda");
      expect_near(J.d_kinetic_energy_before[static_cast<Eigen::Index>(j)],
                  fd([](const Outputs& o) { return o.ke_before; }), "d KE before");
      expect_near(J.d_kinetic_energy_after[static_cast<Eigen::Index>(j)],
                  fd([](const Outputs& o) { return o.ke_after; }), "d KE after");
    }
    last_ = J;
  }

  model::Description d_;
  CompiledModel model_;
  const kane::System& system_;
  kane::State state_;
  model::ImpulseSpec spec_;
  const impulse::Problem* problem_;
  const sensitivity::Tangents* tangents_;
  std::unique_ptr<sensitivity::SensitivityWorkspace> sws_;
  sensitivity::Jacobians last_;
};

TEST(Jacobians, FourBarAgreesWithFiniteDifferences) {
  Fixture f("examples/fourbar.yaml");
  f.check_all();
  // The Note's point, and a derivative that is not trivially zero.
  EXPECT_NEAR(f.last_.result.u_after[2], 1.62052, 1e-5);
  EXPECT_GT(f.last_.d_speeds_after.cwiseAbs().maxCoeff(), 0.1);
}

TEST(Jacobians, FourBarMinimalMethodGivesTheSameJacobians) {
  Fixture nonminimal("examples/fourbar.yaml"), minimal("examples/fourbar.yaml", impulse::Method::minimal);
  nonminimal.check_all();
  minimal.check_all();
  // The two methods solve the same equations: Jacobians agree to round-off.
  EXPECT_LT((nonminimal.last_.d_speeds_after - minimal.last_.d_speeds_after).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((nonminimal.last_.d_impulses - minimal.last_.d_impulses).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(Jacobians, RigidRodsAtAWallAgreeWithFiniteDifferences) {
  Fixture f("tests/data/sensitivity_rods.yaml");
  f.check_all();
}

TEST(Jacobians, SledWithActivatedKnifeEdgeAgreesWithFiniteDifferences) {
  Fixture f("tests/data/sensitivity_sled.yaml");
  f.check_all();
  // d u2/d I (generalized impulse) maps an applied impulse P at H through I = J_H^T P: its
  // product with J_H^T e_x must equal the column of the (finite-difference checked) variable
  // impulse:H:x.
  const auto vars = sensitivity::all_variables(f.system_, *f.problem_, *f.tangents_);
  const auto& v = sensitivity::find_variable(vars, "impulse:H:x", "test");
  const auto j = std::find_if(vars.begin(), vars.end(), [&](const auto& x) { return x.name == v.name; }) - vars.begin();
  kane::KinematicsWorkspace kw(f.system_);
  kane::evaluate_kinematics(f.system_, kw, f.state_);
  const Eigen::VectorXd I = kane::J(f.system_, kw, static_cast<std::size_t>(f.d_.point_index("H"))).row(0).transpose();
  const Eigen::VectorXd via_I = f.last_.d_speeds_d_generalized_impulse * I;
  EXPECT_LT((via_I - f.last_.d_speeds_after.col(j)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(via_I.norm(), 0.1);
}

TEST(Jacobians, UnknownVariableNamesTheNearest) {
  Fixture f("examples/fourbar.yaml");
  const auto vars = sensitivity::all_variables(f.system_, *f.problem_, *f.tangents_);
  try {
    sensitivity::find_variable(vars, "L5", "--vary");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--vary: unknown variable 'L5'; did you mean 'L1'?"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("restitution:R"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kanedyn
