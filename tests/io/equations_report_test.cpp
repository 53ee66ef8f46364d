// io::print_equations' progress line: written (and erased) only when a stream is given, and never
// into the equations themselves (kanedyn equations passes stderr on a terminal only).
#include "kanedyn/io/equations_report.hpp"
#include "kanedyn/kanedyn.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace kanedyn {
namespace {

const std::string kPendulum = std::string(KANEDYN_SOURCE_DIR) + "/examples/double_pendulum_wall.yaml";

TEST(EquationsReport, ProgressGoesToItsOwnStreamAndEndsErased) {
  const CompiledModel m = kanedyn::load(kPendulum);
  std::ostringstream equations, progress, alone;
  io::print_equations(equations, m, io::EquationStyle::plain, &progress);
  io::print_equations(alone, m, io::EquationStyle::plain);
  EXPECT_EQ(equations.str(), alone.str());  // the same equations with or without progress
  EXPECT_NE(progress.str().find("\rkanedyn equations: simplifying L 2/2"), std::string::npos) << progress.str();
  EXPECT_EQ(progress.str().substr(progress.str().size() - 4), "\r\033[K");
}

}  // namespace
}  // namespace kanedyn
