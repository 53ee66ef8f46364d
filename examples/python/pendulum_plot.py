"""A simulation plot: the large-amplitude pendulum of examples/pendulum.yaml, angle and energy.

    PYTHONPATH=build/python python3 examples/python/pendulum_plot.py [figure.png]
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
out = sys.argv[1] if len(sys.argv) > 1 else "pendulum.png"

m = kanedyn.load(examples / "pendulum.yaml")
s = m.simulate()
crossings = [e["time"] for e in s.events if e["name"] == "upward"]
print(f"{len(s.t)} samples, {len(s.events)} events; period from the crossings: {np.diff(crossings).mean():.9f} s")

fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(6, 5))
a.plot(s.t, s.q[:, 0])
for t in crossings:
    a.axvline(t, c="gray", lw=0.5)
a.set_ylabel("q1 [rad]")
a.set_title(m.name)
b.plot(s.t, s.energy - s.energy[0])
b.set_ylabel("energy drift [J]")
b.set_xlabel("t [s]")
fig.tight_layout()
fig.savefig(out, dpi=120)
print(f"figure: {out}")
