"""The interpreter exits while a kanedyn call runs in a daemon thread: the process ends with the
script's status, not SIGABRT ("FATAL: exception not rethrown", "terminate called without an active
exception"). CPython ends a thread that takes the GIL during finalization with pthread_exit; the
extension's GIL guards (python/src/gil.hpp) make such a thread wait for the exit instead."""

import os
import subprocess
import sys

import pytest

from conftest import EXAMPLES

# Each call is still running when the main thread returns after 0.3 s: a million batch points
# (about 1 us each on one thread), a 5e4 s pendulum run, 10^8 Jacobians in a loop.
CALLS = {
    "impulse_batch": "four.impulse_batch(q1=np.linspace(0, 1.2, 1_000_000), threads=1)",
    "impulse_batch_threads": "four.impulse_batch(q1=np.linspace(0, 1.2, 1_000_000), threads=2)",
    "simulate": "pend.simulate(5e4)",
    "jacobians": "[four.jacobians() for _ in range(10**8)]",
}

SCRIPT = """
import threading, time
import numpy as np
import kanedyn
four = kanedyn.load({four!r})
pend = kanedyn.load({pend!r})
threading.Thread(target=lambda: {call}, daemon=True).start()
time.sleep(0.3)
print("main thread done")
"""


@pytest.mark.parametrize("call", sorted(CALLS))
def test_exit_while_a_call_runs_in_a_daemon_thread(call):
    script = SCRIPT.format(four=str(EXAMPLES / "fourbar.yaml"), pend=str(EXAMPLES / "pendulum.yaml"),
                           call=CALLS[call])
    for _ in range(3):  # the abort came in 3 runs of 3; the race is about when the worker takes the GIL
        done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60,
                              env=os.environ)
        assert done.returncode == 0, (done.returncode, done.stderr[-2000:])
        assert done.stdout.strip() == "main thread done"
