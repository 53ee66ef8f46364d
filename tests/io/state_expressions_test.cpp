// State values written as expressions of the parameters and of the coordinates given before them
// (docs/model-format.md): a point placed at another point's position without pasted digits.
#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/model/description.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

namespace kanedyn {
namespace {

// The four-bar with its state line replaced.
std::string fourbar_with_state(const std::string& state_coordinates,
                               const std::string& state_speeds = "{u1: 0, u4: 5}") {
  std::ifstream in(std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar.yaml");
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const std::string coordinates = "  coordinates: {q1: 0.2, q2: -1.9, q3: -1.6, y3: 0.19866933}";
  const std::string speeds = "  speeds: {u1: 0, u4: 5}";
  text.replace(text.find(coordinates), coordinates.size(), "  coordinates: " + state_coordinates);
  text.replace(text.find(speeds), speeds.size(), "  speeds: " + state_speeds);
  return text;
}

// y3 = L1 sin(q1) puts P3 at P1's height (P1 = L1 (cos q1, sin q1)); L1 = 1 in the example. The
// expression is evaluated by GiNaC in double precision: equal to std::sin to the last bits.
TEST(StateExpressions, PlaceAPointAtAnotherPointsPosition) {
  const CompiledModel m = loads(fourbar_with_state("{q1: 0.2, q2: -1.9, q3: -1.6, y3: L1*sin(q1)}"), "fourbar.yaml");
  const kane::State s = file_state(m);
  EXPECT_NEAR(s.q[3], std::sin(0.2), 1e-15);
  // P1's height, from the evaluated kinematics at the state, is P3's.
  const impulse::Result r = solve_impulse(m, s);
  EXPECT_TRUE(std::isfinite(r.impulses[0]));
}

TEST(StateExpressions, FollowTheSetValuesOfWhatTheyUse) {
  const CompiledModel m =
      loads(fourbar_with_state("{q1: 0.2, q2: -1.9, q3: -1.6, y3: L1*sin(q1)}", "{u1: 0, u4: 2*L3}"), "fourbar.yaml",
            {{"q1", 0.3}, {"L1", 1.1}});
  const kane::State s = file_state(m);
  EXPECT_NEAR(s.q[0], 0.3, 0);
  EXPECT_NEAR(s.q[3], 1.1 * std::sin(0.3), 1e-15);
  EXPECT_NEAR(s.u[3], 5.0, 1e-15);  // 2 L3, L3 = 2.5
}

// A state made after loading follows the expressions as the file's state follows --set: the sweep
// and the batch over q1 (every door of a moving state) move y3 = L1 sin(q1) with it; a value the
// caller gives itself is kept.
TEST(StateExpressions, FollowAStateMadeAfterLoading) {
  const CompiledModel m =
      loads(fourbar_with_state("{q1: 0.2, q2: -1.9, q3: -1.6, y3: L1*sin(q1)}", "{u1: 0, u4: 2*L3}"), "fourbar.yaml",
            {}, {.tangents = true});
  kane::State st = file_state(m);
  kane::KinematicsWorkspace ws(m.system());
  st.q[0] = 0.5;
  kane::follow_state_expressions(m.system(), ws, st, {});
  EXPECT_NEAR(st.q[3], std::sin(0.5), 1e-15);  // GiNaC's sin in double precision
  st.q[3] = 0.1;
  kane::follow_state_expressions(m.system(), ws, st, {"y3"});
  EXPECT_EQ(st.q[3], 0.1);
  const auto& names = m.description().parameter_names;
  const auto L3 = std::find(names.begin(), names.end(), "L3") - names.begin();
  st = file_state(m);
  st.parameters[L3] = 3.0;
  kane::follow_state_expressions(m.system(), ws, st, {});
  EXPECT_EQ(st.u[3], 6.0);  // u4 = 2 L3

  const sensitivity::SweepResult r = sweep(m, "q1=0.1:0.3:3", "--vary", 1, false);
  for (Eigen::Index i = 0; i < 3; ++i) EXPECT_NEAR(r.q(i, 3), std::sin(r.values[i]), 1e-15) << i;
}

Error load_error(const std::string& text) {
  try {
    (void)loads(text, "fourbar.yaml");
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return Error("none");
}

TEST(StateExpressions, ASolvedCoordinateOrOneWithoutAValueIsAnErrorAtTheExpression) {
  const Error solved = load_error(fourbar_with_state("{q1: 0.2, q2: -1.9, q3: -1.6, y3: q3 + 2}"));
  EXPECT_EQ(solved.where().line, 33) << solved.what();
  EXPECT_NE(solved.message().find("state coordinate 'y3' = q3 + 2 uses coordinate 'q3', which state solve: finds"),
            std::string::npos)
      << solved.what();
  const Error missing = load_error(fourbar_with_state("{q2: -1.9, q3: -1.6, y3: L1*sin(q1)}"));
  EXPECT_NE(missing.message().find("uses coordinate 'q1', which has no value before it"), std::string::npos)
      << missing.what();
  const Error infinite = load_error(fourbar_with_state("{q1: 0.2, q2: -1.9, q3: -1.6, y3: log(q1 - 0.2)}"));
  EXPECT_NE(infinite.message().find("state coordinate 'y3': GiNaC cannot compute it (log_eval(): log(0))"),
            std::string::npos)
      << infinite.what();
  const Error overflow = load_error(fourbar_with_state("{q1: 0.2, q2: -1.9, q3: -1.6, y3: exp(10000*q1)}"));
  EXPECT_NE(overflow.message().find("y3' = exp(10000*q1) is not a finite number at the state"), std::string::npos)
      << overflow.what();
  const Error speed = load_error(fourbar_with_state("{q1: 0.2, q2: -1.9, q3: -1.6, y3: 0.2}", "{u1: 0, u4: u1}"));
  EXPECT_NE(speed.message().find("state speed 'u4' may not use speed 'u1'"), std::string::npos) << speed.what();
}

}  // namespace
}  // namespace kanedyn
