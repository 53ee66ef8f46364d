// The one "did you mean" of every name look-up: its wording, when it stays silent, and that the
// model loader, the scenario loader and the command line (--set) all phrase suggestions through it.
#include "kanedyn/suggest.hpp"
#include "kanedyn/attitude/scenario.hpp"
#include "kanedyn/io/attitude_readers.hpp"
#include "kanedyn/io/model_loader.hpp"

#include <gtest/gtest.h>

#include <string>

namespace kanedyn {
namespace {

TEST(Suggest, NearestNameOrNothing) {
  EXPECT_EQ(did_you_mean("gravty", {"forces", "gravity", "springs"}), "; did you mean 'gravity'?");
  // One edit away from a short name is close; a name sharing no letters is not.
  EXPECT_EQ(did_you_mean("q3", {"q1", "u1"}), "; did you mean 'q1'?");
  EXPECT_EQ(did_you_mean("zzzzzz", {"gravity", "forces"}), "");
  EXPECT_EQ(did_you_mean("anything", {}), "");
  EXPECT_EQ(did_you_mean("q", {"q1"}, "'"), "; did you mean 'q1''?");
}

TEST(Suggest, KnownNameReturnsItOrThrowsAtTheLocation) {
  const std::vector<std::string> points{"O", "P1", "P2"};
  const Location where{"model.yaml", 7, 12};
  EXPECT_EQ(kanedyn::known_name("P2", points, "point", "force", where), "P2");
  try {
    kanedyn::known_name("P3", points, "point", "force", where);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "model.yaml:7:12: error: force: unknown point 'P3'; did you mean 'P1'?");
  }
}

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Suggest, EveryReaderUsesTheSameWording) {
  const std::string model = "kanedyn: 1\ncoordinates: [q1]\nframes: {N: inertial}\nstaet: {}\n";
  EXPECT_NE(error_of([&] {
              io::load_model_from_string(model, "m.yaml");
            }).find("m.yaml:4:1: error: unknown key 'staet' in the model; did you mean 'state'?"),
            std::string::npos);
  const std::string scenario = "kanedyn: 1\nattitde: {}\n";
  EXPECT_NE(error_of([&] {
              io::load_scenario_from_string(scenario, "s.yaml");
            }).find("s.yaml:2:1: error: unknown key 'attitde' in the scenario; did you mean 'attitude'?"),
            std::string::npos);
  const std::string set = error_of([&] {
    io::load_model_from_string("kanedyn: 1\nparameters: {L1: 1}\ncoordinates: [q1]\nframes: {N: inertial}\n", "m.yaml",
                               {{"L2", 1.0}});
  });
  EXPECT_NE(set.find("--set L2: no parameter, coordinate, speed or 'time' of that name in m.yaml; did you mean 'L1'?"),
            std::string::npos)
      << set;
}

TEST(Suggest, DuplicateKeysAreErrors) {
  // yaml-cpp keeps both entries and a lookup sees only the first: the second would be ignored.
  const std::string model = "kanedyn: 1\ncoordinates: [q1]\nframes: {N: inertial}\ncoordinates: [q2]\n";
  const std::string e = error_of([&] { io::load_model_from_string(model, "m.yaml"); });
  EXPECT_NE(e.find("m.yaml:4:1: error: key 'coordinates' is given twice in the model"), std::string::npos) << e;
}

}  // namespace
}  // namespace kanedyn
