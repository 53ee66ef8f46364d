"""Numbers read the same under any locale (issue 30 (c) 14).

A program that calls locale.setlocale(LC_ALL, "de_DE.UTF-8") (Python's locale module, GUI
toolkits) made the C library's strtod stop at the '.' of "1.0": load(fourbar) failed with
"parameter 'L1' must be a finite number, got '1.0'". Each check runs in a child interpreter, so
that the locale it sets does not reach the other tests.
"""

import json
import os
import shutil
import subprocess
import sys

import pytest

from conftest import EXAMPLES, ROOT

# Locales whose decimal point is a comma, as `locale -a` may list them.
COMMA_LOCALES = ["de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8", "nl_NL.UTF-8", "nl_NL.utf8"]

CHILD = r"""
import json, locale, sys
import kanedyn
import kanedyn.attitude

def numbers():
    m = kanedyn.load(sys.argv[1] + "/fourbar.yaml")
    text = ("kanedyn: 1\nparameters: {l: 0.75, m: 1.5e-1}\ncoordinates: [q1]\nspeeds: {u1: q1'}\n"
            "frames: {N: inertial}\npoints:\n  O: {fixed_in: N}\n"
            "  P: {from: O, position: [0.5*l*sin(q1), -l*cos(q1), 0], frame: N}\n"
            "particles:\n  P: {mass: m}\nstate: {coordinates: {q1: 0.25}, speeds: {u1: 1.5}}\n")
    p = kanedyn.loads(text)
    scenario = kanedyn.attitude.run(sys.argv[1] + "/attitude/pi_flight.yaml")["scenario"]
    return {"fourbar": m.parameters, "R": [float(x) for x in m.impulse().impulses],
            "pendulum": p.parameters, "q1": float(p.state().q[0]), "scenario": repr(scenario)}

before = numbers()
locale.setlocale(locale.LC_ALL, sys.argv[2])
assert locale.localeconv()["decimal_point"] == ",", locale.localeconv()["decimal_point"]
try:
    after = numbers()
except Exception as e:
    after = {"error": type(e).__name__ + ": " + str(e)}
print(json.dumps({"before": before, "after": after}))
"""


def _listed_locales():
    try:
        out = subprocess.run(["locale", "-a"], capture_output=True, text=True, check=True).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        return []
    return [name for name in COMMA_LOCALES if name in out]


@pytest.fixture(scope="module")
def comma_locale(tmp_path_factory):
    """(locale name, environment): an installed comma locale, else one built with localedef."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(sys.path)
    listed = _listed_locales()
    if listed:
        return listed[0], env
    # None installed (a minimal container): build de_DE.UTF-8 into a private folder and point
    # glibc at it with LOCPATH. Without localedef the test fails: a skip would hide the check.
    localedef = shutil.which("localedef")
    assert localedef, "localedef is not installed (Debian: libc-bin, with the locales package's sources)"
    folder = tmp_path_factory.mktemp("locales")
    r = subprocess.run([localedef, "-i", "de_DE", "-f", "UTF-8", str(folder / "de_DE.UTF-8")],
                       capture_output=True, text=True)
    assert (folder / "de_DE.UTF-8").is_dir(), f"localedef failed ({r.returncode}): {r.stderr}"
    env["LOCPATH"] = str(folder)
    return "de_DE.UTF-8", env


def test_numbers_read_the_same_under_a_comma_locale(comma_locale):
    name, env = comma_locale
    r = subprocess.run([sys.executable, "-c", CHILD, str(EXAMPLES), name], capture_output=True, text=True, env=env,
                       cwd=ROOT, timeout=120)
    assert r.returncode == 0, r.stderr
    result = json.loads(r.stdout)
    before, after = result["before"], result["after"]
    assert "error" not in after, after["error"]
    # The impulse's last bit may differ from run to run (the order of a sum follows memory
    # addresses, issue 30 (b)); the numbers read from the text are exact.
    assert after.pop("R") == pytest.approx(before.pop("R"), rel=1e-12)
    assert after == before
    assert before["pendulum"] == {"l": 0.75, "m": 0.15}
    assert before["q1"] == 0.25
