#!/bin/sh
# The old --plot wrote into the predictable $TMPDIR/kanedyn-plot-<pid>-0, accepted that folder when
# it existed (someone else's) and followed a symlink planted in it: here "the attacker" makes the
# folder of the next kanedyn's pid with plot.gp a symlink to precious.txt, and --plot overwrote
# precious.txt with its gnuplot script. Contained with TMPDIR in a scratch folder, which is
# removed at the end. Prints the exit status, precious.txt afterwards, and the kanedyn-plot-*
# entries left in TMPDIR (only the planted one: kanedyn's own folder is removed).
# Usage: KANEDYN=build/bin/kanedyn MODEL=examples/pendulum.yaml sh plot_tmpdir_symlink.sh
set -e
SCRATCH=$(mktemp -d); export SCRATCH TMPDIR=$SCRATCH
echo "precious contents" > "$SCRATCH/precious.txt"
rc=0
sh -c '
  d=$TMPDIR/kanedyn-plot-$$-0
  mkdir -p "$d"
  ln -sf "$SCRATCH/precious.txt" "$d/plot.gp"
  exec "$KANEDYN" simulate "$MODEL" --plot "$SCRATCH/p.svg" >/dev/null
' || rc=$?
echo "kanedyn rc=$rc"
echo "--- precious.txt now:"; head -3 "$SCRATCH/precious.txt"
echo "--- left in TMPDIR:"; (cd "$SCRATCH" && ls -d kanedyn-plot-* 2>/dev/null || true)
test -s "$SCRATCH/p.svg" && echo "--- plot written"
rm -rf "$SCRATCH"
