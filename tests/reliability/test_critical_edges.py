"""Critical states and eigenvalues at the edges (issue 13, classes 7, 11 and 12).

An unstretched ring (λ0 = 1) has a critical pressure; a stiffening material
without a limit point says so; ω on an unstable branch is the lowest
generalised eigenvalue whatever the number of modes asked; the eigen-solver
raises package errors only; the analyses validate their arguments.
"""

import numpy as np
import pytest
import scipy.linalg as sl

import demembrane as dm
from demembrane.analyses.critical import critical_pressure, critical_voltage
from demembrane.analyses.fold_search import NoLimitPointError
from demembrane.analyses.path import trace_path
from demembrane.solvers import banded
from demembrane.solvers.eigen import lowest_eigenpairs, signed_sqrt


@pytest.mark.parametrize(
    ("voltage", "expected"),
    # the two independent computations, to 8 digits
    [(0.0, 1.8791734), (0.05, 1.8625163)],
)
def test_critical_pressure_of_an_unstretched_ring(voltage, expected):
    c = critical_pressure(dm.Membrane(1.0), voltage)
    assert c.pressure == pytest.approx(expected, abs=1e-6)  # the reference's 8 digits
    assert c.voltage == voltage


@pytest.mark.parametrize("prestretch", [1.0001, 1.01])
@pytest.mark.parametrize("voltage", [0.0, 0.05])
def test_critical_pressure_just_above_an_unstretched_ring(prestretch, voltage):
    c = critical_pressure(dm.Membrane(prestretch), voltage)
    at_one = critical_pressure(dm.Membrane(1.0), voltage).pressure
    # continuous in λ0: within 2% of the λ0 = 1 value (dP/dλ0 ≈ −1.3 near λ0 = 1), and lower
    assert at_one * 0.98 < c.pressure < at_one


def test_critical_voltage_of_an_unstretched_ring_is_zero():
    assert critical_voltage(dm.Membrane(1.0), 0.0).voltage == 0.0


@pytest.mark.parametrize("stretch_limit", [4.0, 5.99])
def test_a_material_without_a_limit_point_says_so(stretch_limit):
    m = dm.Membrane(3.0, dm.arruda_boyce(stretch_limit), elements=6, order=6)
    with pytest.raises(NoLimitPointError, match="no limit point") as exc:
        critical_pressure(m)
    text = str(exc.value)
    assert "stiffens and holds every pressure up to" in text and "finer mesh" not in text
    assert exc.value.reached > 0


@pytest.mark.parametrize("limit", [4.0, 6.0])
def test_path_says_it_stopped_at_the_stretch_limit(limit):
    p = trace_path(
        dm.Membrane(3.0, elements=6, order=6),
        stretch_limit=limit,
        apex_limit=50.0,
        max_steps=500,
    )
    assert "stretch_limit" in p.note and f"{limit:g}" in p.note
    assert p.apex_stretch[-1] > limit


@pytest.fixture(scope="module")
def unstable_paths():
    """Paths at λ0 = 3, φ = 0.1 past the peak, with 1, 3 and 7 frequencies per point."""
    m = dm.Membrane(3.0, elements=6, order=6)
    return m, {
        c: trace_path(m, 0.0, 0.1, count=c, max_steps=60, apex_limit=50.0) for c in (1, 3, 7)
    }


def test_omega1_on_unstable_branches_is_independent_of_count(unstable_paths):
    m, paths = unstable_paths
    w1 = paths[1].omega[:, 0]
    assert not paths[1].stable.all()  # the path goes past the peak
    for c in (3, 7):
        # the same eigenproblem solved to ARPACK's tol = 1e-13
        np.testing.assert_allclose(paths[c].omega[:, 0], w1, rtol=1e-8, atol=1e-8)


@pytest.mark.parametrize("point", [-1, -10, -25])
def test_omega_on_unstable_branches_is_the_dense_eigenvalue(unstable_paths, point):
    m, paths = unstable_paths
    p = paths[7]
    x, P = p.states[point], p.pressure[point]
    _, K = m.residual_and_tangent(x, P, 0.1)
    u = m.bandwidth
    w2 = sl.eigh(banded.to_dense(K, u), banded.to_dense(m.mass(), u), eigvals_only=True)[:7]
    # relative to the largest |ω²| of the seven: both solvers are exact to round-off
    np.testing.assert_allclose(
        p.omega[point] ** 2 * np.sign(p.omega[point]), w2, rtol=1e-8, atol=1e-8 * np.abs(w2).max()
    )


def test_signed_frequency_has_no_negative_zero():
    w = signed_sqrt(np.array([-0.0, 0.0, -4.0, 9.0]))
    assert [str(v) for v in w] == ["0.0", "0.0", "-2.0", "3.0"]


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_eigen_solver_raises_a_package_error_on_non_finite_matrices(bad, capfd):
    m = dm.Membrane(3.0)  # 119 unknowns: the shift-invert path
    _, K = m.residual_and_tangent(m.flat_state(), 0.0, 0.0)
    K = K.copy()
    K[m.bandwidth, 5] = bad
    with pytest.raises(dm.NumericalError, match="non-finite"):
        lowest_eigenpairs(K, m.mass(), m.bandwidth, 3)
    assert "DLASCL" not in capfd.readouterr().err  # no LAPACK noise on stderr


@pytest.mark.parametrize("count", [0, -1, 1.5, True, 10**9, "3"])
def test_natural_modes_validates_count(count):
    eq = dm.solve_equilibrium(dm.Membrane(3.0, elements=2, order=2), 0.1)
    with pytest.raises(dm.InputError, match="count"):
        dm.natural_modes(eq, count=count)


@pytest.mark.parametrize("eq", [None, 0.1, "equilibrium"])
def test_natural_modes_validates_the_equilibrium(eq):
    with pytest.raises(dm.InputError, match="Equilibrium"):
        dm.natural_modes(eq)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"membrane": None}, "membrane"),
        ({"voltage": -0.1}, "voltage"),
        ({"voltage": float("nan")}, "voltage"),
    ],
)
def test_critical_pressure_validates_its_arguments(kwargs, name):
    args = {"membrane": dm.Membrane(3.0, elements=2, order=2), "voltage": 0.0} | kwargs
    with pytest.raises(dm.InputError, match=name):
        critical_pressure(args["membrane"], args["voltage"])


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"parameter": "volume"}, "parameter"),
        ({"voltage": -1.0}, "voltage"),
        ({"pressure": (0.1, 0.1)}, "pressure"),
        ({"pressure": float("nan")}, "pressure"),
        ({"stop": -1.0}, "stop"),
        ({"ds": 0.0}, "ds"),
        ({"ds_max": -1.0}, "ds_max"),
        ({"count": 0}, "count"),
        ({"count": 2.5}, "count"),
        ({"max_steps": 0}, "max_steps"),
        ({"apex_limit": 0.0}, "apex_limit"),
        ({"stretch_limit": 1.0}, "stretch_limit"),
        ({"parameter": "prestretch", "voltage": -0.1}, "voltage"),
    ],
)
def test_trace_path_validates_its_arguments(kwargs, name):
    m = dm.Membrane(3.0, elements=2, order=2)
    with pytest.raises(dm.InputError, match=name) as exc:
        trace_path(m, **kwargs)
    assert exc.value.parameter == name  # the Python parameter, for the CLI to map to its flag


def test_trace_path_validates_the_membrane():
    with pytest.raises(dm.InputError, match="membrane"):
        trace_path(None)
