"""Stability: limit points, critical states and curves against exact and independent checks."""

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

import demembrane as dm
from demembrane.analyses.critical import critical_pressure, critical_voltage
from demembrane.analyses.critical_curve import critical_curve
from demembrane.analyses.equilibrium import build_equilibrium
from demembrane.analyses.path import trace_path
from demembrane.analyses.snap import snap_through
from demembrane.analyses.volume import solve_at_volume

from ..conftest import fitted_order


@pytest.fixture(scope="module")
def crit3():
    m = dm.Membrane(3.0)
    return m, critical_pressure(m, 0.1)


@pytest.mark.slow
def test_large_prestretch_limit():
    """P_c → 2/λ0, reached near a hemisphere (apex height → ring radius λ0)."""
    gaps = []
    for lam in (2.0, 3.0, 4.0, 6.0):
        c = critical_pressure(dm.Membrane(lam), 0.0)
        gaps.append(abs(c.pressure * lam / 2 - 1))
        assert c.apex_height / lam == pytest.approx(1.0, abs=0.02)
    assert gaps == sorted(gaps, reverse=True)  # the gap closes as λ0 grows
    assert gaps[-1] < 1e-4  # the neglected λ0⁻⁶ terms are ~2e-5 at λ0 = 6


def test_fold_agrees_with_independent_maximum_of_volume_controlled_path(crit3):
    """The refined fold equals max_v P(v) found by Brent on volume control, to 1e-9."""
    m, c = crit3
    state = {"x": c.x, "P": c.pressure}

    def negP(v):
        x, P = solve_at_volume(m, v, 0.1, state["x"], state["P"])
        return -P

    res = minimize_scalar(negP, bracket=(0.97 * c.volume, c.volume, 1.03 * c.volume), tol=1e-10)
    # P(v) is flat at its maximum, so a volume error δ costs only ~δ² in P
    assert -res.fun == pytest.approx(c.pressure, rel=1e-9)
    assert res.x == pytest.approx(c.volume, rel=1e-4)


def test_omega1_squared_vanishes_linearly_at_fold(crit3):
    m, c = crit3
    deltas = np.array([1e-3, 2e-3, 4e-3, 8e-3])
    w2 = []
    x, P = c.x, c.pressure
    for d in deltas:
        x, P = solve_at_volume(m, c.volume * (1 - d), 0.1, x, P)
        eq = build_equilibrium(m, x, P, 0.1)
        w2.append(dm.natural_modes(eq, count=1).omega_squared[0])
    w2 = np.array(w2)
    assert np.all(w2 > 0)
    # linear in the distance to the fold along the path: fitted exponent 1 (±0.05 for the
    # curvature of ω1²(v) over this 8× range)
    assert fitted_order(deltas, w2) == pytest.approx(1.0, abs=0.05)
    # and at the fold itself ω1² = 0 to the refinement tolerance
    eqc = build_equilibrium(m, c.x, c.pressure, 0.1, stable=False)
    assert abs(dm.natural_modes(eqc, count=1).omega_squared[0]) < 1e-8


def test_volume_path_agrees_with_pressure_path_below_peak(crit3):
    m, c = crit3
    for P in (0.1, 0.3, 0.5):
        eq = dm.solve_equilibrium(m, P, 0.1)
        x, Pv = solve_at_volume(m, eq.volume, 0.1, eq.x * 0.98, 0.0)
        assert Pv == pytest.approx(P, rel=1e-9)
        np.testing.assert_allclose(x, eq.x, atol=1e-9)


def test_pressure_path_goes_through_the_limit_point():
    m = dm.Membrane(3.0)
    p = trace_path(m, 0.0, 0.0, ds=0.05, max_steps=80)
    assert len(p.limit_points) >= 1
    lp = p.limit_points[0]
    assert lp.kind == "maximum"
    assert lp.pressure == pytest.approx(critical_pressure(m, 0.0).pressure, rel=1e-10)
    after = p.volume > lp.volume
    assert after.any(), "the path must continue past the peak"
    assert np.all(~p.stable[after]) and np.all(p.stable[p.volume < 0.95 * lp.volume])
    # each point carries its data
    assert p.omega.shape == (len(p.pressure), 1) and p.apex_stretch[0] == pytest.approx(3.0)


def test_voltage_path_and_critical_voltage():
    m = dm.Membrane(3.0)
    c = critical_voltage(m, 0.1)
    p = trace_path(m, 0.1, 0.0, parameter="voltage", ds=0.02, max_steps=80)
    assert p.limit_points and p.limit_points[0].voltage == pytest.approx(c.voltage, rel=1e-9)
    # consistent with the critical pressure at that voltage
    assert critical_pressure(m, c.voltage).pressure == pytest.approx(0.1, rel=1e-7)


@pytest.mark.parametrize("lam", [1.5, 2.5, 3.0, 5.0])
def test_pure_voltage_critical_is_loss_of_tension(lam):
    c = critical_voltage(dm.Membrane(lam), 0.0)
    assert c.control == "voltage" and c.pressure == 0.0
    # 1 − λ0⁻⁶ − φ²λ0² = 0 (docs/model.md, exact solutions), exact for the flat state up to
    # the eigen-solver
    assert c.voltage == pytest.approx(np.sqrt(1 - lam**-6) / lam, rel=1e-9)


@pytest.mark.parametrize("lam", [1.5, 2.5, 3.0, 4.0, 5.0])
def test_flat_critical_voltage_is_exact_in_a_few_solves(lam, monkeypatch):
    from demembrane.analyses import flat

    solves = []
    one = flat.flat_omega1_sq
    monkeypatch.setattr(flat, "flat_omega1_sq", lambda m, phi: solves.append(phi) or one(m, phi))
    phi = flat.flat_critical_voltage(dm.Membrane(lam))
    # ω1² of the flat state is linear in φ² (ideal dielectric): the secants are exact up
    # to the eigenvalues' rounding, O(1e-15) (it was 8e-10 at λ0 = 2.5 with secants
    # through two points a hair apart)
    assert phi == pytest.approx(np.sqrt(1 - lam**-6) / lam, rel=1e-13)
    # ω1²(0), the first secant, then one settled step: 5 solves (it took 33 before)
    assert len(solves) <= 6


def test_critical_pressure_accuracy_at_default_mesh(crit3):
    _, c = crit3
    fine = critical_pressure(dm.Membrane(3.0, elements=24, order=8), 0.1)
    assert c.pressure == pytest.approx(fine.pressure, rel=1e-5)


def test_critical_curve_is_fold_continuation():
    m = dm.Membrane(2.0)
    cc = critical_curve(m, points=12)
    assert cc.voltage[0] == 0.0 and cc.pressure[-1] == 0.0
    assert cc.pressure[0] == pytest.approx(critical_pressure(m, 0.0).pressure, rel=1e-10)
    assert cc.voltage[-1] == pytest.approx(critical_voltage(m, 0.0).voltage, rel=1e-10)
    # from the pure-pressure end to the pure-voltage end, P falls as φ rises (Fig. 5)
    assert np.all(np.diff(cc.pressure) < 0) and np.all(np.diff(cc.voltage) > 0)
    k = len(cc.pressure) // 2
    assert critical_pressure(m, cc.voltage[k]).pressure == pytest.approx(cc.pressure[k], rel=1e-8)


def test_critical_values_fall_with_prestretch():
    """Fig. 5: for the same A and H, the critical p and Φ decrease with the prestretch."""
    Pc = [critical_pressure(dm.Membrane(lam), 0.05).pressure for lam in (1.5, 2, 3, 4)]
    assert np.all(np.diff(Pc) < 0)


def test_gent_snap_through():
    st = snap_through(dm.Membrane(1.2, dm.gent(97.2)), 0.0)
    mx, mn = st.maximum, st.minimum
    assert mx.pressure > mn.pressure and mx.volume < mn.volume
    up, down = st.jump_up, st.jump_down
    assert up.volume_after > mn.volume  # lands on the upper stable branch
    assert down.volume_after < mx.volume  # and back on the lower one
    eq = dm.solve_equilibrium(st.path.membrane, mx.pressure * (1 - 1e-9), 0.0)
    assert eq.volume == pytest.approx(mx.volume, rel=1e-2)  # loading reaches the maximum
    with pytest.raises(dm.InputError, match="no snap-through"):
        snap_through(dm.Membrane(3.0), 0.0)


@pytest.mark.parametrize("P", [0.01, 0.2])
def test_unstretched_membrane_inflates(P):
    """λ0 = 1: no transverse stiffness when flat, so the solver starts from a cap."""
    eq = dm.solve_equilibrium(dm.Membrane(1.0), P, 0.0)
    assert eq.stable and eq.apex_height > 0
    assert np.all(dm.natural_modes(eq, count=3).omega > 0)


def test_unstretched_scaling():
    """The stiffness comes from the deflection itself: z0 grows like P^(1/3) at small P."""
    z = [dm.solve_equilibrium(dm.Membrane(1.0), P, 0.0).apex_height for P in (1e-3, 8e-3)]
    assert np.log(z[1] / z[0]) / np.log(8) == pytest.approx(1 / 3, abs=0.02)
