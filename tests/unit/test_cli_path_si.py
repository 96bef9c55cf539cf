"""Issue 16 on `path`: quantities with units in, SI out with a case (the tables `points`
and `limit_points`), in --json, .csv (units in every header) and .nc (pint reads it)."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from click.testing import CliRunner

from demembrane.cli import main
from demembrane.output.fields import is_word
from demembrane.output.schema import PATH as SCHEMA

MESH = ["--elements", "4", "--order", "4"]
CASE = ["path", "--case", "vhb4905", "--steps", "4", "--count", "2", *MESH]


def invoke(*args):
    r = CliRunner().invoke(main, [str(a) for a in args])
    return r.exit_code, r.stdout, r.stderr


def run_json(*args):
    rc, out, err = invoke(*args, "--json")
    assert rc == 0, err
    d = json.loads(out)
    import jsonschema

    jsonschema.validate(d, json.loads(SCHEMA.read_text()))
    return d


@pytest.fixture(scope="module")
def case_json():
    return run_json(*CASE)


def test_case_path_is_si_in_json(case_json):
    d = case_json
    assert d["units_system"] == "SI" and d["case"] == "vhb4905"
    u = d["units"]
    assert u["pressure"] == "Pa" and u["volume"] == "m^3" and u["apex_height"] == "m"
    assert u["omega_1"] == "rad/s" and u["frequency_hz_2"] == "Hz" and u["voltage_dc"] == "V"
    pts = d["points"]
    np.testing.assert_allclose(
        pts["frequency_hz_1"], np.array(pts["omega_1"]) / (2 * math.pi), rtol=1e-14
    )
    assert 50 < pts["frequency_hz_1"][0] < 70  # Hz, not the normalised 2.4
    assert d["parameter"] == "pressure" and "voltage_dc" in d and "pressure" not in d
    assert set(d["limit_points"]) >= {"kind", "pressure", "voltage_dc", "volume", "apex_height"}
    assert pts["branch"][0] == "rising" and len(pts["point_flags"]) == len(pts["pressure"])


def test_case_path_csv_has_si_headers_and_the_json_numbers(tmp_path, case_json):
    out = tmp_path / "p.csv"
    rc, _, err = invoke(*CASE, "--out", out)
    assert rc == 0, err
    d = pd.read_csv(out, keep_default_na=False)
    for head in ("pressure [Pa]", "volume [m^3]", "omega_1 [rad/s]", "frequency_hz_1 [Hz]"):
        assert head in d.columns, d.columns
    pts = case_json["points"]
    for col in d.columns:
        name = col.split(" [")[0]
        if name in pts and not is_word(name):
            assert col == f"{name} [{case_json['units'][name]}]" or name == "apex_stretch"
            np.testing.assert_allclose(d[col].to_numpy(float), pts[name], rtol=1e-12)
    numeric = [c for c in d.columns if not is_word(c.split(" [")[0])]
    unitless = {"apex_stretch", "prestretch", "electrode_mass", "count"}
    assert all("[" in c or c in unitless for c in numeric), numeric
    limits = pd.read_csv(tmp_path / "p.limit_points.csv", keep_default_na=False)
    assert "pressure [Pa]" in limits.columns and "volume [m^3]" in limits.columns


def test_case_path_nc_is_read_by_pint(tmp_path, case_json):
    import pint_xarray  # noqa: F401  (the .pint accessor)

    out = tmp_path / "p.nc"
    rc, _, err = invoke(*CASE, "--out", out)
    assert rc == 0, err
    pts = case_json["points"]
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        q = ds.pint.quantify()
        assert ds["points_pressure"].attrs["units"] == "Pa"
        kpa = q["points_pressure"].pint.to("kPa").pint.magnitude
        np.testing.assert_allclose(kpa * 1e3, pts["pressure"], rtol=1e-12)
        ml = q["points_volume"].pint.to("ml").pint.magnitude
        np.testing.assert_allclose(ml * 1e-6, pts["volume"], rtol=1e-12)
        hz = q["omega_2"].pint.to("Hz").pint.magnitude / (2 * math.pi)  # rad/s → Hz
        np.testing.assert_allclose(hz, pts["frequency_hz_2"], rtol=1e-12)
        assert ds.attrs["units_system"] == "SI" and ds.attrs["scale_radius"] > 0


def test_voltage_path_with_a_case():
    d = run_json("path", "--parameter", "voltage", "--case", "vhb4905", "--steps", "3", *MESH)
    pts = d["points"]
    assert d["parameter"] == "voltage" and d["units"]["voltage_dc"] == "V"
    assert pts["voltage_dc"][0] == 0 and pts["voltage_dc"][-1] > 100  # volts
    assert d["pressure"] == pytest.approx(80.0)  # the case's fixed pressure, in Pa


@pytest.mark.parametrize("volumes", ["0 ml:10 ml:5", "0:10ml:5"])
def test_volume_path_with_a_case_from_the_flat_state(volumes):
    d = run_json("path", "--case", "vhb4905", "--volume", volumes, "--parameter", "volume", *MESH)
    pts = d["points"]
    np.testing.assert_allclose(pts["volume"], np.linspace(0, 10e-6, 5), rtol=1e-9, atol=1e-15)
    assert pts["pressure"][0] == 0 and all(np.diff(pts["pressure"]) > 0)  # Pa, rising
    assert pts["apex_height"][0] == 0 and pts["frequency_hz_1"][0] > 0


def test_text_table_is_si_with_a_case():
    rc, out, err = invoke(*CASE)
    assert rc == 0, err
    head = out.splitlines()[0]
    assert "pressure [Pa]" in head and "volume [m^3]" in head and "f1 [Hz]" in head


@pytest.mark.parametrize(
    ("volumes", "says"),
    [
        ("-1 ml:10 ml:5", "--volume must be ≥ 0, got '-1 ml'"),  # refused as written
        ("2 ml,1 ml", "must be ≥ 0 and increasing"),
        ("0:10:5", "give a unit"),
        ("1 Pa:2 Pa:3", "volume"),
        ("0 ml", "at least one volume above 0"),
    ],
)
def test_volume_errors_in_an_si_run_are_one_line_in_the_users_units(volumes, says):
    rc, _, err = invoke("path", "--case", "vhb4905", "--parameter", "volume", "--volume", volumes)
    assert rc == 2 and len(err.strip().splitlines()) == 1, err
    assert "--volume" in err and says in err, err


@pytest.mark.parametrize(
    "args", [["--case", "vhb4905", "--pressure", "-5 Pa"], ["--pressure=-0.1"]]
)
def test_a_negative_fixed_load_is_refused_as_it_was_given(args):
    rc, _, err = invoke("path", "--parameter", "voltage", *args, "--steps", "2")
    assert rc == 2 and len(err.strip().splitlines()) == 1, err
    assert f"--pressure must be ≥ 0, got {args[-1].removeprefix('--pressure=')!r}" in err, err
