// Description: what the user wrote, as names and parsed expressions, with the file location of
// every item so that later stages can still point at the line that caused a problem.
#pragma once

#include "kanedyn/error.hpp"
#include "kanedyn/impulse/method.hpp"
#include "kanedyn/integrate/method.hpp"
#include "kanedyn/symbolic/symbols.hpp"

#include <ginac/ginac.h>

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace kanedyn::model {

struct Expr {
  GiNaC::ex value;
  std::string text;
  Location where;
};

// Components of a vector in a named frame (the inertial frame when `frame` is empty).
struct Vector {
  std::array<Expr, 3> components;
  std::string frame;
  Location where;
};

struct Rotation {
  enum class Type { axis_angle, sequence, quaternion };
  Type type = Type::axis_angle;
  std::array<double, 3> axis{};    // axis_angle: unit axis, components in the parent frame
  Expr angle;                      // axis_angle
  bool space_fixed = false;        // sequence: body- (false) or space- (true)
  std::array<int, 3> axes{};       // sequence: 0-based axis numbers, e.g. {0, 1, 2} for 123
  std::array<Expr, 3> angles;      // sequence
  std::array<Expr, 4> quaternion;  // quaternion: e0 (scalar), e1, e2, e3
  Location where;
};

struct Frame {
  std::string name;
  std::string parent;  // empty for the inertial frame
  Rotation rotation;   // child relative to parent
  Location where;
};

// The geometric contact point of a thin disc (a knife-edge wheel) on a plane: the disc's point
// nearest the plane, r = -radius unit(n - (a.n) a) from the centre (a the disc's axis, n the
// plane's normal pointing away from the plane). It moves over the disc's rim and is no material
// point; the rolling constraint is on the disc's material point there (velocity_zero with body:).
struct DiscContact {
  std::array<double, 3> axis{};    // unit axis of the disc, components in `frame`
  std::string frame;               // a frame in which the axis is fixed
  Expr radius;                     // constant (parameters only)
  std::array<double, 3> normal{};  // unit normal of the plane, inertial components
};

struct Point {
  std::string name;
  std::string from;                         // empty: the inertial origin
  Vector position;                          // from `from`, components in position.frame (zero for a disc contact)
  std::optional<DiscContact> disc_contact;  // when set: the contact point of a disc centred at `from`
  Location where;
};

struct Particle {
  std::string point;
  Expr mass;
  Location where;
};

struct Body {
  std::string name;
  std::string frame;
  std::string mass_center;
  Expr mass;
  std::array<Expr, 6> inertia;  // Ixx, Iyy, Izz, Ixy, Iyz, Izx: central, body-frame components
  Location where;
};

// A constraint stated kinematically instead of as an expression. Nonholonomic (velocity_zero):
// the velocity in N of `point` along `along` vanishes; with `body`, of the body's material point
// that coincides with `point` (v_G + w_B x (p_P - p_G)), the rolling contact of a wheel.
// Holonomic (position_zero): along . p_NoP = 0, the point stays on a plane through N's origin.
// The loader makes one constraint per direction.
struct KinematicStatement {
  std::string point;
  std::string body;  // velocity_zero only; empty: the point's own velocity
  Vector along;      // direction (not normalized), components in along.frame
  Location where;
};

struct Constraint {
  std::string name;  // user name, or "holonomic[k]" / "nonholonomic[k]" (1-based)
  Expr expr;         // f(q, t) = 0 for holonomic; linear in speeds for nonholonomic (unset for a statement)
  std::optional<KinematicStatement> statement;  // when set, the constraint is this statement
};

struct ConstraintSet {
  std::vector<Constraint> holonomic;
  std::vector<Constraint> nonholonomic;
  std::vector<std::string> dependent;  // speeds eliminated, one per constraint
  Location where;
  bool empty() const { return holonomic.empty() && nonholonomic.empty(); }
};

// u = Y(q, t) q' + Z(q, t): the definition of one generalized speed, either an expression in the
// rates or a motion variable (a component of an angular velocity or a velocity in N).
struct SpeedDefinition {
  enum class Type { expression, angular_velocity, velocity };
  std::string name;
  Type type = Type::expression;
  Expr expr;                     // expression
  std::string target;            // angular_velocity: a body or frame; velocity: a point
  std::string frame;             // frame of the axis components (inertial when empty)
  std::array<double, 3> axis{};  // unit axis
  Location where;
};

struct StateSpec {
  double time = 0;
  std::map<std::string, double> coordinates;
  std::vector<std::string> solve;
  std::map<std::string, double> speeds;
  // The values written as expressions (y3: L1*sin(q1)) and not replaced by --set, in the file's
  // order: a state made after loading with other values of what they use follows them
  // (kane::follow_state_expressions), as the file's state follows --set.
  struct Expression {
    std::string name;
    bool speed = false;
    Expr value;
  };
  std::vector<Expression> expressions;
  Location where;
};

struct ImpactSpec {
  std::string name;
  std::string point_a, point_b;  // the normal points from B towards A; A receives +lambda n
  Vector normal;
  Expr restitution;  // in the parameters (kept symbolic: a parameter acts at every solve)
  Location where;
};

struct AppliedImpulse {
  std::string point;  // a point impulse, or
  std::string body;   // an angular impulse on a body
  Vector value;
  Location where;
};

struct ImpulseSpec {
  std::vector<ImpactSpec> impacts;
  std::vector<AppliedImpulse> applied;
  ConstraintSet activate;
  impulse::Method method = impulse::Method::nonminimal;
  Location where;
};

// Continuous loads (`loads:`); components in their `frame` (inertial when empty), expressions in
// q, u, t and parameters.
struct PointForce {
  std::string point;
  Vector force;
  Location where;
};

struct BodyTorque {
  std::string body;
  Vector torque;
  Location where;
};

// A linear spring and damper between two points: tension k (|r| - l0) + c d|r|/dt.
struct Spring {
  std::string point_a, point_b;
  Expr stiffness, length, damping;
  Location where;
};

struct Loads {
  std::optional<Vector> gravity;  // acceleration of gravity, acts on every particle and body
  std::vector<PointForce> forces;
  std::vector<BodyTorque> torques;
  std::vector<Spring> springs;
  Location where;
  bool empty() const { return !gravity && forces.empty() && torques.empty() && springs.empty(); }
};

// A unilateral contact: gap(q, t) >= 0. Closing at gap = 0 is an impact between point_a and
// point_b (the inertial origin unless given); `normal` is the direction in which A leaves B (the
// gap grows), A receives +lambda n. Below `rest_speed` after the impact the contact becomes the
// holonomic constraint gap = 0 until its force would pull.
struct Contact {
  std::string name;
  std::string point_a, point_b;
  Expr gap;
  Vector normal;
  Expr restitution;  // in the parameters, like an impact's
  double rest_speed = 1e-3;
  Location where;
};

enum class EventDirection { any, rising, falling };

// A zero crossing of `when` (an expression in q, u, t): recorded, and optionally constraints
// activated (with the impulse of their sudden activation) or deactivated (by name).
struct Event {
  std::string name;
  Expr when;
  EventDirection direction = EventDirection::any;
  ConstraintSet activate;
  std::vector<std::string> deactivate;
  bool terminal = false;  // stop the run at this event
  Location where;
};

struct SimulateSpec {
  double duration = 0;
  double output = 0;  // sample interval of the time series; 0: duration / 1000
  // Empty: chosen per model at the start of the run (dynamics::default_method: adams unless the
  // damping is stiff, then bdf).
  std::optional<integrate::Method> method;
  double rtol = 1e-8, atol = 1e-10;
  double step = 0;                  // rk4 step; 0: output / 10
  std::vector<std::string> active;  // names of events' constraints that are in force at the start
  std::vector<Contact> contacts;
  std::vector<Event> events;
  Location where;
};

// What `kanedyn linearize` keeps and drives (`linearize:`): the parameters that are inputs w of
// x' = A x + B w, and the coordinates and speeds kept (empty: the automatic rule of
// docs/model-format.md drops cyclic coordinates and decoupled conserved speeds).
struct LinearizeSpec {
  std::vector<std::string> inputs;
  std::vector<std::string> keep;
  Location where;
};

struct Description {
  std::string file;
  std::string name;
  std::string description;

  symbolic::SymbolTable symbols;
  GiNaC::symbol time{"t"};
  std::vector<std::string> parameter_names;
  std::vector<GiNaC::symbol> parameters;
  std::vector<double> parameter_values;

  std::vector<std::string> coordinate_names;
  std::vector<GiNaC::symbol> coordinates;  // q
  std::vector<GiNaC::symbol> rates;        // q'
  std::vector<std::string> speed_names;
  std::vector<GiNaC::symbol> speeds;  // u

  // Exactly one of these describes how speeds and rates relate:
  std::vector<SpeedDefinition> speed_definitions;  // `speeds:` u = Y q' + Z
  std::vector<Expr> kinematics;                    // `kinematics:` q'_i = W_i u + X_i, per coordinate

  std::vector<Frame> frames;  // frames[0] is the inertial frame; parents precede children
  std::vector<Point> points;  // `from` points precede the points built on them
  std::vector<Particle> particles;
  std::vector<Body> bodies;
  ConstraintSet constraints;

  std::optional<StateSpec> state;
  std::optional<ImpulseSpec> impulse;
  Loads loads;
  std::optional<SimulateSpec> simulate;
  std::optional<LinearizeSpec> linearize;

  int frame_index(const std::string& name) const;  // -1 if unknown
  int point_index(const std::string& name) const;
  int body_index(const std::string& name) const;
  int speed_index(const std::string& name) const;
  int coordinate_index(const std::string& name) const;
};

// The indices of the coordinates the state's `solve:` lists, in its order (none without a
// `state:`): the coordinates Newton determines from the others, the ones that follow the others
// along the constraints. The one place these names become indices.
std::vector<std::size_t> solved_coordinate_indices(const Description& d);

}  // namespace kanedyn::model
