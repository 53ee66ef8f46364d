// Output of `kanedyn sweep`: the table as CSV and the plot against the swept variable.
#pragma once

#include "kanedyn/sensitivity/sweep.hpp"

#include <iosfwd>
#include <string>

namespace kanedyn::io {

// CSV with a header row: the variable, the coordinates, the exit speeds, impulses, energies, and
// the derivatives along the variable when they were computed.
void write_csv(std::ostream& os, const kane::System& system, const impulse::Problem& problem,
               const sensitivity::SweepResult& r);

// One panel each for the exit speeds, the impact impulses (when there are impacts) and the kinetic
// energy before, after and lost, against the variable (.svg or .png through gnuplot).
void plot_sweep(const std::string& output, const kane::System& system, const impulse::Problem& problem,
                const sensitivity::SweepResult& r);

}  // namespace kanedyn::io
