"""Issue 16: SI in and out.  The scale flags (--modulus … --permittivity) make the same
run as the case they spell out, to 1e-12; the .nc converts back with pint-xarray to the
--json Hz values; cf-xarray reads its units; quantities that would be misread are
refused with one line naming the key and the expected dimension."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ..reliability._cli import one_line_error, run
from .test_output_formats import MESH, numbers, outcome

#: vhb4905 (src/demembrane/presets/vhb4905.toml) spelled out in scale flags
FLAGS = [
    *["--pressure", "80 Pa", "--modulus", "25.1kPa", "--thickness", "0.5mm"],
    *["--density", "960kg/m3", "--permittivity", "4.55", "--electrode-mass", "4"],
]
MODES = ["modes", *MESH, "--count", "2"]  # the arguments of test_output_formats' modes


def _json(*args) -> dict:
    code, stdout, stderr = run(*args, "--json")
    assert code == 0, stderr
    return json.loads(stdout)


def _case_run():
    code, stdout, stderr, nc = outcome("modes", "si", ".nc")
    assert code == 0, stderr
    return json.loads(stdout), nc


@pytest.mark.parametrize(
    "radius",
    [["--ring-radius", "1.75 in"], ["--radius", f"{0.04445 / 3!r} m"]],
    ids=["ring radius", "undeformed radius"],
)
def test_scale_flags_equal_the_case(radius):
    want, _ = _case_run()
    got = _json(*MODES, *FLAGS, *radius)
    assert got["units_system"] == "SI"
    for key in ("radius", "thickness", "shear_modulus", "permittivity", "density"):
        assert got["scales"][key] == pytest.approx(want["scales"][key], rel=1e-12), key
    a, b = numbers(got), numbers(want)
    assert [(t, n) for t, n, _ in a] == [(t, n) for t, n, _ in b]
    for (table, name, x), (_, _, y) in zip(a, b):
        # 1e-12 of each column's size: an energy share of 1e-8 is round-off of a
        # share of 1, and the radius from "1.75 in" / 3 may differ in its last bit
        atol = 1e-12 * np.nanmax(np.abs(y), initial=0.0)
        where = f"{table or 'value'} {name}"
        np.testing.assert_allclose(x, y, rtol=1e-12, atol=atol, err_msg=where)


def _nc_var(ds, name, table="modes"):
    return ds[f"{table}_{name}" if f"{table}_{name}" in ds.variables else name]


def test_the_nc_converts_back_to_the_json_hz_with_pint(tmp_path):
    xr = pytest.importorskip("xarray")
    pytest.importorskip("pint_xarray")
    import pint

    nc = tmp_path / "m.nc"
    code, stdout, stderr = run(
        *MODES, *FLAGS, "--ring-radius", "1.75 in", "--json", "--out", str(nc)
    )
    assert code == 0, stderr
    want = json.loads(stdout)
    with xr.open_dataset(nc, engine="h5netcdf") as ds:
        ds.load()
    q = ds.pint.quantify()
    ureg = pint.get_application_registry()
    units = dict(item.split(": ") for item in ds.attrs["scale_units"].split(", "))

    def scale(key):
        return ureg.Quantity(ds.attrs[f"scale_{key}"], units[key])

    mu, rho, a = scale("shear_modulus"), scale("density"), scale("radius")
    omega = _nc_var(q, "omega_normalised")  # units "1": ω in √(μ/ρ)/A
    assert str(omega.pint.units) == "dimensionless"
    # ω_SI = ω·√(μ/ρ)/A, in 1/s, then f = ω/2π.  Never convert `omega` (rad/s) to Hz
    # with pint directly: pint treats the radian as dimensionless, so rad/s → Hz is a
    # factor 1, not 1/2π.
    hz = (omega * (mu / rho) ** 0.5 / a).pint.to("1/s").pint.magnitude / (2 * np.pi)
    np.testing.assert_allclose(hz, want["modes"]["frequency_hz"], rtol=1e-12)
    volume = q["volume"].pint.to("ml").pint.magnitude
    np.testing.assert_allclose(float(volume), want["volume"] * 1e6, rtol=1e-12)


@pytest.mark.parametrize("system", ["si", "normalised"])
def test_cf_xarray_reads_every_unit(system):
    xr = pytest.importorskip("xarray")
    pytest.importorskip("cf_xarray")
    from cf_xarray.units import units as cf_units

    code, _, stderr, nc = outcome("modes", system, ".nc")
    assert code == 0, stderr
    with xr.open_dataset(nc, engine="h5netcdf") as ds:
        ds.load()
    assert ds.cf.keys() is not None  # the accessor works on the file
    numeric = [n for n, v in ds.variables.items() if v.dtype.kind in "fiu"]
    assert numeric
    for name in numeric:
        attrs = ds[name].attrs
        assert attrs.get("long_name"), name
        assert "units" in attrs, name
        cf_units.Unit(attrs["units"])  # parses as a CF unit (pint with CF names)
        if system == "normalised" and name not in ds.coords:
            assert attrs["units"] == "1", name


# -- misreadings refused: exit 2 and one line ---------------------------------------------


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["modes", "--case", "vhb4905", "--set", "thickness=1,5 mm"], ["thickness", "length"]),
        (["modes", "--case", "vhb4905", "--pressure", "80 m"], ["--pressure", "pressure"]),
        (["respond", "--case", "vhb4905", "--omega", "5 kV"], ["--omega", "frequency"]),
    ],
    ids=["comma in a length", "length as a pressure", "voltage as a frequency"],
)
def test_a_misreading_names_the_key_and_the_dimension(args, words):
    one_line_error(*run(*args)[::2], 2, *words)


def test_a_unit_without_scales_names_what_gives_them():
    code, _, err = run("modes", "--pressure", "80 Pa")
    one_line_error(code, err, 2, "--pressure", "--case", "--modulus", "--thickness")


def test_a_bare_number_with_a_case_asks_for_a_unit():
    code, _, err = run("modes", "--case", "vhb4905", "--pressure", "80")
    one_line_error(code, err, 2, "--pressure", "unit")


def test_missing_scale_flags_are_listed():
    code, _, err = run("modes", "--modulus", "25kPa", "--thickness", "1mm", "--pressure", "80 Pa")
    one_line_error(code, err, 2, "missing", "--radius", "--density", "--permittivity")
    assert "missing --modulus" not in err and "missing --thickness" not in err
