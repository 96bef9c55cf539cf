"""The command line: JSON output, tables, and one-line errors with exit status 2."""

import json
import subprocess
import sys

import numpy as np
import pytest
from click.testing import CliRunner

from demembrane.cli import main


def run(*args):
    r = CliRunner().invoke(main, list(args))
    return r.exit_code, r.stdout, r.stderr


def test_modes_json():
    code, out, _ = run(
        "modes",
        "--prestretch",
        "3",
        "--pressure",
        "0.1",
        "--voltage",
        "0.1",
        "--count",
        "7",
        "--harmonics",
        "0",
        "--json",
    )
    assert code == 0
    d = json.loads(out)
    # --harmonics 0: the paper's axisymmetric list; kinds by the surface frame (issue 15)
    modes = d["modes"]
    assert len(modes["omega"]) == 7 and modes["omega"] == sorted(modes["omega"])
    assert modes["kind"][:2] == ["out-of-plane", "radial"]
    assert d["apex_height"] > 0 and d["volume"] > 0
    assert d["stats"]["unknowns"] > 0 and d["stats"]["elapsed_s"] > 0


def test_modes_table_and_material():
    code, out, _ = run("modes", "--pressure", "0.1", "--material", "gent:jm=97.2")
    assert code == 0 and "out-of-plane" in out and "gent" in out


def test_equilibrium_csv_and_json():
    code, out, _ = run("equilibrium", "--pressure", "0.1", "--voltage", "0.1", "--csv")
    assert code == 0
    lines = out.strip().splitlines()
    # normalised: each header names its unit (A: the undeformed radius)
    head = "R [normalised: A],r [normalised: A],z [normalised: A],stretch1,stretch2"
    assert lines[0].startswith(head)
    last = [float(v) for v in lines[-1].split(",")]
    assert last[0] == 1.0 and last[1] == pytest.approx(3.0) and last[4] == pytest.approx(3.0)
    code, out, _ = run("equilibrium", "--pressure", "0.1", "--json")
    assert code == 0 and json.loads(out)["stable"] is True


def test_demo_prints_section4_table():
    code, out, _ = run("demo")
    assert code == 0 and "11.2" in out and "in-plane" in out


@pytest.mark.parametrize(
    "args,needle",
    [
        (["modes", "--prestretch", "-2"], "prestretch"),
        (["modes", "--prestretch", "0.5"], "prestretch"),
        (["modes", "--prestretch", "nan"], "prestretch"),
        (["modes", "--pressure", "inf"], "pressure"),
        (["modes", "--pressure", "5"], "critical"),
        (["modes", "--voltage", "-1"], "voltage"),
        (["modes", "--material", "rubber"], "unknown material"),
        (["modes", "--count", "0"], "count"),
        (["modes", "--prestretch", "abc"], "prestretch"),
        (["modes", "--bogus"], "bogus"),
        (["equilibrium", "--json", "--csv"], "--json"),
    ],
)
def test_bad_input_is_one_line_exit_2(args, needle):
    code, out, err = run(*args)
    assert code == 2
    assert len(err.strip().splitlines()) == 1, err
    assert needle in err and "Traceback" not in err


def test_real_process_has_no_traceback():
    """Through the installed entry point: stderr is one line, exit status 2."""
    p = subprocess.run(
        [sys.executable, "-m", "demembrane", "modes", "--pressure", "9"],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 2
    assert p.stderr.count("\n") == 1 and "beyond the critical state" in p.stderr
    assert "Traceback" not in p.stderr


def test_critical_json():
    code, out, _ = run("critical", "--prestretch", "3", "--voltage", "0.1", "--json")
    assert code == 0
    d = json.loads(out)
    assert d["control"] == "pressure" and d["pressure"] == pytest.approx(0.5207, abs=1e-3)
    for key in ("volume", "apex_height", "stretch1", "stretch2"):
        assert d[key] > 0
    code, out, _ = run("critical", "--prestretch", "3", "--pressure", "0", "--json")
    d = json.loads(out)
    assert code == 0 and d["control"] == "voltage" and d["pressure"] == 0.0
    assert "critical voltage" in run("critical", "--pressure", "0")[1]


def test_critical_curve_json():
    code, out, _ = run("critical-curve", "--prestretch", "2,3", "--points", "8", "--json")
    assert code == 0
    curve = json.loads(out)["curve"]  # the curves one after another
    lams = np.array(curve["prestretch"])
    assert sorted(set(lams.tolist())) == [2.0, 3.0] and lams[0] == 2.0
    for lam in (2.0, 3.0):
        pressure = np.array(curve["pressure"])[lams == lam]
        voltage = np.array(curve["voltage_dc"])[lams == lam]
        assert voltage[0] == 0.0 and pressure[-1] == 0.0
        assert len(pressure) == len(voltage) == 8


def test_tune_json_product_and_failures():
    code, out, _ = run(
        "tune",
        "--prestretch",
        "2,3",
        "--pressure",
        "0:0.9:3",
        "--voltage",
        "0.1",
        "--count",
        "2",
        "--json",
    )
    assert code == 0
    pts = json.loads(out)["points"]  # one table, a column per quantity
    assert len(pts["prestretch"]) == 2 * 3 * 1
    assert pts["prestretch"][0] == 2.0 and pts["pressure"][0] == 0.0
    assert "omega_2" in pts and "omega_3" not in pts and pts["stable"][0] is True
    assert pts["omega_1"][0] > 0 and pts["omega_2"][0] > 0
    beyond = [i for i, w in enumerate(pts["omega_1"]) if w is None]
    assert beyond and all(pts["error"][i] for i in beyond)


def test_snap_through_cli():
    code, out, _ = run("snap-through", "--json")
    lps = json.loads(out)["limit_points"]
    assert code == 0 and lps["kind"] == ["maximum", "minimum"]
    assert lps["pressure"][0] > lps["pressure"][1]


@pytest.mark.parametrize(
    "args,needle",
    [
        (["tune", "--pressure", "5:1:0"], "count"),
        (["tune", "--pressure", "5:1:3"], "stop"),
        (["tune", "--pressure", "a,b"], "pressure"),
        (["tune", "--voltage", "nan"], "voltage"),
        (["critical", "--voltage", "0.1", "--pressure", "0.1"], "not both"),
        (["critical", "--voltage", "0.5"], "critical voltage"),
        (["critical-curve", "--prestretch", "0.5"], "prestretch"),
    ],
)
def test_bad_stability_input(args, needle):
    code, _, err = run(*args)
    assert code == 2 and len(err.strip().splitlines()) == 1 and needle in err, err


def test_path_json_through_the_peak():
    code, out, _ = run(
        "path",
        "--prestretch",
        "3",
        "--voltage",
        "0.1",
        "--step-size",
        "0.05",
        "--steps",
        "40",
        "--json",
    )
    assert code == 0
    d = json.loads(out)
    assert d["limit_points"]["kind"][0] == "maximum"
    assert d["points"]["stable"][0] is True and d["points"]["stable"][-1] is False
    code, out, _ = run("path", "--parameter", "volume", "--volume", "1:30:4", "--json")
    assert code == 0 and len(json.loads(out)["points"]["pressure"]) == 4


def test_respond_json_and_out(tmp_path):
    out = tmp_path / "run.nc"
    code, text, _ = run(
        "respond",
        "--prestretch",
        "3",
        "--pressure",
        "0.1",
        "--voltage",
        "0.1",
        "--ac",
        "0.01",
        "--omega",
        "1.14",
        "--duration",
        "100",
        "--json",
        "--out",
        str(out),
    )
    assert code == 0
    d = json.loads(text)
    assert d["response"] == "superharmonic" and d["amplitude"] > 0
    assert d["dominant_omega"] == pytest.approx(2.28, abs=0.05)
    assert d["stretch_amplitude"] > 0
    import xarray as xr

    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds["apex_height"].attrs["units"] == "1" and ds.attrs["response"] == "superharmonic"
        assert ds["apex_height"].attrs["normalised_by"] == "A"
        assert ds["apex_height"].dims == ("sample",)
    for key in ("phase", "harmonic_amplitude", "dissipated_per_cycle", "settle", "omega"):
        assert key in d
    assert d["voltage_dc"] == 0.1 and d["voltage_ac"] == 0.01 and d["excitation_omega"] == 1.14
    assert len(d["history"]["time"]) == len(d["history"]["apex_height"]) > 100


@pytest.mark.parametrize("ext", [".nc", ".csv", ".json"])
def test_sweep_json_and_out(tmp_path, ext):
    out = tmp_path / f"sweep{ext}"
    code, text, err = run(
        "sweep",
        "--pressure",
        "0.1",
        "--voltage",
        "0.1",
        "--ac",
        "0.01",
        "--omega",
        "1:3:4",
        "--duration",
        "30",
        "--workers",
        "1",
        "--json",
        "--out",
        str(out),
    )
    assert code == 0, err
    d = json.loads(text)
    for key in ("omega", "amplitude", "stretch_amplitude", "dominant_omega", "response"):
        assert len(d["points"][key]) == 4
    assert len(d["points"]["flags"]) == len(d["points"]["error"]) == 4
    assert d["failed"] == 0 and len(d["natural_modes"]["natural_omega"]) > 0
    assert d["voltage_dc"] == 0.1 and d["voltage_ac"] == 0.01 and d["pressure"] == 0.1
    assert out.stat().st_size > 100


@pytest.mark.parametrize(
    "args,needle",
    [
        (["respond", "--omega", "0", "--duration", "10"], "omega"),
        (["respond", "--omega", "1", "--duration", "-5"], "duration"),
        (["respond", "--omega", "1", "--cfl", "2"], "cfl"),
        (["sweep", "--omega", "5:1:0"], "count"),
        (["sweep", "--omega", "1:2:3", "--workers", "0"], "workers"),
        (["sweep", "--omega", "1", "--out", "x.txt", "--duration", "1"], "--out"),
        (["respond", "--omega", "1", "--material", "foo"], "unknown material"),
    ],
)
def test_bad_dynamics_input_cli(args, needle):
    code, _, err = run(*args)
    assert code == 2 and len(err.strip().splitlines()) == 1 and needle in err, err


def test_damping_and_viscoelastic_from_the_cli():
    code, out, err = run(
        "respond",
        "--pressure",
        "0.1",
        "--voltage",
        "0.1",
        "--ac",
        "0.001",
        "--omega",
        "2.2785",
        "--duration",
        "80",
        "--damping-ratio",
        "0.05",
        "--json",
    )
    assert code == 0, err
    d = json.loads(out)
    assert d["settle"] > 0 and 1.4 < d["phase"] < 1.75  # ≈ π/2 at resonance
    assert d["dissipated_per_cycle"] > 0
    code, out, err = run(
        "respond",
        "--case",
        "vhb4905",
        "--set",
        "viscoelastic.preset=vhb-wang2016",
        "--set",
        "duration=0.2 s",
        "--json",
    )
    assert code == 0, err
    d = json.loads(out)
    assert d["settle"] > 0 and d["units"]["settle"] == "s" and d["phase"] is not None
    assert d["harmonic_amplitude"] > 0  # `--case` used to drop phase and harmonic_amplitude
    code, _, err = run("respond", "--omega", "1", "--damping-ratio", "2")
    assert code == 2 and "--damping-ratio" in err and "[0, 1)" in err
    code, _, err = run("respond", "--case", "vhb4905", "--set", "viscoelastic.preset=foo")
    assert code == 2 and "vhb-wang2016" in err


# -- periodic orbits and stability charts (issue 9) ---------------------------------------

PAPER = ["--pressure", "0.1", "--voltage", "0.1", "--ac", "0.01"]


def test_periodic_orbit_json():
    code, out, err = run("periodic", "--omega", "4.5569", *PAPER, "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["stability"] == "unstable (period doubling)" and d["conservative"] is True
    mu = d["multipliers"]
    assert mu["multiplier_real"][0] < -1 and abs(mu["multiplier_imag"][0]) < 1e-9
    assert d["residual"] < 1e-10 and d["amplitude"] > 0
    assert d["omega"] == 4.5569 and d["voltage_ac"] == 0.01 and d["voltage_dc"] == 0.1
    assert len(d["orbit"]["time"]) == len(d["orbit"]["apex_height"]) > 10


def test_periodic_csv_is_one_tidy_table_per_file(tmp_path):
    # was one file of 10 062 rows: every time sample crossed with every multiplier
    import pandas as pd

    out = tmp_path / "p.csv"
    code, _, err = run("periodic", "--omega", "4.557", *PAPER, "--out", str(out))
    assert code == 0, err
    files = sorted(f.name for f in tmp_path.iterdir())
    assert files == ["p.csv", "p.orbit.csv"], files
    mu, orbit = pd.read_csv(out), pd.read_csv(tmp_path / "p.orbit.csv")
    assert 10 < len(mu) < 200 and 10 < len(orbit) < 2000  # 78 multipliers, 386 samples
    assert {"multiplier_real", "multiplier_imag", "multiplier_modulus"} <= set(mu.columns)
    assert (mu["omega [normalised: sqrt(mu/rho)/A]"] == 4.557).all()  # the values on every row
    assert list(orbit.columns) == [
        "time [normalised: A*sqrt(rho/mu)]",
        "apex_height [normalised: A]",
    ]


def test_periodic_continuation_json_and_outputs(tmp_path):
    nc, png = tmp_path / "fr.nc", tmp_path / "fr.png"
    code, out, err = run(
        "periodic",
        "--omega",
        "2:3:12",
        *PAPER,
        "--damping-ratio",
        "0.02",
        "--json",
        "--out",
        str(nc),
        "--plot",
        str(png),
    )
    assert code == 0, err
    d = json.loads(out)
    pts = d["points"]
    n = len(pts["omega"])
    assert n >= 12 and all(pts["stable"])
    assert {"omega", "amplitude", "stability", "max_modulus"} <= set(pts)
    assert set(d["multipliers"]["point"]) == set(pts["point"])
    assert all(m < 1 for m in pts["max_modulus"])  # damped: every multiplier decays
    assert d["mode"] == 1 and d["conservative"] is False
    import xarray as xr

    with xr.open_dataset(nc, engine="h5netcdf") as ds:
        assert ds.sizes["point"] == n
    assert png.stat().st_size > 10_000


def test_periodic_with_a_case_in_hz():
    code, out, err = run("periodic", "--case", "vhb4905", "--frequency", "30", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert abs(d["frequency_hz"] - 30) < 1e-9 and d["amplitude"] > 0
    assert d["units"]["amplitude"] == "m" and d["units"]["voltage_ac"] == "V"


def test_periodic_omega_takes_a_quantity():
    args = ["periodic", "--case", "vhb4905", "--elements", "2", "--order", "2", "--json"]
    code, out, err = run(*args, "--omega", "29 Hz", "--ac", "1.5kV")
    assert code == 0, err
    d = json.loads(out)
    assert d["frequency_hz"] == pytest.approx(29, rel=1e-12) and d["voltage_ac"] == 1500
    code, out, err = run(*args, "--omega", "182.212 rad/s", "--ac", "1.5kV")
    assert code == 0, err
    assert json.loads(out)["omega"] == pytest.approx(182.212, rel=1e-12)
    code, _, err = run(*args, "--frequency", "29", "--ac", "1.5")
    assert code == 2 and "--ac 1.5: give a unit" in err and len(err.strip().splitlines()) == 1


@pytest.mark.slow
def test_stability_chart_json(tmp_path):
    png = tmp_path / "chart.png"
    code, out, err = run(
        "stability-chart",
        "--omega",
        "4:5",
        "--ac",
        "0:0.02",
        *PAPER[:4],
        "--modes",
        "1",
        "--orders",
        "1",
        "--json",
        "--quiet",
        "--plot",
        str(png),
        "--workers",
        "1",
    )
    assert code == 0, err
    d = json.loads(out)
    tips, t = d["tongue_tips"], d["tongues"]
    assert tips["mode"] == [1] and tips["order"] == [1] and tips["kind"] == ["period doubling"]
    assert set(t["mode"]) == {1} and set(t["order"]) == {1}
    b = np.array([t["omega"], t["voltage_ac"]]).T
    assert b[:, 1].max() <= 0.02 + 1e-12 and b[:, 1].min() == 0.0
    assert b[:, 0].min() < tips["tip_omega"][0] < b[:, 0].max()
    w1 = d["natural_modes"]["natural_omega"][0]
    assert w1 == pytest.approx(tips["tip_omega"][0] / 2, rel=1e-12)
    assert d["voltage_ac_max"] == 0.02 and d["voltage_dc"] == 0.1
    assert png.stat().st_size > 10_000


def test_stability_chart_with_a_case_in_si(tmp_path):
    import pandas as pd

    out = tmp_path / "ch.csv"
    args = ["stability-chart", "--case", "vhb4905", "--frequency", "50:70", "--modes", "1"]
    args += ["--orders", "1", "--quiet", "--workers", "1", "--elements", "2", "--order", "2"]
    code, text, err = run(*args, "--ac", "0:1.5kV", "--out", str(out))
    assert code == 0, err
    assert " Hz" in text and " kV" in text
    t = pd.read_csv(out)
    assert len(t) > 5 and {"mode", "order", "omega [rad/s]", "frequency_hz [Hz]"} <= set(t)
    assert t["voltage_ac [V]"].max() <= 1500 + 1e-9 and (t["voltage_ac_max [V]"] == 1500).all()
    assert (tmp_path / "ch.tongue_tips.csv").exists()
    code, _, err = run(*args, "--ac", "0:1.5")  # with a case a unit is required
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "--ac 1.5: give a unit" in err
    code, _, err = run(*args, "--ac", "0:1.5V:3")
    assert code == 2 and "start:stop" in err


@pytest.mark.parametrize(
    "args,needle",
    [
        (["periodic"], "--omega"),
        (["periodic", "--omega", "-1", "--ac", "0.01"], "omega"),
        (["periodic", "--omega", "2:1"], "start:stop:count"),
        (["periodic", "--omega", "1", "--ac", "-0.1"], "ac"),
        (["periodic", "--omega", "1", "--periods", "0"], "periods"),
        (["periodic", "--omega", "1", "--plot", "x.txt"], "--plot"),
        (["periodic", "--case", "vhb4905", "--omega", "1"], "--frequency"),
        (["periodic", "--omega", "1", "--frequency", "30"], "not both"),
        (["periodic", "--frequency", "30"], "scales"),
        (["stability-chart", "--omega", "4:5", "--ac", "0:1kV"], "scales"),
        (["stability-chart", "--case", "vhb4905", "--frequency", "50:70"], "--ac 0:1.5kV"),
        (["stability-chart", "--ac", "0.01:0.05"], "must start at 0"),
        (["stability-chart", "--omega", "5:1"], "omega"),
        (["stability-chart", "--orders", "2"], "odd"),
        (["stability-chart", "--modes", "0"], "--modes"),
    ],
)
def test_bad_periodic_input_cli(args, needle):
    code, _, err = run(*args)
    assert code == 2 and len(err.strip().splitlines()) == 1 and needle in err, err
