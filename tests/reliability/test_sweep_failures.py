"""Classes 4–7, 11, 12 of issue 13 for respond, sweep and periodic: input errors are exit 2
naming the option (InputError naming the parameter in Python), failed points are reported
in every output, every point failed is exit 1, and every output carries the same flags."""

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from demembrane import InputError, NumericalError
from demembrane.analyses.response import dynamic_membrane, respond
from demembrane.analyses.sweep import sweep
from demembrane.cli import main
from demembrane.membrane import MembraneSpec
from demembrane.membrane.dissipation import Damping

#: The sweeps' membrane: λ0 = 3 on the dynamics mesh.
DYNAMIC = MembraneSpec(3.0, mesh="dynamics")


def run(*args):
    """(exit status, stdout, stderr) of the command line, in this process (fast)."""
    r = CliRunner().invoke(main, list(args))
    return r.exit_code, r.stdout, r.stderr


def one_line_error(rc, err, code, *words):
    assert rc == code, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("demembrane: error:"), err
    assert "Traceback" not in err
    for w in words:
        assert w in lines[0], (w, lines[0])


BASE = ["--pressure", "0.1", "--voltage", "0.1", "--quiet"]


@pytest.mark.parametrize(
    "opts, flag",
    [
        (["--ac", "nan"], "--ac"),
        (["--ac", "-1"], "--ac"),
        (["--ac", "inf"], "--ac"),
        (["--duration", "0"], "--duration"),
        (["--duration", "-10"], "--duration"),
        (["--duration", "nan"], "--duration"),
        (["--cfl", "0"], "--cfl"),
        (["--settle", "30", "--duration", "20"], "--settle"),
        (["--damping-ratio", "0.01", "--damping-mode", "1000"], "--damping-mode"),
        (["--steps-per-period", "10"], "--steps-per-period"),
        (["--memory-limit", "-1GB"], "--memory-limit"),
        (["--workers", "0"], "--workers"),
    ],
)
def test_sweep_input_errors_are_exit_2_naming_the_option(opts, flag):
    rc, out, err = run("sweep", *BASE, "--omega", "1:2:2", *opts)
    one_line_error(rc, err, 2, flag)
    assert out == ""  # refused before any work: no table


@pytest.mark.parametrize(
    "opts, flag",
    [
        (["--settle", "30", "--duration", "20"], "--settle"),
        (["--settle", "-1"], "--settle"),
        (["--damping-ratio", "0.01", "--damping-mode", "1000"], "--damping-mode"),
        (["--ac", "nan"], "--ac"),
        (["--duration", "-1"], "--duration"),
        (["--omega", "0"], "--omega"),
    ],
)
def test_respond_input_errors_are_exit_2_naming_the_option(opts, flag):
    args = ["respond", "--pressure", "0.1", "--voltage", "0.1", "--duration", "5"]
    if "--omega" not in opts:
        args += ["--omega", "2"]
    rc, _, err = run(*args, *opts)
    one_line_error(rc, err, 2, flag)


@pytest.mark.parametrize(
    "opts, flag",
    [
        (["--omega", "3:2:10"], "--omega"),
        (["--omega", "2:2:10"], "--omega"),
        (["--omega", "2:3:1"], "--omega"),
        (["--frequency", "3"], "--frequency"),
        (["--frequency", "30:40:5"], "--frequency"),
    ],
)
def test_periodic_input_errors(opts, flag):
    rc, _, err = run("periodic", "--pressure", "0.1", "--voltage", "0.1", "--ac", "0.01", *opts)
    one_line_error(rc, err, 2, flag)


def test_sweep_with_a_case_names_its_real_options():
    rc, _, err = run("sweep", "--case", "vhb4905", "--omega", "1:2:2", "--quiet")
    one_line_error(rc, err, 2, "--omega")
    assert "--omega-range" not in err


NAN = float("nan")


@pytest.mark.parametrize(
    "kw, name",
    [
        ({"ac": NAN}, "ac"),
        ({"ac": -1.0}, "ac"),
        ({"duration": -1.0}, "duration"),
        ({"duration": NAN}, "duration"),
        ({"workers": 0}, "workers"),
        ({"workers": 1.5}, "workers"),
        ({"cfl": 1.5}, "cfl"),
        ({"settle": 10.0}, "settle"),
        ({"omegas": [1.0, NAN]}, "omegas"),
        ({"omegas": []}, "omegas"),
        ({"memory_limit": 0}, "memory_limit"),
        ({"steps_per_period": 3}, "steps_per_period"),
        ({"modes": 0}, "modes"),
    ],
)
def test_sweep_api_validates_every_argument(kw, name):
    args = {"ac": 0.01, "omegas": [1.0, 2.0], "duration": 5.0} | kw
    with pytest.raises(InputError, match=name):
        sweep(DYNAMIC, 0.1, 0.1, args.pop("ac"), args.pop("omegas"), args.pop("duration"),
              progress=False, **args)  # fmt: skip


@pytest.mark.parametrize(
    "kw, name",
    [
        ({"ac": NAN}, "ac"),
        ({"omega": -2.0}, "omega"),
        ({"duration": 0.0}, "duration"),
        ({"settle": 30.0}, "settle"),
        ({"cfl": 0.0}, "cfl"),
        ({"dt": 1.0}, "dt"),
        ({"damping": Damping(0.01, 1000)}, "damping mode"),
        ({"breakdown_field": -1.0}, "breakdown_field"),
    ],
)
def test_respond_api_validates_every_argument(kw, name):
    args = {"ac": 0.01, "omega": 2.0, "duration": 5.0} | kw
    m = dynamic_membrane(3.0)
    with pytest.raises(InputError, match=name):
        respond(m, 0.1, 0.1, args.pop("ac"), args.pop("omega"), args.pop("duration"), **args)


# -- failed points ----------------------------------------------------------------------

#: Φac = 0.13 folds the membrane at Ω = 1 (a stretch reaches 0) but not at the others.
PARTLY = ["sweep", *BASE, "--ac", "0.13", "--omega", "1:12:4", "--duration", "20"]


def test_every_point_failed_is_exit_1_with_the_first_reason(tmp_path):
    out = tmp_path / "s.json"
    for extra in ([], ["--json"], ["--out", str(out)]):
        rc, stdout, err = run("sweep", *BASE, "--ac", "1", "--omega", "1:2:2", *extra)
        one_line_error(rc, err, 1, "every point", "2 of 2", "omega = 1")
        assert stdout == ""
    assert not out.exists() and not (tmp_path / "s.json.journal").exists()
    with pytest.raises(NumericalError, match="every point"):
        sweep(DYNAMIC, 0.1, 0.1, 1.0, [1.0, 2.0], 20.0, workers=1, progress=False)


def test_partly_failed_sweep_reports_the_reasons_in_every_output(tmp_path):
    rc, out, err = run(*PARTLY)
    assert rc == 0 and "1 of 4 sweep points failed" in err
    assert "failed: " in out and "1 failed" in out
    rc, out, err = run(*PARTLY, "--json")
    d = json.loads(out)
    assert rc == 0 and d["failed"] == 1 and "1 of 4" in err
    points = d["points"]
    assert points["error"][0] and all(e == "" for e in points["error"][1:])
    assert points["amplitude"][0] is None and all(a is not None for a in points["amplitude"][1:])
    assert points["response"][0] == "failed" and "1 of 4" in d["notes"][0]
    for ext in ("json", "csv", "nc"):
        path = tmp_path / f"s.{ext}"
        rc, _, err = run(*PARTLY, "--out", str(path))
        assert rc == 0 and "1 of 4" in err
        if ext == "json":
            d = json.loads(path.read_text())
            assert d["failed"] == 1 and d["points"]["error"][0]
        elif ext == "csv":
            assert "error" in path.read_text().splitlines()[0]
            assert "stretches" in path.read_text()  # the reason itself
        else:
            import xarray as xr

            with xr.open_dataset(path) as ds:
                assert int(ds["failed"]) == 1  # a number: a variable of its own
                assert "stretches" in str(ds["error"].values[0])
                assert all(str(e) == "" for e in ds["error"].values[1:])


# -- flags ------------------------------------------------------------------------------

#: φ(t) swings past the flat loss-of-tension voltage (0.68 at λ0 = 1.2)
SLACK = ["--prestretch", "1.2", "--voltage", "0.4", "--ac", "0.4", "--duration", "10"]


@pytest.mark.parametrize("omega", ["1", "2"])
def test_respond_and_sweep_carry_the_same_flags(tmp_path, omega):
    rc, out, err = run("respond", *SLACK, "--omega", omega)
    assert rc == 0 and "loss of tension" in err
    rc, out, _ = run("respond", *SLACK, "--omega", omega, "--json")
    assert rc == 0 and any("loss of tension" in f for f in json.loads(out)["flags"])
    path = tmp_path / "r.json"
    rc, _, _ = run("respond", *SLACK, "--omega", omega, "--out", str(path))
    assert rc == 0 and any("loss of tension" in f for f in json.loads(path.read_text())["flags"])
    rc, out, _ = run("sweep", *SLACK, "--omega", omega, "--json", "--quiet")
    assert rc == 0 and any("loss of tension" in f for f in json.loads(out)["points"]["flags"][0])
    rc, out, _ = run("sweep", *SLACK, "--omega", omega, "--quiet")
    assert rc == 0 and "loss of tension" in out


@pytest.mark.parametrize("field", [0.5, 1.0])
def test_breakdown_is_flagged_by_respond_when_given(field):
    m = dynamic_membrane(3.0)
    r = respond(m, 0.1, 0.1, 0.05, 2.0, 5.0, breakdown_field=field)
    # the true field φλ1λ2 reaches ≈ 0.15·9 > 1 at λ0 = 3
    assert any("breakdown" in f for f in r.flags)
    assert not any("breakdown" in f for f in respond(m, 0.1, 0.1, 0.05, 2.0, 5.0).flags)


@pytest.mark.parametrize("field", [0.5, 1.0])
def test_orbits_are_flagged(field):
    from demembrane.analyses.periodic import periodic_orbit

    m = dynamic_membrane(3.0)
    o = periodic_orbit(m, 0.1, 0.1, 0.01, 3.0, breakdown_field=field)
    assert any("breakdown" in f for f in o.flags) and "flags" in o.to_dict()
    assert math.isfinite(o.amplitude) and np.isfinite(o.multipliers).all()
