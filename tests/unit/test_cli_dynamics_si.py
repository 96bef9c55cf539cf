"""respond and sweep with quantities with units and the one output layout (issue 16):
--omega and --frequency in Hz or rad/s, --settle as a time, the tables `history`,
`points` and `natural_modes`, and the integration split into chunks for the progress bar
(bit-identical to one compiled call)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from demembrane.cli import main

#: A small mesh: the tests check the interface, not the physics.
SMALL = ["--elements", "3", "--order", "4"]
CASE = ["--case", "vhb4905", "--duration", "0.05 s", *SMALL]


def run(*args):
    r = CliRunner().invoke(main, [str(a) for a in args])
    return r.exit_code, r.stdout, r.stderr


def _schema():
    from demembrane.output.schema import PATH

    return json.loads(PATH.read_text())


def _numbers(d: dict) -> dict:
    """The values of a JSON record that a run fixes (not its timings or its words)."""
    skip = {"command_line", "stats"}
    return {k: v for k, v in d.items() if k not in skip}


def test_respond_omega_in_hz_equals_the_presets_frequency():
    rc, out, err = run("respond", *CASE, "--json")
    assert rc == 0, err
    preset = json.loads(out)
    rc, out, err = run("respond", *CASE, "--omega", "29 Hz", "--json")
    assert rc == 0, err
    given = json.loads(out)
    assert _numbers(given) == _numbers(preset)
    assert given["frequency_hz"] == pytest.approx(29, rel=1e-12)
    assert given["units"]["omega"] == "rad/s" and given["units"]["amplitude"] == "m"
    for key in ("phase", "harmonic_amplitude", "settle", "excitation_omega", "dominant_omega"):
        assert given[key] is not None, key  # --case used to drop phase and harmonic_amplitude
    rc, out, err = run("respond", *CASE, "--omega", f"{2 * np.pi * 29!r} rad/s", "--json")
    assert rc == 0, err
    assert json.loads(out)["amplitude"] == pytest.approx(given["amplitude"], rel=1e-9)


def test_respond_omega_overrides_the_case():
    rc, out, err = run("respond", *CASE, "--omega", "35 Hz", "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert d["frequency_hz"] == pytest.approx(35, rel=1e-12)
    assert d["excitation_frequency_hz"] == pytest.approx(70, rel=1e-12)  # Φdc = 0: 2Ω


def test_respond_omega_of_another_dimension_is_one_line_exit_2():
    rc, out, err = run("respond", *CASE, "--omega", "5 kV")
    assert rc == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "--omega" in lines[0] and "a frequency" in lines[0], err


@pytest.mark.parametrize(
    "args, words",
    [
        (["--omega", "3 Hz"], ["--omega", "scales"]),  # a unit without scales
        (["--case", "vhb4905", "--omega", "-3 Hz"], ["--omega", "> 0", "-3 Hz"]),
        (["--case", "vhb4905", "--settle", "0.01"], ["--settle", "0.01 s"]),  # a unit needed
        (["--case", "vhb4905", "--settle", "0.6 s"], ["--settle", "0.5 s", "0.6 s"]),
        (["--omega", "3", "--settle", "400"], ["--settle", "300", "400"]),
    ],
)
def test_respond_input_errors_in_the_users_units(args, words):
    rc, _, err = run("respond", *args)
    lines = err.strip().splitlines()
    assert rc == 2 and len(lines) == 1, err
    for w in words:
        assert w in lines[0], (w, err)


def test_respond_settle_is_a_time_with_a_case():
    rc, out, err = run("respond", *CASE, "--settle", "0.01 s", "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert d["settle"] == pytest.approx(0.01, rel=1e-12) and d["units"]["settle"] == "s"


def test_respond_json_validates_and_every_file_holds_its_numbers(tmp_path):
    import jsonschema
    import pandas as pd
    import xarray as xr

    for tag, args in (("n", ["--omega", "3", "--ac", "0.05", "--pressure", "0.1"]), ("c", [])):
        args = [*args, "--duration", "20", *SMALL] if tag == "n" else CASE
        rc, out, err = run("respond", *args, "--json")
        assert rc == 0, err
        d = json.loads(out)
        jsonschema.validate(d, _schema())
        hist = d["history"]
        assert len(hist["time"]) == len(hist["apex_height"]) == len(hist["apex_stretch"]) > 10
        for ext in ("json", "csv", "nc"):
            rc, _, err = run("respond", *args, "--out", tmp_path / f"{tag}.{ext}")
            assert rc == 0 and "internal error" not in err, err
        assert _numbers(json.loads((tmp_path / f"{tag}.json").read_text())) == _numbers(d)
        csv = pd.read_csv(tmp_path / f"{tag}.csv")
        col = {c.split(" [")[0]: c for c in csv.columns}
        assert csv[col["amplitude"]][0] == d["amplitude"]
        np.testing.assert_array_equal(csv[col["apex_height"]], hist["apex_height"])
        with xr.open_dataset(tmp_path / f"{tag}.nc", engine="h5netcdf") as ds:
            assert float(ds["amplitude"]) == d["amplitude"]
            assert float(ds["phase"]) == d["phase"] and ds["phase"].attrs["units"] == "rad"
            np.testing.assert_array_equal(ds["time"].values, hist["time"])


def test_sweep_frequency_in_hz_with_a_case(tmp_path):
    import jsonschema

    base = ["sweep", *CASE, "--workers", "1", "--quiet"]
    args = [*base, "--frequency", "20 Hz:40 Hz:3"]
    rc, out, err = run(*args, "--json")
    assert rc == 0, err
    d = json.loads(out)
    jsonschema.validate(d, _schema())
    pts = d["points"]
    assert pts["frequency_hz"] == pytest.approx([20, 30, 40], rel=1e-12)
    assert d["units"]["amplitude"] == "m" and d["units"]["omega"] == "rad/s"
    assert all(a > 0 for a in pts["amplitude"]) and d["failed"] == 0
    for key in ("stretch_amplitude", "dominant_omega", "response", "error", "flags"):
        assert len(pts[key]) == 3, key
    assert 55 < d["natural_modes"]["natural_frequency_hz"][0] < 62  # mode 1 of the preset, 58.7 Hz
    assert d["voltage_ac"] == pytest.approx(1500) and d["pressure"] == pytest.approx(80)
    # the same sweep by --omega with units, and by bare Hz
    rc, out, err = run(*base, "--omega", "20Hz:40Hz:3", "--json")
    assert rc == 0, err
    assert json.loads(out)["points"]["amplitude"] == pts["amplitude"]
    rc, out, err = run(*base, "--frequency", "20:40:3", "--json")
    assert rc == 0, err
    assert json.loads(out)["points"]["amplitude"] == pts["amplitude"]
    for ext in ("csv", "nc"):
        rc, _, err = run(*args, "--out", tmp_path / f"s.{ext}")
        assert rc == 0 and "internal error" not in err, err
    import pandas as pd

    csv = pd.read_csv(tmp_path / "s.csv")
    np.testing.assert_array_equal(csv["amplitude [m]"], pts["amplitude"])
    modes = pd.read_csv(tmp_path / "s.natural_modes.csv")
    np.testing.assert_array_equal(
        modes["natural_frequency_hz [Hz]"], d["natural_modes"]["natural_frequency_hz"]
    )


@pytest.mark.parametrize(
    "args, words",
    [
        (["--frequency", "20:30:2"], ["--frequency", "scales"]),
        (["--case", "vhb4905", "--omega", "2:3:2"], ["--omega", "a unit"]),
        (["--case", "vhb4905", "--omega", "20Hz:30Hz:2", "--frequency", "3"], ["--frequency"]),
        (["--case", "vhb4905", "--frequency", "20 V:30 V:2"], ["--frequency", "a frequency"]),
    ],
)
def test_sweep_frequency_errors(args, words):
    rc, _, err = run("sweep", *args, "--quiet")
    lines = err.strip().splitlines()
    assert rc == 2 and len(lines) == 1, err
    for w in words:
        assert w in lines[0], (w, err)


# -- the integration in chunks (the progress bar of respond) --------------------------------


def _trajectory(**kw):
    from demembrane.analyses.integrate import integrate
    from demembrane.analyses.load_history import LoadHistory
    from demembrane.membrane import Membrane

    m = Membrane(3.0, elements=3, order=4)
    return integrate(m, LoadHistory.sinusoidal(0.1, 0.05, 0.05, 3.0), 8.0, **kw)


FIELDS = ("t", "apex_height", "apex_stretch", "sample_t", "samples", "velocities")


@pytest.mark.parametrize("chunk", [1, 7, 250, 10**9])
def test_chunked_integration_is_bit_identical(chunk):
    whole = _trajectory(sample_every=3)
    calls = []
    parts = _trajectory(sample_every=3, chunk_steps=chunk, progress=lambda *a: calls.append(a))
    for name in FIELDS:
        np.testing.assert_array_equal(getattr(parts, name), getattr(whole, name), err_msg=name)
    steps = whole.stats["steps"]
    done = [d for d, _ in calls]
    assert done == sorted(done) and done[-1] == steps and {n for _, n in calls} == {steps}
    if chunk < steps:
        assert len(calls) > 1


def test_a_damped_run_is_not_split_and_reports_once():
    """A damped run's restart is not exact (its kick's acceleration): it runs whole."""
    from demembrane.membrane.dissipation import Damping

    whole = _trajectory(damping=Damping(0.05, 1, "stiffness"))
    calls = []
    parts = _trajectory(
        damping=Damping(0.05, 1, "stiffness"), chunk_steps=5, progress=lambda *a: calls.append(a)
    )
    for name in FIELDS:
        np.testing.assert_array_equal(getattr(parts, name), getattr(whole, name), err_msg=name)
    assert len(calls) == 1


def test_reporting_steps_reaches_respond():
    from demembrane.analyses.integrate import reporting_steps
    from demembrane.analyses.response import respond
    from demembrane.membrane import Membrane

    calls = []
    with reporting_steps(lambda d, n: calls.append((d, n))):
        r = respond(Membrane(3.0, elements=3, order=4), 0.1, 0.05, 0.05, 3.0, 8.0)
    plain = respond(Membrane(3.0, elements=3, order=4), 0.1, 0.05, 0.05, 3.0, 8.0)
    assert len(calls) > 10 and calls[-1][0] == calls[-1][1] == r.trajectory.stats["steps"]
    assert r.amplitude == plain.amplitude and r.phase == plain.phase


def test_respond_shows_no_bar_off_a_terminal_nor_with_quiet():
    args = ["respond", "--omega", "3", "--ac", "0.05", "--duration", "20", *SMALL]
    for extra in ([], ["--quiet"]):
        rc, _, err = run(*args, *extra)
        assert rc == 0 and err == "", err
    rc, _, err = run("-q", *args)
    assert rc == 0 and err == ""
