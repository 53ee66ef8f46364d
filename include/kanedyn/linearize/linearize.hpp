// Stage: linearization of the equations of motion about a state (an equilibrium or a steady
// motion) in the independent coordinates and speeds, x' = A x + B w, with exact derivatives from
// the compiled tangents (linearization.hpp):
//
//   J = d[q'; u']/d[q; u]: q' = W u + X differentiated directly; u' from the constrained equations
//       Q u' = F - L + C^T mu, C u' + g = 0 differentiated, [Q -C^T; C 0] [du'; dmu] = [dR; -dG].
//   P: the tangent of the constraint manifold, [q; u] = P [q_I; u_I]: solved coordinates from
//       df/dq dq = 0, dependent speeds from C du + d(C u + c)/dq dq = 0.
//   A = S J P, S the rows of the independent coordinates and speeds; B likewise from d/dw.
//
// States are then kept or dropped (cyclic coordinates, decoupled conserved speeds; see Selection).
// When the kept speeds are the kept coordinates' rates, the second-order form
// M q'' + C q' + K q = F w follows with M the reduced mass matrix N^T Q N (N = du/du_I).
#pragma once

#include "kanedyn/dynamics/equations_of_motion.hpp"
#include "kanedyn/linalg.hpp"
#include "kanedyn/linearize/linearization.hpp"

#include <Eigen/Dense>

#include <complex>
#include <string>
#include <vector>

namespace kanedyn::linearize {

// Which states to keep and which parameters are inputs. keep empty: automatic — drop, until
// nothing changes, every independent coordinate whose column of A vanishes in the rows still kept
// (cyclic: x, y, heading, wheel angles), and every independent speed whose row and column both
// vanish there (a conserved, decoupled speed such as the forward speed of a symmetric vehicle).
struct Selection {
  std::vector<std::string> keep;    // coordinate and speed names
  std::vector<std::string> inputs;  // parameter names
};

struct LinearModel {
  std::vector<std::string> states;  // kept coordinates, then kept speeds (file order)
  std::vector<std::string> inputs;
  std::vector<std::string> dropped;  // independent states not kept
  Eigen::MatrixXd A, B;
  Eigen::VectorXcd eigenvalues;  // by decreasing real part, then decreasing imaginary part
  // Second-order form (when second_order): M q'' + C q' + K q = F w over `coordinates`.
  bool second_order = false;
  std::vector<std::string> coordinates;
  Eigen::MatrixXd M, C, K, F;
  // Steadiness at the state: the largest |u'| over all speeds, and the largest rate among the
  // kept states (both 0 at an equilibrium or a steady motion), with the name that attains it.
  double acceleration_residual = 0, kept_rate_residual = 0;
  std::string kept_rate_worst;
};

// The independent states z = [q_I; u_I] and their indices into y = [q; u].
struct IndependentStates {
  std::vector<std::size_t> q_ind;   // coordinates not solved from the holonomic constraints
  std::vector<std::size_t> u_ind;   // independent speeds (System::independent())
  std::vector<std::size_t> u_dep;   // dependent speeds (System::dependent())
  std::vector<std::size_t> z_to_y;  // nz = |q_ind| + |u_ind|: position in y of each z
  std::vector<std::string> names;   // nz: the coordinate or speed name of each z
};

// Scratch for one thread's linearizations, sized once for the system and the tangents: a second
// linearize at the same state allocates nothing. nq, nu: coordinates and speeds; m, mh: constraint
// rows and holonomic ones; ny = nq + nu; nb = Linearization::bases(); nz: independent states;
// ni = nu - m: independent speeds; k: kept states. Each field is filled by the step of linearize
// named after it.
struct LinearizeWorkspace {
  LinearizeWorkspace(const dynamics::Equations& eq, const Linearization& lin);
  // The motion at the state and the tangent tape (motion).
  dynamics::DynamicsWorkspace dyn;  // right-hand side, Q, C, multipliers at the state
  Eigen::VectorXd y;                // ny: [q; u] at the state
  Eigen::VectorXd ydot;             // ny: [q'; u'] at the state
  Eigen::VectorXd inputs;           // [q | t | parameters | u | u' | mu]
  std::vector<double> slots;        // tangent tape registers
  Eigen::VectorXd out;              // tangent outputs, rows() x nb column-major
  // J = d[q'; u']/d[q; u; parameters] (jacobian).
  Eigen::MatrixXd C;                         // m x nu: the constraint rows' dC/du
  Eigen::MatrixXd KKT;                       // (nu + m) x (nu + m): [Q -C^T; C 0]
  Eigen::PartialPivLU<Eigen::MatrixXd> kkt;  // KKT's factorization
  Eigen::MatrixXd rhs;                       // (nu + m) x nb: [dR; -dG]
  Eigen::MatrixXd dmotion;                   // (nu + m) x nb: [du'; dmu]
  Eigen::MatrixXd J;                         // ny x nb
  // The tangent of the constraint manifold, [q; u] = P z, and N = du/du_I at fixed q (tangent_space).
  IndependentStates part;
  Eigen::MatrixXd P;                // ny x nz
  Eigen::MatrixXd H_D, H_I, dq_D;   // mh x mh, mh x nz, mh x nz: df/dq_D, df/dq_I, dq_D/dz
  DenseLU h_d;                      // H_D's factorization
  Eigen::MatrixXd N;                // nu x ni
  Eigen::MatrixXd C_D, C_I, G;      // m x m, m x ni, m x nq: dC/du_D, dC/du_I, d(C u + c)/dq
  DenseLU c_d;                      // C_D's factorization
  Eigen::MatrixXd dc, du_D, A_dep;  // m x nz, m x nz, m x ni
  // A in z and the kept states (state_matrix, kept_states).
  Eigen::MatrixXd JP;                         // ny x nz: J P
  Eigen::MatrixXd A_z;                        // nz x nz
  std::vector<bool> on;                       // nz: still kept by the automatic rule
  std::vector<std::size_t> keep;              // k: kept positions in z, ascending
  std::vector<std::size_t> input_cols;        // columns of J of the inputs (reduce)
  Eigen::EigenSolver<Eigen::MatrixXd> eigen;  // of A (k x k) (eigenvalues)
  std::vector<std::complex<double>> sorted;   // k: the eigenvalues being sorted (eigenvalues)
  // The second-order form (second_order_form).
  std::vector<std::size_t> kq, ku;  // rows of A of the kept coordinates and speeds
  Eigen::MatrixXd NtQ, M_I;         // ni x nu, ni x ni: N^T Q and N^T Q N
  Eigen::MatrixXd A21, A22, B2;     // n2 x n2, n2 x n2, n2 x inputs
};

// Linearizes at `state` (on the constraint manifold: file_state or with_value). `solved`: the
// coordinates the holonomic constraints determine (state: solve:). Throws kanedyn::Error for an
// unknown or dependent name in the selection, or when a kept state depends on a dropped one.
LinearModel linearize(const dynamics::Equations& eq, const Linearization& lin, LinearizeWorkspace& ws,
                      const kane::State& state, const std::vector<std::size_t>& solved, const Selection& selection);
// The same into `out`, reusing its storage (no allocation once `ws` and `out` have their sizes).
void linearize(const dynamics::Equations& eq, const Linearization& lin, LinearizeWorkspace& ws,
               const kane::State& state, const std::vector<std::size_t>& solved, const Selection& selection,
               LinearModel& out);

// Damping ratio -Re/|lambda| (0 for lambda = 0) and frequency |Im| (rad/s).
double damping_ratio(std::complex<double> lambda);

// `state` with parameter, independent coordinate or independent speed `name` set to `value`,
// moved back onto the constraints (solved coordinates by Newton from their current values,
// dependent speeds completed). Throws kanedyn::Error for another name (with the nearest known).
kane::State with_value(const kane::System& system, kane::KinematicsWorkspace& ws, kane::State state,
                       const std::vector<std::size_t>& solved, const std::string& name, double value,
                       const std::string& option);

// Where a real part crosses zero between grid points, located by bisection on the count of
// eigenvalues with positive real part (a fresh linearization at each trial value).
struct Crossing {
  double value = 0;
  double frequency = 0;     // |Im| of the crossing eigenvalue (0: a real eigenvalue)
  int unstable_before = 0;  // eigenvalues with Re > 0 just below and just above the crossing
  int unstable_after = 0;
};

struct VaryResult {
  std::string name;
  std::vector<double> values;
  std::vector<LinearModel> models;  // one per value, the same kept states
  std::vector<Crossing> crossings;
};

// Linearizes along `values` of `name` (ascending), the kept states fixed by `selection` or, when
// it keeps nothing explicitly, by the automatic rule at the first value.
VaryResult vary(const dynamics::Equations& eq, const Linearization& lin, const kane::State& state,
                const std::vector<std::size_t>& solved, const Selection& selection, const std::string& name,
                const std::vector<double>& values, const std::string& option);

}  // namespace kanedyn::linearize
