#!/usr/bin/env bash
# Design over the four-bar's configurations (docs/sensitivity.md): the crank angle q1 at which the
# particle's strike gives the coupler the largest exit speed u3, and the one that loses the least
# kinetic energy; then the exit speeds over the whole crank range. Run from a build tree's parent,
# or give the kanedyn program: KANEDYN=build/bin/kanedyn examples/fourbar_design.sh
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
kanedyn=${KANEDYN:-$here/../build/bin/kanedyn}
out=${OUT:-.}

"$kanedyn" optimize "$here/fourbar.yaml" --maximize u3 --over q1=0:1.2 --plot "$out/fourbar_max_u3.svg"
"$kanedyn" optimize "$here/fourbar.yaml" --minimize energy_lost --over q1=-1:1.2 --plot "$out/fourbar_min_loss.svg"
"$kanedyn" sweep "$here/fourbar.yaml" --vary q1=-1:1.2:200 --csv "$out/fourbar_sweep.csv" --plot "$out/fourbar_sweep.svg"
