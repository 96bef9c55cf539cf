"""The presentation layer: results in SI driven by the units they declare (present.py)."""

import ast
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from demembrane import present
from demembrane.cases import load_case
from demembrane.scaling import DISPLAY_UNITS, NORMALISED_UNITS, SI_UNITS, Scales, si_unit

SRC = Path(__file__).resolve().parents[2] / "src" / "demembrane"


def _declared_units(path: Path) -> set[str]:
    """Every string given as a "units" value in a dict literal or a `units = {...}` table."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Dict):
            for k, v in zip(node.keys, node.values):
                if isinstance(k, ast.Constant) and k.value == "units":
                    if isinstance(v, ast.Constant) and isinstance(v.value, str):
                        found.add(v.value)
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Dict):
            if any(isinstance(t, ast.Name) and t.id == "units" for t in node.targets):
                found |= {
                    v.value
                    for v in node.value.values
                    if isinstance(v, ast.Constant) and isinstance(v.value, str)
                }
    return found


def test_every_unit_an_analysis_declares_is_in_the_table():
    declared = set().union(*(_declared_units(p) for p in (SRC / "analyses").glob("*.py")))
    assert declared, "the scan found no declared units"
    assert declared - NORMALISED_UNITS.keys() - SI_UNITS == set()


def test_every_real_result_converts_to_si_and_back(analysis_results):
    s = load_case("vhb4910").scales
    for name, res in analysis_results.items():
        ds = res.to_xarray()
        back = present.to_normalised(present.to_si(ds, s), s)
        si = present.to_si(ds, s)
        for k, unit in present.units_of(ds).items():
            assert si[k].attrs["units"] == si_unit(unit), (name, k)
            # the round trip multiplies and divides by one factor: within a few ulps
            np.testing.assert_allclose(back[k].values, ds[k].values, rtol=4e-16, err_msg=name)
            assert back[k].attrs == ds[k].attrs, (name, k)


def test_vhb4910_scales_against_hand_values():
    s = load_case("vhb4910").scales
    A = 1.75 * 0.0254 / 3  # ring radius 1.75 in over λ0 = 3, m
    eps = 4.55 * 8.8541878128e-12  # εr ε0, F/m
    # hand formulas evaluated in another order than Scales does: equal to rounding
    assert present.si(1.0, "mu*H/A", s) == pytest.approx(25.1e3 * 1e-3 / A, rel=1e-14)
    assert present.si(0.1, "H*sqrt(mu/epsilon)", s, "kV") == pytest.approx(
        0.1 * 1e-3 * math.sqrt(25.1e3 / eps) / 1e3, rel=1e-14
    )
    assert present.si(2.0, "A", s, "mm") == pytest.approx(2 * A * 1e3, rel=1e-14)
    assert present.si(1.0, "A^3", s, "ml") == pytest.approx(A**3 * 1e6, rel=1e-14)
    assert present.si(1.0, "A*sqrt(rho/mu)", s) == pytest.approx(
        A * math.sqrt(960 / 25.1e3), rel=1e-14
    )
    w = A * math.sqrt(960 / 25.1e3)
    assert present.si(3.0, "sqrt(mu/rho)/A", s, "Hz") == pytest.approx(
        3 / w / (2 * math.pi), rel=1e-14
    )
    assert present.si(0.5, "sqrt(mu/epsilon)", s) == pytest.approx(
        0.5 * math.sqrt(25.1e3 / eps), rel=1e-14
    )
    assert present.si(0.5, "mu", s) == 0.5 * 25.1e3
    assert present.si(0.5, "1", s) == 0.5
    # the paper's §7: 80 Pa is P = 0.0472…
    assert present.normalised(80.0, "mu*H/A", s) == pytest.approx(80 * A / 25.1, rel=1e-14)


def test_si_is_the_same_arithmetic_as_the_named_conversions():
    # bitwise: the CLI's outputs must not change in the last digit
    s = load_case("vhb4910").scales
    w = np.linspace(0.1, 9.0, 17)
    assert np.array_equal(present.si(w, "sqrt(mu/rho)/A", s, "Hz"), s.to_hz(w))
    assert np.array_equal(present.normalised(w, "sqrt(mu/rho)/A", s, "Hz"), s.to_omega_from_hz(w))
    assert np.array_equal(present.si(w, "mu*H/A", s), s.from_pressure(w))
    assert np.array_equal(present.si(w, "H*sqrt(mu/epsilon)", s, "kV"), s.from_voltage(w) / 1e3)
    assert np.array_equal(
        present.normalised(w, "H*sqrt(mu/epsilon)", s, "kV"), s.to_voltage(w * 1e3)
    )
    assert np.array_equal(present.si(w, "A", s, "mm"), w * s.length * 1e3)
    assert np.array_equal(present.si(w, "A*sqrt(rho/mu)", s), s.from_time(w))


def test_to_si_converts_coordinates_and_leaves_the_rest():
    s = Scales(0.01, 1e-3, 1e5, 4e-11, 1000.0)
    ds = xr.Dataset(
        {"z": ("R", [0.0, 0.5], {"units": "A"}), "kind": ("R", ["a", "b"])},
        coords={"R": ("R", [0.0, 1.0], {"units": "A"})},
        attrs={"pressure": 0.1},
    )
    out = present.to_si(ds, s)
    assert out["R"].values.tolist() == [0.0, 0.01] and out["R"].attrs["units"] == "m"
    assert out["z"].attrs == {"units": "m", "normalised_units": "A"}
    assert out["kind"].values.tolist() == ["a", "b"] and out.attrs == {"pressure": 0.1}
    assert ds["z"].values.tolist() == [0.0, 0.5]  # the input is not changed
    assert present.present(ds) is ds
    assert present.si_units(ds) == {"z": "m", "R": "m"}


def test_unknown_and_mismatched_units_are_refused():
    s = Scales(0.01, 1e-3, 1e5, 4e-11, 1000.0)
    with pytest.raises(KeyError, match="unknown unit"):
        present.si(1.0, "furlong", s)
    with pytest.raises(KeyError, match="cannot show"):
        present.si(1.0, "A", s, "kV")
    ds = xr.Dataset({"x": ("i", [1.0], {"units": "parsec"})})
    with pytest.raises(KeyError):
        present.to_si(ds, s)
    assert set(DISPLAY_UNITS) == {"mm", "ml", "kV", "Hz", "kPa", "MV/m"}


def test_solver_messages_get_their_loads_in_si():
    from demembrane import load_case
    from demembrane.scaling import loads_in_si

    s = load_case("vhb4905").scales
    text = "the path failed near voltage=0.298538; the critical pressure at voltage=0 is 0.666592"
    out = loads_in_si(text, s)
    # the scales' own conversions, to the 6 digits printed
    assert f"voltage {float(s.from_voltage(0.298538)):.6g} V" in out
    assert f"is {float(s.from_pressure(0.666592)):.6g} Pa" in out
    assert "0.298538" not in out and "0.666592" not in out
    assert loads_in_si(text, None) == text  # normalised run: unchanged
