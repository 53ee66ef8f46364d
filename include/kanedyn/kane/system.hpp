// System: the compiled, immutable kinematics of a model (numeric; no GiNaC). Made once by
// kane::compile_system (compile_system.hpp) from a Description and its Derivation, shared freely
// between threads; every evaluation writes only into a KinematicsWorkspace.
#pragma once

#include "kanedyn/compile/tape.hpp"
#include "kanedyn/linalg.hpp"

#include <Eigen/Dense>
#include <array>

#include <memory>
#include <string>
#include <vector>

namespace kanedyn::model {
struct Description;
}

namespace kanedyn::kane {

// Where a point's or body's compiled quantities sit in the kinematic output buffer, and which
// speeds can move it at all (structural sparsity used by the mass-matrix assembly).
struct PointLayout {
  std::size_t J = 0;                            // 3 x nu partial velocities (column-major), N components
  std::size_t v_t = 0;                          // 3: velocity remainder (explicit time, X)
  std::size_t first_speed = 0, last_speed = 0;  // nonzero columns lie in [first, last)
};
struct BodyLayout {
  std::size_t point = 0;                        // mass center (index into points)
  std::size_t Wb = 0;                           // 3 x nu partial angular velocities, body components
  std::size_t w_t = 0;                          // 3: angular velocity remainder, body components
  std::size_t R_NB = 0;                         // 9: rotation (column-major)
  std::size_t mass = 0, inertia = 0;            // 1 and 9 (column-major, body components)
  std::size_t first_speed = 0, last_speed = 0;  // support of the partial angular velocities
};
struct ParticleLayout {
  std::size_t point = 0;
  std::size_t mass = 0;
};

// How Q is assembled, chosen when the System is compiled.
//  - point_sum: Q = sum over particles m J^T J + over bodies (m Jc^T Jc + Wb^T I Wb), over each
//    field's speed support; any model (O(N^3) for an N-link chain).
//  - composite_inertia: the composite-rigid-body recursion (Featherstone's CRBA in Kane's terms),
//    O(N^2) for a chain. Possible when the model is a tree of hinges: every speed is the rate
//    (q' = u) of one frame's axis-angle rotation whose angle is that coordinate, and no point's
//    position depends on a coordinate. Then speed r moves a set of particles and bodies rigidly,
//    turning them about the axis w_r through a pivot point, and the sets of two speeds are nested
//    or disjoint; Q_rs = w_r . H_s(about the pivot of r), H_s the angular momentum of the set of s
//    turning at unit rate about its own axis, summed set by set from the leaves inwards. Chosen
//    there when its estimated work is below the point sum's (kane/mass_matrix.hpp).
enum class MassMatrixMethod { point_sum, composite_inertia };

// Layout of the composite-inertia recursion (System::composite()).
struct CompositeSpeed {
  std::size_t axis = 0;    // 3: w_r, angular velocity per unit u_r, N components (kinematic output)
  std::size_t pivot = 0;   // 3: p_NoC_N of a point C on the axis (kinematic output)
  std::size_t parent = 0;  // speed whose set is the next larger; == speed itself at a root
};
struct CompositeMember {
  bool body = false;
  std::size_t index = 0;  // into System::particles() or System::bodies()
  std::size_t speed = 0;  // the innermost speed that moves it (its set is the smallest containing it)
  std::size_t p = 0;      // 3: p_NoG_N, position of its mass point (kinematic output)
};
struct CompositeLayout {
  std::vector<std::size_t> order;        // speeds that move some mass, parents before children
  std::vector<CompositeSpeed> speeds;    // nu entries; meaningful for the speeds in `order`
  std::vector<CompositeMember> members;  // particles and bodies moved by some speed
};

// Which speeds a set of constraint rows eliminates.
struct ConstraintPartition {
  std::vector<std::size_t> dependent;    // speed index per constraint row
  std::vector<std::size_t> independent;  // the remaining speeds, ascending
  std::vector<std::string> row_names;    // for messages
};

// The speeds of 0..nu-1 not in `dependent`, ascending: the one definition of "independent".
std::vector<std::size_t> independent_speeds(const std::vector<std::size_t>& dependent, std::size_t nu);

// A quaternion rotation whose four components are coordinates (e0 scalar first): its norm is a
// number the numeric stages can check without the description's expressions.
// Coordinates and speeds linked by the entries of W (q' = W u + X) that vary with the state: the
// square blocks where the speeds may stop determining the rates (a rotation sequence at gimbal
// lock). Constant entries (u = q') can never be singular there.
struct KinematicalBlock {
  std::vector<std::size_t> coordinates;  // rows of W, indices into q
  std::vector<std::size_t> speeds;       // columns of W, indices into u; as many as coordinates
};

struct QuaternionLayout {
  std::size_t frame = 0;                   // index into description().frames
  std::array<std::size_t, 4> coordinates;  // indices into q
};

class System {
 public:
  // What the user wrote: names, file locations, values for reports and messages.
  const model::Description& description() const { return *description_; }
  std::size_t nq() const { return nq_; }
  std::size_t nu() const { return nu_; }
  std::size_t num_holonomic() const { return num_holonomic_; }
  std::size_t num_constraints() const { return num_constraints_; }  // rows of C
  const std::vector<std::size_t>& dependent() const { return partition_.dependent; }
  const std::vector<std::size_t>& independent() const { return partition_.independent; }
  const ConstraintPartition& partition() const { return partition_; }
  const std::vector<double>& default_parameters() const { return default_parameters_; }

  // Tape inputs are always [q (nq) | t | parameters].
  std::size_t num_tape_inputs() const { return nq_ + 1 + default_parameters_.size(); }

  const compile::Tape& holonomic_tape() const { return holonomic_tape_; }  // f (m_h), df/dq (m_h x nq, col-major)
  const compile::Tape& kinematic_tape() const { return kinematic_tape_; }  // layout below

  // Kinematic output buffer layout.
  std::size_t W_offset() const { return 0; }                 // nq x nu, column-major
  std::size_t X_offset() const { return nq_ * nu_; }         // nq
  std::size_t C_offset() const { return X_offset() + nq_; }  // m x nu, column-major
  std::size_t c_offset() const { return C_offset() + num_constraints_ * nu_; }
  const std::vector<PointLayout>& points() const { return points_; }
  const std::vector<BodyLayout>& bodies() const { return bodies_; }
  const std::vector<ParticleLayout>& particles() const { return particles_; }
  std::size_t kinematic_size() const { return kinematic_size_; }

  MassMatrixMethod mass_matrix_method() const { return mass_matrix_method_; }
  // Whether the kinetic energy is the quadratic form u^T Q u / 2: no velocity remainder (explicit
  // time, X) in any particle's or mass center's velocity or any body's angular velocity.
  bool quadratic_kinetic_energy() const { return quadratic_kinetic_energy_; }
  // The recursion's layout on a hinge tree, whichever method was chosen (order empty otherwise).
  const CompositeLayout& composite() const { return composite_; }
  // The quaternion rotations written with coordinates as components.
  const std::vector<QuaternionLayout>& quaternions() const { return quaternions_; }
  // The square blocks of W with entries that vary (kane::require_regular_kinematics).
  const std::vector<KinematicalBlock>& kinematical_blocks() const { return kinematical_blocks_; }
  // The state's values written as expressions (model::StateSpec::expressions), one tape output
  // each in the file's order, and the coordinate or speed each sets.
  const compile::Tape& state_tape() const { return state_tape_; }
  struct StateTarget {
    bool speed = false;
    std::size_t index = 0;  // into q, or into u
  };
  const std::vector<StateTarget>& state_targets() const { return state_targets_; }

 private:
  friend struct SystemCompiler;
  std::shared_ptr<const model::Description> description_;
  std::vector<double> default_parameters_;
  std::size_t nq_ = 0, nu_ = 0, num_holonomic_ = 0, num_constraints_ = 0;
  ConstraintPartition partition_;
  compile::Tape holonomic_tape_, kinematic_tape_;
  std::vector<PointLayout> points_;
  std::vector<BodyLayout> bodies_;
  std::vector<ParticleLayout> particles_;
  std::size_t kinematic_size_ = 0;
  MassMatrixMethod mass_matrix_method_ = MassMatrixMethod::point_sum;
  bool quadratic_kinetic_energy_ = false;
  CompositeLayout composite_;
  std::vector<QuaternionLayout> quaternions_;
  std::vector<KinematicalBlock> kinematical_blocks_;
  compile::Tape state_tape_;
  std::vector<StateTarget> state_targets_;
};

// The values a computation starts from: configuration, time, speeds and parameters.
struct State {
  Eigen::VectorXd q, u;
  double t = 0;
  Eigen::VectorXd parameters;
};

// u_D = A u_I + B (Eq. 17) and the factorization it came from.
struct PartitionScratch {
  Eigen::MatrixXd C_D, C_I;  // m x m, m x (nu - m): C split by dependent / independent columns
  Eigen::MatrixXd A;         // m x (nu - m)
  Eigen::VectorXd B;         // m
  DenseLU lu;                // of C_D (m x m)
  void resize(Eigen::Index m, Eigen::Index nu);
};

// Scratch for one thread's evaluations of a System. Fields are filled by the stage named. kin and
// hol get the tapes' constant outputs when the workspace is made and only the varying ones after
// (Tape::evaluate_varying): nothing else may write them.
struct KinematicsWorkspace {
  explicit KinematicsWorkspace(const System& system);

  Eigen::VectorXd inputs;          // [q | t | parameters]               (evaluate_kinematics)
  std::vector<double> kin_slots;   // kinematic tape registers            (evaluate_kinematics)
  std::vector<double> hol_slots;   // holonomic tape registers            (configuration)
  Eigen::VectorXd kin;             // kinematic outputs, System layout    (evaluate_kinematics)
  Eigen::VectorXd hol;             // f then df/dq                       (configuration)
  Eigen::MatrixXd Q;               // nu x nu generalized mass matrix      (assemble_mass_matrix)
  PartitionScratch constraints;    // A, B of u_D = A u_I + B               (partition_constraints)
  Eigen::MatrixXd F_s;             // m_h x m_h: df/dq of the solved coordinates (configuration)
  DenseLU F_s_lu;                  // of F_s                  (configuration)
  Eigen::VectorXd f, dq, q_trial;  // m_h, m_h, nq                         (configuration)
  // Per speed (composite_inertia): the mass, mass center p_NoG_N and central inertia (N
  // components) of the set the speed moves, summed from the leaves in  (assemble_mass_matrix).
  std::vector<double> state_slots;        // state tape registers             (follow_state_expressions)
  Eigen::VectorXd state_out;              // state tape outputs               (follow_state_expressions)
  std::vector<Eigen::MatrixXd> W_blocks;  // per kinematical block, W's entries (require_regular_kinematics)
  std::vector<DenseLU> W_lus;             // of each                            (require_regular_kinematics)
  Eigen::VectorXd set_mass;               // nu
  Eigen::Matrix3Xd set_center;            // 3 x nu
  Eigen::MatrixXd set_inertia;            // 3 x 3 nu, column-major 3 x 3 blocks
};

// Copies (q, t, parameters) into ws.inputs, the input vector of every tape.
void load_inputs(const System& system, KinematicsWorkspace& ws, const State& state);

// Evaluates the kinematic tape at (q, t, parameters) into ws.kin.
void evaluate_kinematics(const System& system, KinematicsWorkspace& ws, const State& state);

// Views into ws.kin.
Eigen::Map<const Eigen::MatrixXd> W(const System& s, const KinematicsWorkspace& ws);
Eigen::Map<const Eigen::VectorXd> X(const System& s, const KinematicsWorkspace& ws);
Eigen::Map<const Eigen::MatrixXd> C(const System& s, const KinematicsWorkspace& ws);
Eigen::Map<const Eigen::VectorXd> c(const System& s, const KinematicsWorkspace& ws);
Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> J(const System& s, const KinematicsWorkspace& ws,
                                                             std::size_t point);
Eigen::Map<const Eigen::Vector3d> v_t(const System& s, const KinematicsWorkspace& ws, std::size_t point);

// Q from ws.kin into ws.Q, by the System's mass_matrix_method().
void assemble_mass_matrix(const System& system, KinematicsWorkspace& ws);

// Q = sum over particles m J^T J + over bodies (m Jc^T Jc + Wb^T I Wb), for any System: the
// point_sum method (also the baseline the benchmarks compare the composite recursion with).
void assemble_mass_matrix_by_points(const System& system, KinematicsWorkspace& ws);

// Kinetic energy at speeds u from the evaluated kinematics (includes explicit-time terms).
double kinetic_energy(const System& system, const KinematicsWorkspace& ws, const Eigen::VectorXd& u);

// The same once ws.Q is assembled at ws.kin: u^T Q u / 2 where the System's kinetic energy is
// quadratic (nu^2 products instead of a pass over every mass field), kinetic_energy otherwise.
double kinetic_energy_with_mass_matrix(const System& system, const KinematicsWorkspace& ws, const Eigen::VectorXd& u);

State make_state(const System& system);  // zeros, default parameters

}  // namespace kanedyn::kane
