"""impulse_batch against a loop of single solves, and one model shared by Python threads."""

import _thread
import threading
import time

import numpy as np
import pytest

# Newton stops at max |f| < 1e-13 from different starting points (the previous point of the batch
# against the file's state), so the two paths agree to the solve's sensitivity times that: 1e-10
# leaves room.
AGREE = 1e-10


def test_batch_equals_loop_of_single_solves(fourbar):
    q1 = np.linspace(0.0, 1.2, 41)
    batch = fourbar.impulse_batch(q1=q1, threads=2)
    for i, v in enumerate(q1):
        s = fourbar.state(q={"q1": v})
        r = fourbar.impulse(s)
        np.testing.assert_allclose(batch["q"][i], s.q, atol=AGREE)
        np.testing.assert_allclose(batch["speeds_after"][i], r.speeds_after, atol=AGREE)
        np.testing.assert_allclose(batch["impulses"][i], r.impulses, atol=AGREE)
        np.testing.assert_allclose(batch["kinetic_energy"][i], r.kinetic_energy, atol=AGREE)


def test_batch_does_not_depend_on_thread_count(fourbar):
    m3 = np.linspace(0.5, 3.0, 5000)
    one = fourbar.impulse_batch(m3=m3, threads=1)
    two = fourbar.impulse_batch(m3=m3, threads=2)
    # A parameter leaves the configuration alone: the same floating-point operations, bit for bit.
    np.testing.assert_array_equal(one["speeds_after"], two["speeds_after"])
    assert one["speeds_after"].shape == (5000, 4) and one["impulses"].shape == (5000, 1)


def test_batch_of_coordinates_does_not_depend_on_thread_count(fourbar):
    # q1 moves the solved coordinates: every point ends the same Newton iterations from the same
    # start, however the points are shared out (threads of at least 1024 points each).
    q1 = np.linspace(0.0, 1.2, 5000)
    one = fourbar.impulse_batch(q1=q1, threads=1)
    for threads in (2, 3, 4):
        other = fourbar.impulse_batch(q1=q1, threads=threads)
        for key in ("q", "speeds_after", "impulses", "kinetic_energy"):
            np.testing.assert_array_equal(one[key], other[key], err_msg=f"{key}, {threads} threads")


def test_batch_error_names_the_point(fourbar):
    import kanedyn
    # L3 = 100: no assembly (test_errors.py), found at the second point.
    with pytest.raises(kanedyn.SolveError, match="point 1 .L3 = 100"):
        fourbar.impulse_batch(L3=[2.5, 100.0])


def test_threads_share_one_model(fourbar):
    # Each thread solves at its own crank angle; every answer must be the serial one.
    angles = np.linspace(0.1, 1.0, 8)
    serial = [fourbar.impulse(fourbar.state(q={"q1": a})).speeds_after for a in angles]
    results = [None] * len(angles)

    def work(i):
        for _ in range(50):
            results[i] = fourbar.impulse(fourbar.state(q={"q1": angles[i]})).speeds_after
            fourbar.jacobians(fourbar.state(q={"q1": angles[i]}), ["m3"])

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(angles))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for got, want in zip(results, serial):
        np.testing.assert_array_equal(got, want)


def test_ctrl_c_stops_a_batch(fourbar):
    # SIGINT as Ctrl-C sends it, 50 ms into a batch that takes about a second: the call must end
    # with KeyboardInterrupt (the calling thread looks at Python's signals between blocks).
    timer = threading.Timer(0.05, _thread.interrupt_main)
    timer.start()
    start = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        fourbar.impulse_batch(m3=np.linspace(0.5, 3.0, 10**6))
    timer.join()
    assert time.perf_counter() - start < 0.5
