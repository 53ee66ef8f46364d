#include "kanedyn/sensitivity/study.hpp"

#include "kanedyn/kane/configuration.hpp"

namespace kanedyn::sensitivity {

namespace {
const model::Description& checked(const model::Description& d) {
  if (!d.impulse) throw Error(Location{d.file, 0, 0}, "the model has no 'impulse:' section; add impacts:, applied: or activate:");
  if (!d.state) throw Error(Location{d.file, 0, 0}, "the model has no 'state:' section giving the configuration at the impulse");
  return d;
}
kane::State prepared(const kane::System& s) {
  kane::Workspace ws(s);
  return kane::prepare_state(s, ws);
}
std::vector<std::size_t> solved(const model::Description& d) {
  std::vector<std::size_t> out;
  for (const auto& name : d.state->solve) out.push_back(static_cast<std::size_t>(d.coordinate_index(name)));
  if (out.size() != d.constraints.holonomic.size())
    throw Error(d.state->where, "state: solve: lists " + std::to_string(out.size()) + " coordinate(s) for " +
                                    std::to_string(d.constraints.holonomic.size()) +
                                    " holonomic constraint(s); sensitivities move along the constraints, so list one "
                                    "coordinate per constraint for them to determine");
  return out;
}
}  // namespace

Study::Study(const model::Description& d)
    : system(checked(d)),
      state(prepared(system)),
      problem(system, *d.impulse),
      tangents(system, *d.impulse, solved(d)),
      variables(all_variables(system, problem, tangents)) {}

}  // namespace kanedyn::sensitivity
