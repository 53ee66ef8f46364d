// kanedyn: constrained multibody dynamics by Kane's method. The one header a program needs for
// the common tasks (docs/architecture.md describes the modules behind it):
//
//   const kanedyn::CompiledModel m = kanedyn::load("examples/fourbar.yaml");
//   const impulse::Result r = kanedyn::solve_impulse(m, kanedyn::file_state(m));
#pragma once

#include "kanedyn/api/compiled_model.hpp"
#include "kanedyn/api/tasks.hpp"
#include "kanedyn/error.hpp"
#include "kanedyn/io/load.hpp"
