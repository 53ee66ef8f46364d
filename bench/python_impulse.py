"""Speed of the Python package on the four-bar (figures for docs/performance.md).

  1. per-call cost of m.impulse() against the same solve in a C++ loop, in the same process;
  2. m.impulse_batch over 10^6 crank angles on one thread against kanedyn::sweep on one thread,
     and on every core;
  3. the route a SymPy user would otherwise write: Q, C and G lambdified, the 7 x 7
     impulse-momentum system (multipliers for the constraints) solved by NumPy, checked against
     the paper's numbers.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_impulse.py [--points N]
"""

import argparse
import os
import pathlib
import time

import numpy as np

import kanedyn

ROOT = pathlib.Path(__file__).resolve().parents[1]


def per_call(f, seconds=1.0):
    n, elapsed = 1000, 0.0
    while elapsed < seconds:
        n *= 4
        start = time.perf_counter()
        for _ in range(n):
            f()
        elapsed = time.perf_counter() - start
    return elapsed / n


def sympy_route():
    try:
        import sympy as sp
    except ImportError:
        return None
    q = sp.symbols("q1 q2 q3 y3")
    L1, L2, L3, L4, m1, m2, m3, x3 = sp.symbols("L1 L2 L3 L4 m1 m2 m3 x3")
    q1, q2, q3, y3 = q
    # Speeds u1 = L1 q1', u2 = q2', u3 = q3', u4 = y3': q' = D u.
    D = sp.diag(1 / L1, 1, 1, 1)
    points = {"P1": sp.Matrix([L1 * sp.cos(q1), L1 * sp.sin(q1)]), "P2": sp.Matrix([q2, q3]),
              "P3": sp.Matrix([x3, y3])}
    J = {k: p.jacobian(q) * D for k, p in points.items()}
    Q = m1 * J["P1"].T * J["P1"] + m2 * J["P2"].T * J["P2"] + m3 * J["P3"].T * J["P3"]
    f = sp.Matrix([q2**2 + q3**2 - L3**2, L4 + q3 - sp.sqrt(L2**2 - (q2 - L1 * sp.cos(q1))**2) - L1 * sp.sin(q1)])
    C = f.jacobian(q) * D
    n = sp.Matrix([0, 1])
    G = (J["P1"] - J["P3"]).T * n  # P1 receives +R n, P3 receives -R n
    args = list(q) + [L1, L2, L3, L4, m1, m2, m3, x3]
    fQ, fC, fG = (sp.lambdify(args, e, "numpy") for e in (Q, C, G))
    return fQ, fC, fG


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=10**6)
    a = ap.parse_args()
    m = kanedyn.load(ROOT / "examples" / "fourbar.yaml")
    s = m.file_state

    py = per_call(lambda: m.impulse(s))
    cpp = m._core._time_impulse(200000)
    print(f"impulse, four-bar: m.impulse(s) {py * 1e6:.3f} us per call, C++ solve {cpp * 1e6:.3f} us "
          f"-> Python overhead {(py - cpp) * 1e6:.3f} us per call")

    q1 = np.linspace(0.0, 1.2, a.points)
    t0 = time.perf_counter()
    m.impulse_batch(q1=q1, threads=1)
    batch1 = (time.perf_counter() - t0) / a.points
    sweep1 = m._core._time_sweep(f"q1=0:1.2:{a.points}")
    t0 = time.perf_counter()
    m.impulse_batch(q1=q1)
    batch_all = (time.perf_counter() - t0) / a.points
    print(f"batch over {a.points} crank angles: impulse_batch one thread {batch1 * 1e6:.3f} us per point, "
          f"kanedyn::sweep one thread {sweep1 * 1e6:.3f} us -> {100 * sweep1 / batch1:.0f} % of the C++ rate; "
          f"all {os.cpu_count()} cores {batch_all * 1e6:.3f} us per point")

    route = sympy_route()
    if route is None:
        print("sympy not installed (Debian: apt-get install python3-sympy): lambdify route skipped")
        return
    fQ, fC, fG = route
    p = list(m.parameters.values())
    qv, u1v = s.q.tolist(), s.u
    e = 0.8

    def solve():
        Qn, Cn, Gn = np.asarray(fQ(*qv, *p), float), np.asarray(fC(*qv, *p), float), np.asarray(fG(*qv, *p), float)
        # Q (u2 - u1) = G R + C^T mu,  C u2 = 0,  G^T u2 = -e G^T u1.
        K = np.block([[Qn, -Cn.T, -Gn], [Cn, np.zeros((2, 2)), np.zeros((2, 1))],
                      [Gn.T, np.zeros((1, 2)), np.zeros((1, 1))]])
        rhs = np.concatenate([Qn @ u1v, np.zeros(2), -e * (Gn.T @ u1v)])
        return np.linalg.solve(K, rhs)

    x = solve()
    r = m.impulse(s)
    assert np.allclose(x[:4], r.speeds_after, atol=1e-12) and abs(x[6] - r.impulses[0]) < 1e-12
    lam = per_call(solve)
    print(f"sympy lambdify + numpy.linalg.solve: {lam * 1e6:.3f} us per solve (same answer as kanedyn to 1e-12) "
          f"-> m.impulse() is {lam / py:.1f} x faster")


if __name__ == "__main__":
    main()
