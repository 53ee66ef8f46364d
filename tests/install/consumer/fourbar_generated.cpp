// The four-bar through the header that the installed `kanedyn codegen` wrote at this project's
// build time (CMakeLists.txt), against the installed library's solve of the same model.
// Usage: fourbar_generated MODEL.yaml (examples/fourbar.yaml, the model the header came from).
#include "fourbar_impulse.hpp"
#include "kanedyn/kanedyn.hpp"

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
    const kanedyn::kane::State st = kanedyn::file_state(model);
    const kanedyn::impulse::Result r = kanedyn::solve_impulse(model, st);
    double u_after[fourbar::Model::nu], impulse[fourbar::Model::num_impacts];
    const auto status =
        fourbar::solve_impulse(st.q.data(), st.u.data(), st.t, fourbar::default_parameters.data(), u_after, impulse);
    if (status != kanedyn::codegen::Status::ok) {
      std::fprintf(stderr, "fourbar_generated: %s\n", kanedyn::codegen::describe(status));
      return 1;
    }
    // The same tapes and algorithm as the library's, rearranged by the compiler: round-off only.
    double worst = std::abs(impulse[0] - r.impulses[0]);
    for (int i = 0; i < fourbar::Model::nu; ++i) worst = std::max(worst, std::abs(u_after[i] - r.u_after[i]));
    std::printf("generated u1 after the impact: %.9f, largest difference from the library %.1e\n", u_after[0], worst);
    return worst <= 1e-10 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fourbar_generated: %s\n", e.what());
    return 1;
  }
}
