"""--harmonics on critical, critical-curve, path and tune, and --harmonic on tune: bad
values are one-line errors with exit status 2, before any work; good ones reach the
records (issue 15)."""

import json

import pytest

from tests.reliability._cli import one_line_error, run

COMMANDS = (["critical"], ["critical-curve", "--prestretch", "3"], ["path"], ["tune"])
BAD = ("0:201", "-1", "1.5", "a:b", "3:1", "", "0:8:2")


@pytest.mark.parametrize("bad", BAD)
@pytest.mark.parametrize("command", COMMANDS, ids=lambda c: c[0])
def test_bad_harmonics_are_refused_in_one_line(command, bad):
    rc, _, err = run(*command, "--harmonics", bad)
    one_line_error(rc, err, 2, "--harmonics", "200")


@pytest.mark.parametrize("bad", ("201", "-1", "1.5", "x"))
def test_bad_harmonic_of_tune_is_refused_in_one_line(bad):
    rc, _, err = run("tune", "--harmonic", bad)
    one_line_error(rc, err, 2, "--harmonic")


def test_the_records_name_the_harmonics_checked():
    rc, out, err = run("critical", "--voltage", "0.1", "--harmonics", "0:3", "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert d["kind"] == "fold" and d["harmonic"] == 0 and d["stability_harmonics"] == [0, 1, 2, 3]
    assert d["fold_pressure"] == d["pressure"]
    rc, out, err = run("path", "--steps", "2", "--harmonics", "1:2", "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert d["stability_harmonics"] == [1, 2]
    assert d["points"]["unstable_harmonics"] == ["", "", ""]
    rc, out, err = run("tune", "--pressure", "0.1", "--harmonic", "2", "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert d["harmonic"] == 2 and d["stability_harmonics"] == list(range(9))
    assert d["points"]["stable"][0]


def test_tune_of_a_harmonic_gives_its_modes_in_the_whole_spectrum():
    import numpy as np

    import demembrane as dm

    m = dm.Membrane(3.0)
    t = dm.tune(m, 0.2, 0.1, harmonic=2, count=3)
    sp = dm.mode_spectrum(dm.solve_equilibrium(m, 0.2, 0.1), harmonics=2, count=3)
    # the same K_2, M_2 and eigen-solver: equal to round-off
    np.testing.assert_allclose(t.points[0].omega, np.sort(sp.omega), rtol=1e-12)
    assert t.harmonic == 2 and t.points[0].stable and t.points[0].unstable_harmonics == ()
