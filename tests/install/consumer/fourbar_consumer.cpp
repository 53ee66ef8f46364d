// Solves the four-bar impact of Bajodah, Hodges & Chen (2004) through kanedyn's public API, as an
// installed package's user would. Usage: fourbar_consumer MODEL.yaml (examples/fourbar.yaml).
#include "kanedyn/impulse/problem.hpp"
#include "kanedyn/impulse/solve.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kane/system.hpp"

#include <cmath>
#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s MODEL.yaml\n", argv[0]);
    return 2;
  }
  try {
    using namespace kanedyn;
    const model::Description d = io::load_model(argv[1]);
    const kane::System system(d);
    kane::Workspace kws(system);
    const kane::State state = kane::prepare_state(system, kws);
    const int i_u1 = d.speed_index("u1");
    if (!d.impulse || i_u1 < 0) {
      std::fprintf(stderr, "fourbar_consumer: %s is not the four-bar (no impulse: section or no speed u1)\n", argv[1]);
      return 1;
    }
    const impulse::Problem problem(system, *d.impulse);
    impulse::Workspace ws(system, problem);
    const impulse::Result result = impulse::solve(system, ws, state, problem);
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
