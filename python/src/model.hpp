// The Python extension's model: a kanedyn::CompiledModel (immutable, shared) with its names, the
// file's state and pools of per-thread workspaces, so that repeated calls from Python allocate
// nothing and calls from several Python threads at once each get a workspace of their own.
#pragma once

#include "kanedyn/kanedyn.hpp"

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace kanedyn::python {

// Workspaces handed out one per concurrent call; a call returns its workspace when done.
template <typename W>
class Pool {
 public:
  struct Deleter {
    Pool* pool;
    void operator()(W* w) const { pool->release(w); }
  };
  using Handle = std::unique_ptr<W, Deleter>;

  template <typename Make>
  Handle acquire(const Make& make) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        W* w = free_.back().release();
        free_.pop_back();
        return Handle(w, Deleter{this});
      }
    }
    return Handle(make().release(), Deleter{this});
  }

 private:
  void release(W* w) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.emplace_back(w);
  }
  std::mutex mutex_;
  std::vector<std::unique_ptr<W>> free_;
};

// Names shared by a model and every result it returns (for as_dict and repr).
using Names = ModelNames;

struct Model {
  explicit Model(CompiledModel compiled);

  CompiledModel compiled;
  std::shared_ptr<const Names> names;
  std::optional<kane::State> file_state;            // when the model has a `state:` section
  std::optional<impulse::Problem> other_method;     // the impulse problem by the other method
  Pool<impulse::ImpulseWorkspace> impulse_pool[2];  // by impulse::Method
  Pool<kane::KinematicsWorkspace> kinematics_pool;
  // The model with its linearization tangents, compiled from its kept derivation on the first
  // linearize() (under the GIL: the symbolic compile is not thread-safe).
  std::shared_ptr<const CompiledModel> linearizable;

  const kane::System& system() const { return compiled.system(); }
  const impulse::Problem& problem(impulse::Method method) const;
  Pool<impulse::ImpulseWorkspace>::Handle impulse_workspace(impulse::Method method);
  Pool<kane::KinematicsWorkspace>::Handle kinematics_workspace();

  // The file's state, or zeros with the default parameters when the model has no `state:`.
  kane::State base_state() const;

  // The state a call starts from: `given`, which must be this model's (a ValueError naming both
  // models otherwise: another model's sizes would be read out of bounds), or, when null, the file's
  // (a located error when the model has no `state:`).
  const kane::State& start(const struct StateView* given) const;
};

// A State with the names of its entries, which also say which model made it.
struct StateView {
  kane::State state;
  std::shared_ptr<const Names> names;
};

}  // namespace kanedyn::python
