"""The file's limits (docs/reliability.md) hold through Python too: a duration passed to
Model.simulate meets the same check (dynamics::simulate, model::run_length_problem) as the file's
duration read by the loader, with the same words."""

import math
import subprocess

import pytest

import kanedyn
from conftest import CLI, EXAMPLES

PENDULUM = EXAMPLES / "pendulum.yaml"  # output: 0.01 s


def test_simulate_duration_meets_the_files_sample_limit(tmp_path):
    m = kanedyn.load(PENDULUM)
    # 1e9 s at 0.01 s per sample is 1e11 samples, beyond 10^7: refused before any allocation.
    with pytest.raises(kanedyn.KanedynError) as info:
        m.simulate(duration=1e9)
    assert "duration / output = 1e+11 samples exceeds the limit of 10^7" in info.value.message
    # The same file with that duration written in it: the loader's words.
    f = tmp_path / "long.yaml"
    f.write_text(PENDULUM.read_text().replace("duration: 10", "duration: 1e9"))
    done = subprocess.run([CLI, "simulate", str(f)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 1
    assert "duration / output = 1e+11 samples exceeds the limit of 10^7" in done.stderr


@pytest.mark.parametrize("duration", [0.0, -1.0, math.inf, math.nan])
def test_simulate_duration_must_be_positive_and_finite(duration):
    m = kanedyn.load(PENDULUM)
    with pytest.raises(kanedyn.KanedynError, match="duration must be positive and finite"):
        m.simulate(duration=duration)


def test_ctrl_c_stops_a_run_between_its_samples():
    # A run whose only samples are its start and end (output = duration): Ctrl-C was looked for only
    # after a sample, so it waited for the whole run. It is now looked for every 256 right-hand
    # sides (dynamics::Options::poll). The pendulum at rtol 1e-12 over 1e6 s takes minutes.
    import _thread
    import threading
    import time

    text = PENDULUM.read_text().replace("duration: 10", "duration: 1e6").replace("output: 0.01", "output: 1e6")
    m = kanedyn.loads(text, "long_run.yaml")
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    start = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        m.simulate()
    timer.join()
    assert time.perf_counter() - start < 5  # 0.3 s, and one poll interval; generous for a loaded machine


def test_loads_meets_the_file_size_limit():
    # kanedyn.loads had no limit at all; a file over 16 MiB is refused before parsing, and so is text.
    big = (EXAMPLES / "fourbar.yaml").read_text() + "#" * (16 << 20)
    with pytest.raises(kanedyn.KanedynError) as info:
        kanedyn.loads(big, "big.yaml")
    assert info.value.message == ("the input is larger than the limit of 16 MiB (is it a model file? split large "
                                  "data out of it)")
    assert (info.value.file, info.value.line) == ("big.yaml", 1)
    with pytest.raises(kanedyn.KanedynError, match="contains NUL bytes"):
        kanedyn.loads("kanedyn: 1\n\0", "nul.yaml")


def test_a_huge_flow_list_is_refused_before_parsing():
    # The reproducer's 15 MB `description:` flow list (under the 16 MiB limit) took 2 GB inside
    # yaml-cpp and died with "internal error: std::bad_alloc"; 300 000 items are refused at once.
    text = "kanedyn: 1\ndescription: [" + "1," * 300_000 + "1]\n"
    with pytest.raises(kanedyn.KanedynError) as info:
        kanedyn.loads(text, "list.yaml")
    assert info.value.message.startswith("the input has 300003 YAML items (commas, brackets and lines), beyond the "
                                         "limit of 200000")
