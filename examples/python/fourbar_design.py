"""Four-bar design study: where should the crank be when the particle strikes it?

Sweeps the crank angle q1 at the instant of impact (the linkage re-assembled at every angle,
u4 = 5 the striking speed), finds the angle that gives the crank the largest speed after the
impact, and plots u1 and the impulse R against q1.

    PYTHONPATH=build/python python3 examples/python/fourbar_design.py [figure.png]
"""

import os
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import kanedyn  # noqa: E402

examples = pathlib.Path(os.environ.get("KANEDYN_EXAMPLES", pathlib.Path(__file__).resolve().parents[1]))
out = sys.argv[1] if len(sys.argv) > 1 else "fourbar_design.png"

m = kanedyn.load(examples / "fourbar.yaml")
q1 = np.linspace(-0.8, 1.2, 2001)
sweep = m.impulse_batch(q1=q1)  # C++ threads, one row per angle
u1 = sweep["speeds_after"][:, m.speeds.index("u1")]
R = sweep["impulses"][:, 0]

# The optimum: the grid's best point, refined by Newton on d u1 / d q1 = 0 with the exact
# derivative from jacobians() and a central difference of it for the second derivative.
i = int(np.argmax(u1))
assert 0 < i < len(q1) - 1, "the best angle lies on the edge of the sweep: widen it"
best = q1[i]
for _ in range(8):
    h = 1e-4
    g = [m.jacobians(m.state(q={"q1": best + s}), ["q1"]).speeds_after[0, 0] for s in (-h, 0.0, h)]
    step = g[1] / ((g[2] - g[0]) / (2 * h))
    best -= step
    if abs(step) < 1e-12:
        break
r = m.impulse(m.state(q={"q1": best}))
print(f"largest crank speed after the impact: u1 = {r.speeds_after[0]:.7f} at q1 = {best:.7f} rad "
      f"(R = {r.impulses[0]:.7f})")
print(f"the paper's configuration, q1 = 0.2: u1 = {m.impulse().speeds_after[0]:.7f}")

fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(6, 5))
a.plot(q1, u1)
a.axvline(best, ls="--", c="gray")
a.set_ylabel("u1 after impact")
a.set_title("Four-bar struck by a particle (Bajodah, Hodges & Chen 2004)")
b.plot(q1, R, c="C1")
b.set_ylabel("impulse R")
b.set_xlabel("crank angle q1 at impact [rad]")
fig.tight_layout()
fig.savefig(out, dpi=120)
print(f"figure: {out}")
