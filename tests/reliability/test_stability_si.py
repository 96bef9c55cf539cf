"""Issue 16: critical, critical-curve, tune and snap-through in SI — loads with units, a
range of prestretches with a case (A stays the case's: the ring radius a = λ0·A changes),
and the outputs (--json, .csv, .nc) in the one layout, with units."""

import json

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from tests.reliability._cli import run

MESH = ["--elements", "4", "--order", "4"]  # small: these tests are about what is written


def json_of(*args):
    rc, out, err = run(*args, *MESH, "--json")
    assert rc == 0, err
    return json.loads(out)


def test_tune_over_prestretches_with_a_case_in_si():
    d = json_of("tune", "--case", "vhb4905", "--prestretch", "2:5:4")
    assert d["units_system"] == "SI" and d["case"] == "vhb4905"
    pts = d["points"]
    assert pts["prestretch"] == [2.0, 3.0, 4.0, 5.0]
    assert d["units"]["omega_1"] == "rad/s" and d["units"]["frequency_hz_1"] == "Hz"
    hz = np.array(pts["frequency_hz_1"])
    np.testing.assert_allclose(hz, np.array(pts["omega_1"]) / (2 * np.pi), rtol=1e-12)
    assert np.all((hz > 10) & (hz < 1000))  # tens of Hz for VHB 4905 (not normalised ~2.4)
    # A stays the case's: a = λ0·A, in m
    A = d["scales"]["radius"]
    np.testing.assert_allclose(pts["ring_radius"], np.array(pts["prestretch"]) * A, rtol=1e-12)
    assert d["units"]["ring_radius"] == "m" and any("ring radius" in n for n in d["notes"])
    assert pts["pressure"] == [80.0] * 4  # the case's pressure, in Pa


def test_tune_over_voltages_with_units():
    pts = json_of("tune", "--case", "vhb4905", "--voltage", "0kV:2kV:5")["points"]
    np.testing.assert_allclose(pts["voltage_dc"], [0, 500, 1000, 1500, 2000], atol=1e-9)
    assert all(w is not None for w in pts["omega_1"])


def test_critical_with_a_voltage_in_kv():
    d = json_of("critical", "--case", "vhb4905", "--voltage", "1kV")
    assert d["control"] == "pressure" and d["voltage_dc"] == pytest.approx(1000.0, rel=1e-12)
    assert d["units"]["pressure"] == "Pa" and 100 < d["pressure"] < 1000
    assert d["fold_pressure"] == pytest.approx(d["pressure"]) and d["tension_lost"] is False
    assert "voltage" not in d and "fold" not in d  # the old keys


def test_critical_error_of_a_case_is_in_its_units():
    rc, _, err = run("critical", "--case", "vhb4905", "--voltage", "100kV", *MESH)
    assert rc == 2 and len(err.strip().splitlines()) == 1, err
    head = err.split("[normalised")[0]
    assert "100000 V" in head and "critical voltage" in head and " V" in head, err


def test_critical_curve_with_a_case_over_prestretches():
    d = json_of("critical-curve", "--prestretch", "2,3", "--case", "vhb4905", "--points", "3")
    c = d["curve"]
    assert c["prestretch"] == [2.0] * 3 + [3.0] * 3
    assert d["units"]["pressure"] == "Pa" and d["units"]["voltage_dc"] == "V"
    assert c["voltage_dc"][0] == 0.0 and c["pressure"][0] > 100  # Pa


@pytest.mark.parametrize("ext", [".csv", ".nc"])
def test_critical_curve_out_has_units_and_the_json_numbers(tmp_path, ext):
    args = ["critical-curve", "--prestretch", "2,3", "--points", "5"]
    ref = json_of(*args)["curve"]
    out = tmp_path / f"cc{ext}"
    rc, _, err = run(*args, *MESH, "--out", str(out))
    assert rc == 0, err
    assert out.stat().st_size > 0
    if ext == ".csv":
        df = pd.read_csv(out)
        assert len(df) == 10
        assert (
            "pressure [normalised: mu*H/A]" in df
            and "voltage_dc [normalised: H*sqrt(mu/epsilon)]" in df
        )
        heads = {
            "pressure": "pressure [normalised: mu*H/A]",
            "voltage_dc": "voltage_dc [normalised: H*sqrt(mu/epsilon)]",
        }
        heads |= {"fold_pressure": "fold_pressure [normalised: mu*H/A]", "prestretch": "prestretch"}
        got = {k: df[h].to_numpy(float) for k, h in heads.items()}
        assert df["kind"].tolist() == ref["kind"]
    else:
        with xr.open_dataset(out, engine="h5netcdf") as ds:
            assert ds.sizes["point"] == 10
            assert ds["pressure"].attrs["units"] == "1"
            assert ds["pressure"].attrs["normalised_by"] == "mu*H/A"
            got = {
                k: ds[k].values for k in ("pressure", "voltage_dc", "fold_pressure", "prestretch")
            }
            assert ds["kind"].values.tolist() == ref["kind"]
    for k, v in got.items():
        np.testing.assert_allclose(v, ref[k], rtol=1e-12)


def test_critical_curve_out_in_si_has_si_units(tmp_path):
    out = tmp_path / "cc.nc"
    args = ["critical-curve", "--case", "vhb4905", "--points", "3", *MESH]
    rc, _, err = run(*args, "--out", str(out))
    assert rc == 0, err
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds["pressure"].attrs["units"] == "Pa" and ds["voltage_dc"].attrs["units"] == "V"
        assert "pressure_normalised" in ds and ds.attrs["units_system"] == "SI"


def test_snap_through_in_si_with_scale_flags():
    scales = ["--modulus", "25kPa", "--thickness", "0.5mm", "--radius", "10mm"]
    scales += ["--density", "960kg/m^3", "--permittivity", "4e-11F/m"]
    d = json_of("snap-through", *scales)
    lps = d["limit_points"]
    assert lps["kind"] == ["maximum", "minimum"] and d["units"]["pressure"] == "Pa"
    assert lps["pressure"][0] > lps["pressure"][1] > 1000  # μH/A = 1250 Pa: P ≈ 1.75
    assert lps["volume_after"][0] > lps["volume"][0] > lps["volume_after"][1]
    assert d["units"]["volume_after"] == "m^3"
