"""Bad input to the acoustic output (issue 19): one-line errors naming the input, exit 2;
a point without a steady state is marked and the sweep goes on; the outputs carry units."""

import json

import numpy as np
import pytest

from demembrane.analyses.acoustic import on_axis_pressure
from demembrane.analyses.acoustic_response import acoustic_response
from demembrane.cases import load_case
from demembrane.errors import InputError, NumericalError
from demembrane.membrane import MembraneSpec
from demembrane.membrane.dissipation import Damping
from demembrane.membrane.setup import Loads, Setup

from ._cli import one_line_error, run

CASE = "vhb4905"


@pytest.mark.parametrize(
    "args, words",
    [
        (["--distance", "0 m"], ["--distance", "> 0"]),
        (["--distance", "-1m"], ["--distance", "> 0"]),
        (["--model", "dipole"], ["--model", "infinite_baffle", "monopole", "dipole"]),
    ],
)
def test_cli_refuses_a_bad_distance_or_model(args, words):
    rc, _, err = run("acoustic", CASE, "--frequency", "100Hz", *args)
    one_line_error(rc, err, 2, *words)


@pytest.mark.parametrize("freq", ["0Hz", "-5Hz", "0:1kHz:10", "20Hz:-1kHz:10", "nan Hz"])
def test_cli_refuses_non_positive_frequencies(freq):
    rc, _, err = run("acoustic", CASE, "--frequency", freq)
    one_line_error(rc, err, 2, "--frequency")


def test_cli_refuses_a_frequency_of_another_dimension():
    rc, _, err = run("acoustic", CASE, "--frequency", "3 m")
    one_line_error(rc, err, 2, "--frequency")


def _setup(ac=0.01):
    return Setup(MembraneSpec(3.0, mesh="dynamics"), Loads(0.1, 0.1, ac), Damping(0.05))


AIR = {"air_density": 1.25e-3, "sound_speed": 67.1}


@pytest.mark.parametrize(
    "kw, parameter",
    [
        ({"distance": 0.0}, "distance"),
        ({"distance": -2.0}, "distance"),
        ({"distance": float("nan")}, "distance"),
        ({"distance": 60.0, "model": "dipole"}, "model"),
        ({"distance": 60.0, "harmonics": 0}, "harmonics"),
    ],
)
def test_api_names_the_bad_input(kw, parameter):
    with pytest.raises(InputError) as e:
        acoustic_response(_setup(), [1.0], **(AIR | kw), workers=1)
    assert e.value.parameter == parameter
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("freqs", [[0.0], [1.0, -1.0], [np.inf], []])
def test_api_refuses_non_positive_frequencies(freqs):
    with pytest.raises(InputError) as e:
        acoustic_response(_setup(), freqs, 60.0, **AIR, workers=1)
    assert e.value.parameter == "frequencies"


def test_api_needs_the_air_with_a_normalised_setup():
    with pytest.raises(InputError) as e:
        acoustic_response(_setup(), [1.0], 60.0, workers=1)
    assert e.value.parameter == "air_density"


def test_radiation_model_refuses_a_bad_distance():
    with pytest.raises(InputError) as e:
        on_axis_pressure([0.5], [0.0], [[1.0]], [1.0], 0.0, 1.0, 1.0)
    assert e.value.parameter == "distance"


def test_a_point_without_a_steady_state_is_marked_and_the_sweep_goes_on():
    # Ω = 1e6 lies far above the mesh's spectrum: its period map refuses it (a marked
    # point), the points around it are computed
    res = acoustic_response(_setup(), [1.0, 1e6, 1.5], 60.0, **AIR, workers=1)
    assert list(res.converged) == [True, False, True]
    bad = res.points[1]
    assert bad.message and np.isnan(bad.thd) and bad.method == ""
    assert "1 of 3 points" in res.notes[-1]
    ds = res.to_xarray()
    assert list(ds["converged"].values) == [1, 0, 1]
    assert ds["pressure_amplitude"].attrs["units"] == "mu"


def test_no_steady_state_anywhere_is_a_failure_not_a_result():
    # every point refused (as `sweep`): an error naming the first reason, not exit 0 with
    # an empty curve
    with pytest.raises(NumericalError, match="no steady state at any of the 2 frequencies"):
        acoustic_response(_setup(), [1e6, 2e6], 60.0, **AIR, workers=1)


def test_cli_writes_the_dataset_with_units_and_json(tmp_path):
    out = tmp_path / "a.nc"
    rc, stdout, err = run(
        "acoustic", CASE, "--set", "damping.ratio=0.05", "--set", "loads.voltage=2kV",
        "--frequency", "50Hz:400Hz:3", "--workers", "1", "--out", str(out), "--json",
        "--quiet",
    )  # fmt: skip
    assert rc == 0, err
    rec = json.loads(stdout)
    assert len(rec["points"]) == 3 and all(p["converged"] for p in rec["points"])
    assert rec["points"][0]["frequency_hz"] == pytest.approx(50.0)
    import xarray as xr

    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds["pressure_amplitude"].attrs["units"] == "Pa"
        assert ds["volume_velocity_amplitude"].attrs["units"] == "m^3/s"
        assert ds["spl"].attrs["units"] == "dB"
        assert ds["frequency_hz"].attrs["units"] == "Hz"


def test_case_air_values_are_checked():
    with pytest.raises(InputError, match="acoustic.sound_speed"):
        load_case(CASE, ["acoustic.sound_speed=0 m/s"])
    with pytest.raises(InputError, match="operation.listening_distance"):
        load_case(CASE, ["operation.listening_distance=-1 m"])
    c = load_case(CASE, ["operation.listening_distance=50 cm"])
    assert (c.air_density, c.sound_speed, c.listening_distance) == (1.2, 343.0, 0.5)


def test_analyze_adds_the_acoustic_section_only_with_a_band_and_a_distance(tmp_path):
    from demembrane.case_analysis.acoustic import acoustic_step

    sets = ["damping.ratio=0.05", "loads.voltage=2kV", "loads.ac_voltage=0.5kV"]
    band = ["operation.band_low=100 Hz", "operation.band_high=300 Hz"]
    assert acoustic_step(load_case(CASE, sets + band), tmp_path) == ({}, [])
    case = load_case(CASE, sets + band + ["operation.listening_distance=2 m"])
    summary, blocks = acoustic_step(case, tmp_path)
    sm = summary["acoustic"]
    assert sm["converged"] == sm["points"] == 40 and sm["methods"] == ["shooting"]
    assert 100 <= sm["peak_frequency"] <= 300 and 0 < sm["max_thd"] < 1
    assert (tmp_path / "acoustic.png").stat().st_size > 10_000
    assert (tmp_path / "acoustic.nc").exists()
    assert any("Acoustic output" in getattr(b, "text", "") for b in blocks)


def test_the_result_has_its_summary_dataset_and_figure():
    import matplotlib

    matplotlib.use("Agg")
    res = acoustic_response(_setup(), [1.0, 1.5], 60.0, **AIR, workers=1)
    html = res._repr_html_()
    assert "AcousticResponse" in html and "converged" in html
    axes = res.plot()
    assert len(axes) == 3 and axes[0].get_xscale() == "log"
    assert res.spl() is None  # no scales: levels without SPL
    ds = res.to_xarray()
    assert ds.sizes == {"point": 2, "harmonic": 10}
    assert ds["volume_velocity_amplitude"].attrs["units"] == "A^2*sqrt(mu/rho)"
