// CompiledModel: a model compiled once (numeric; no GiNaC in this header). It owns every tape the
// model can need — kinematics and holonomic constraints (kane::System), the model's impulse
// problem, the equations of motion with every jump its `simulate:` section can trigger, and, when
// asked for, the tangents for sensitivities. After kanedyn::compile_model returns, nothing symbolic
// runs; the object is immutable and shared freely between threads (each thread brings its own
// workspaces).
#pragma once

#include "kanedyn/dynamics/equations.hpp"
#include "kanedyn/impulse/problem.hpp"
#include "kanedyn/kane/system.hpp"
#include "kanedyn/linearize/linearization.hpp"
#include "kanedyn/sensitivity/tangents.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace kanedyn {

struct SymbolicModel;  // api/symbolic_model.hpp: the derivation, for printing the equations

struct CompileOptions {
  bool tangents = false;              // compile the sensitivity tangents (needs impulse: and state: solve:)
  bool tangents_if_possible = false;  // the tangents when the model has what they need (Python's Model)
  bool equations = false;             // compile the equations of motion even without a `simulate:` section
  bool linearization = false;         // compile the linearization tangents (and the equations of motion)
};

class CompiledModel {
 public:
  const model::Description& description() const { return system_->description(); }
  const kane::System& system() const { return *system_; }

  // The model's `impulse:` problem. Throws kanedyn::Error (with the file) when it has none.
  bool has_impulse() const { return problem_ != nullptr; }
  const impulse::Problem& impulse() const;

  // The equations of motion. Throws kanedyn::Error when they were not compiled (no `simulate:`).
  bool has_equations() const { return equations_ != nullptr; }
  const dynamics::Equations& equations() const;

  // Throws kanedyn::Error when the model was compiled without CompileOptions::tangents.
  const sensitivity::Tangents& tangents() const;

  // Throws kanedyn::Error when the model was compiled without CompileOptions::linearization.
  const linearize::Linearization& linearization() const;

  const SymbolicModel& symbolic() const { return *symbolic_; }

  // The file has a `state:` section (kanedyn::file_state prepares it).
  bool has_state() const;

 private:
  friend CompiledModel compile_model(model::Description description, const CompileOptions& options);
  friend CompiledModel with_linearization(const CompiledModel& model);
  std::shared_ptr<const kane::System> system_;
  std::shared_ptr<const impulse::Problem> problem_;
  std::shared_ptr<const dynamics::Equations> equations_;
  std::shared_ptr<const sensitivity::Tangents> tangents_;
  std::shared_ptr<const linearize::Linearization> linearization_;
  std::shared_ptr<const SymbolicModel> symbolic_;
};

// The names a front end shows beside numbers, each list in the model's order: speeds split as
// the constraint partition splits them, the coordinates the state's `solve:` finds.
struct ModelNames {
  std::string model, file;
  std::vector<std::string> coordinates, speeds, parameters, impacts;
  std::vector<std::string> independent_speeds, dependent_speeds, solved_coordinates;
  std::vector<std::string> points, bodies;
  bool operator==(const ModelNames&) const = default;
};
ModelNames model_names(const CompiledModel& model);

// Derives and compiles a description (the loader's output). Throws kanedyn::Error with the
// file's locations for a model that cannot be compiled.
CompiledModel compile_model(model::Description description, const CompileOptions& options = {});

// The same model with its linearization tangents (and the equations of motion, when they were not
// compiled), from the derivation the model keeps: nothing else is derived again, and the other
// parts are shared with `model`. Not thread-safe against other symbolic work (GiNaC).
CompiledModel with_linearization(const CompiledModel& model);

}  // namespace kanedyn
