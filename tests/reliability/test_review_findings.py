"""Regression tests for the defects a hostile review of issue 13's work found.

Each is a family (several values, not the one example): an input that used to give a
traceback, an internal error, a hang or a NaN with exit 0 is now refused in one line.
"""

from __future__ import annotations

import time

import pytest

import demembrane as dm
from demembrane.analyses.periodic import periodic_orbit
from demembrane.analyses.response import dynamic_membrane
from demembrane.analyses.tuning import tune
from demembrane.cases import load_case
from demembrane.errors import InputError
from demembrane.membrane import MembraneSpec, MeshSpec


# -- Arruda–Boyce: a huge locking stretch overflowed N**i (OverflowError, "internal error")
@pytest.mark.parametrize("stretch_limit", [1.0e6 * (1 + 1e-9), 1e10, 1e50, 1e155, 1e300])
def test_arruda_boyce_huge_stretch_limit_is_refused(stretch_limit):
    with pytest.raises(InputError, match=r"stretch_limit must be a finite number in \(1, 1e\+06\]"):
        dm.arruda_boyce(stretch_limit)


@pytest.mark.parametrize("stretch_limit", [1.5, 5.99, 1e3, 1e6])
def test_arruda_boyce_accepted_stretch_limits_still_build(stretch_limit):
    assert dm.arruda_boyce(stretch_limit).params["stretch_limit"] == stretch_limit


# -- case quantities: pint computed integer powers exactly ("10**10**10 Pa" hung)
@pytest.mark.parametrize(
    "value", ["10**10**10 Pa", "9**9**9 Pa", "2**99999999 Pa", "(10**400) Pa", "10^10^10 Pa"]
)
def test_case_quantity_with_a_huge_power_is_refused_at_once(value):
    t0 = time.perf_counter()
    with pytest.raises(InputError, match="loads.pressure"):
        load_case("vhb4905", [f"pressure={value}"])
    assert time.perf_counter() - t0 < 5.0  # seconds: refused without evaluating the power


@pytest.mark.parametrize(
    ("value", "pascal"),
    [
        ("8e1 Pa", 80.0),
        ("0.08 kPa", 80.0),
        ("1e-3 kPa", 1.0),
        ("2.5E+1 Pa", 25.0),
        ("1e-300 Pa", 1e-300),
    ],
)
def test_case_quantities_with_small_powers_still_read(value, pascal):
    case = load_case("vhb4905", [f"pressure={value}"])
    assert case.pressure == pytest.approx(pascal, rel=1e-12)  # unit conversion rounding only


def test_case_quantities_are_one_number_and_a_unit():
    # an expression ("80 Pa*2**3") is no longer evaluated: one number and a unit only,
    # since pint multiplies what stands side by side ("1 5 mm" read as 5 mm)
    with pytest.raises(InputError, match="cannot read '80 Pa\\*2\\*\\*3' as one quantity"):
        load_case("vhb4905", ["pressure=80 Pa*2**3"])


@pytest.mark.parametrize(
    "override",
    [
        "shear_modulus=1e300 Pa",
        "shear_modulus=1e-300 Pa",
        "thickness=1e300 m",
        "density=1e300 kg/m^3",
    ],
)
def test_case_whose_scales_overflow_is_refused(override):
    # √(μ/ε), μH/A or A√(ρ/μ) overflow or underflow: the run printed "voltage nan V"
    try:
        case = load_case("vhb4905", [override])
    except InputError as exc:
        assert "reference" in str(exc) and "\n" not in str(exc)
        return
    s = case.scales
    for v in (s.pressure, s.voltage, s.field, s.time, s.volume):  # accepted: all finite, > 0
        assert 0 < v < float("inf")


# -- formula materials singular at the unloaded state raised a bare ZeroDivisionError
@pytest.mark.parametrize(
    "expression", ["1/(I1-3)", "(I1-3)**-1", "(I1-3)**-2", "log(I1-3)", "0.5*(I1-3)+(I2-3)**-3"]
)
def test_formula_singular_at_the_reference_state_is_an_input_error(expression):
    with pytest.raises(InputError, match="not finite and real at the unloaded state"):
        dm.Material.from_expression(expression)


@pytest.mark.parametrize("expression", ["0.5*(I1-3)", "0.5*(I1-3)+0.01*(I1-3)**2"])
def test_formula_with_negative_integer_powers_still_evaluates(expression):
    # I1 itself holds l1**-2 l2**-2: the float exponents must give the same numbers
    mat = dm.Material.from_expression(expression)
    ref = dm.neo_hookean()
    m = dm.Membrane(2.0, mat, elements=3, order=3)
    eq = dm.solve_equilibrium(m, 0.2)
    if expression == "0.5*(I1-3)":
        eq0 = dm.solve_equilibrium(dm.Membrane(2.0, ref, elements=3, order=3), 0.2)
        assert eq.volume == pytest.approx(eq0.volume, rel=1e-10)  # same law, rounding only
    assert eq.stable


# -- tune: a count beyond the mesh's modes became a per-point "no equilibrium" error
@pytest.mark.parametrize("count", [7, 8, 1000])
def test_tune_count_beyond_the_mesh_is_an_input_error(count):
    with pytest.raises(InputError, match="count must be an integer from 1 to 6"):
        tune(MembraneSpec(3.0, mesh=MeshSpec(2, 2)), [0.0, 0.1], [0.0], count=count)


@pytest.mark.parametrize("count", [0, -1, True, 1.5])
def test_tune_count_must_be_a_positive_integer(count):
    with pytest.raises(InputError, match="count must be an integer"):
        tune(MembraneSpec(3.0, mesh=MeshSpec(2, 2)), [0.0], [0.0], count=count)


# -- periodic: guess="integrate" with a huge settle_periods ran for ever
@pytest.mark.parametrize("settle_periods", [10**7, 10**9, 10**12])
def test_settling_run_is_sized_before_it_runs(settle_periods):
    m = dynamic_membrane(3.0, elements=2, order=2)
    t0 = time.perf_counter()
    with pytest.raises(InputError, match="settle_periods"):
        periodic_orbit(m, 0.1, 0.0, 0.01, 2.0, guess="integrate", settle_periods=settle_periods)
    assert time.perf_counter() - t0 < 30.0  # seconds: the static solve only, no integration
