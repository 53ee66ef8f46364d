// The one spelling of the impulse methods (impulse/method.hpp) and the one reading of the state's
// `solve:` coordinates (model::solved_coordinate_indices), which the loader, the CLI, Python and the
// reports all go through.
#include "kanedyn/impulse/method.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/model/description.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace kanedyn {
namespace {

TEST(ImpulseMethodNames, RoundTrip) {
  EXPECT_EQ(impulse::method_names(), (std::vector<std::string>{"nonminimal", "minimal"}));
  for (const std::string& name : impulse::method_names())
    EXPECT_EQ(impulse::method_name(impulse::parse_method(name)), name);
}

TEST(ImpulseMethodNames, AnotherNameListsTheChoicesAtItsLocation) {
  try {
    impulse::parse_method("fastest", Location{"m.yaml", 3, 11});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), "impulse method 'fastest': expected 'nonminimal' or 'minimal'");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.where().column, 11);
  }
}

TEST(SolvedCoordinates, TheStatesSolveListAsIndicesInItsOrder) {
  const model::Description d = io::load_model(std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar.yaml");
  std::vector<std::size_t> want;
  for (const char* name : {"q2", "q3"}) want.push_back(static_cast<std::size_t>(d.coordinate_index(name)));
  EXPECT_EQ(model::solved_coordinate_indices(d), want);

  model::Description no_state = d;
  no_state.state.reset();
  EXPECT_TRUE(model::solved_coordinate_indices(no_state).empty());
}

}  // namespace
}  // namespace kanedyn
