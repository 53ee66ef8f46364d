// Solves the four-bar impact of Bajodah, Hodges & Chen (2004) through kanedyn's public facade, as
// an installed package's user would. Usage: fourbar_consumer MODEL.yaml (examples/fourbar.yaml).
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/model/description.hpp"

#include <cmath>
#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s MODEL.yaml\n", argv[0]);
    return 2;
  }
  try {
    const kanedyn::CompiledModel model = kanedyn::load(argv[1]);
    const int i_u1 = model.description().speed_index("u1");
    if (i_u1 < 0) {
      std::fprintf(stderr, "fourbar_consumer: %s is not the four-bar (no speed u1)\n", argv[1]);
      return 1;
    }
    const kanedyn::impulse::Result result = kanedyn::solve_impulse(model, kanedyn::file_state(model));
    const double u1 = result.u_after[i_u1];
    // Bajodah, Hodges & Chen (2004) print u1 = 3.9289369 (8 digits): 1e-6 is well above that
    // rounding and far below any modelling error.
    const double expected = 3.9289369;
    std::printf("u1 after the impact: %.9f (expected %.7f)\n", u1, expected);
    return std::abs(u1 - expected) <= 1e-6 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fourbar_consumer: %s\n", e.what());
    return 1;
  }
}
