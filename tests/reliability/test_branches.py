"""Equilibrium branches past limit points (issue 13, class 2; class 12 for the API).

Load stepping stalls at a limit point of the loading path; the solver then
follows the path by arclength continuation and returns the stable state it
reaches at the requested load, saying which branch that is.  It refuses only
when the path never comes back to the load (neo-Hookean beyond its peak).
"""

import numpy as np
import pytest

import demembrane as dm
from demembrane.analyses import solve_equilibrium
from demembrane.analyses.path import trace_path
from demembrane.analyses.snap import snap_through


@pytest.fixture(scope="module")
def gent_snap():
    """Gent jm = 97.2 at λ0 = 1.2 (the snap-through of the paper's §3), coarse mesh."""
    m = dm.Membrane(1.2, dm.gent(97.2), elements=6, order=6)
    return m, snap_through(m)


@pytest.mark.parametrize("pressure", [1.76, 1.8, 2.0, 2.5])
def test_upper_branch_past_the_snap(gent_snap, pressure):
    m, st = gent_snap
    eq = solve_equilibrium(m, pressure)
    assert eq.stable
    assert eq.branch == "upper"
    assert "snap-through" in eq.note and f"{st.maximum.pressure:.6g}" in eq.note
    # above the minimum's volume: the upper branch, not the lower one
    assert eq.volume > st.minimum.volume
    # the same state on the traced path: Newton from the path's bracketing point on the
    # rising upper branch gives the same volume (both are converged to ~1e-11 in F)
    p = trace_path(m, max_steps=2000, apex_limit=50.0, stop=pressure + 0.1)
    up = np.flatnonzero((p.volume > st.minimum.volume) & (p.pressure >= pressure))[0]
    ref = solve_equilibrium(m, pressure, initial=p.states[up])
    assert ref.branch == "initial"
    assert eq.volume == pytest.approx(ref.volume, rel=1e-9)  # two converged Newton solves


def test_volume_agrees_with_snap_through_jump_target(gent_snap):
    m, st = gent_snap
    P = st.jump_up.pressure
    eq = solve_equilibrium(m, P * (1 + 1e-9))
    assert eq.branch == "upper"
    # dv/dP ≈ 240 on the upper branch there, so a 1.8e-9 step in P moves v by ~4e-7
    assert eq.volume == pytest.approx(st.jump_up.volume_after, rel=1e-6)


@pytest.mark.parametrize("pressure", [1.0, 1.5, 1.74])
def test_below_the_peak_stays_on_the_loading_branch(gent_snap, pressure):
    m, st = gent_snap
    eq = solve_equilibrium(m, pressure)
    assert eq.branch == "loading" and eq.note == ""
    assert eq.volume < st.maximum.volume  # the lower branch, reached without a jump


@pytest.mark.parametrize("pressure", [10.0, 20.0, 50.0])
def test_gent_near_its_lock_holds_large_pressures(pressure):
    # jm = 20 at λ0 = 3: no limit point; the tangent grows near the lock and the
    # residual's round-off floor with it (the Newton test is relative to the tangent)
    m = dm.Membrane(3.0, dm.gent(20.0), elements=6, order=6)
    eq = solve_equilibrium(m, pressure)
    assert eq.stable and eq.branch == "loading"
    i1 = eq.stretch1**2 + eq.stretch2**2 + (eq.stretch1 * eq.stretch2) ** -2
    assert np.all(i1 - 3 < 20.0)


@pytest.mark.parametrize(
    ("prestretch", "pressure"), [(3.0, 1.0), (3.0, 2.0), (1.5, 3.0), (1.2, 2.0)]
)
def test_neo_hookean_beyond_its_peak_is_refused(prestretch, pressure):
    m = dm.Membrane(prestretch, elements=6, order=6)
    with pytest.raises(dm.NoEquilibriumError, match="beyond the critical state") as exc:
        solve_equilibrium(m, pressure)
    err = exc.value
    assert err.pressure == pressure and err.voltage == 0.0
    pc = dm.analyses.critical.critical_pressure(m, 0.0).pressure
    assert err.critical_pressure == pytest.approx(pc, rel=1e-8)  # both refined folds
    assert f"{pc:.6g}" in str(err)
    assert "without regaining the load" in str(err)


@pytest.mark.parametrize("voltage", [0.4, 0.6])
def test_voltage_beyond_the_flat_loss_of_tension_is_refused(voltage):
    m = dm.Membrane(3.0, elements=6, order=6)
    with pytest.raises(dm.NoEquilibriumError, match="loses tension") as exc:
        solve_equilibrium(m, 0.0, voltage)
    # 1 − λ0⁻⁶ − φ²λ0² = 0 (docs/model.md, exact solutions); the numerical root is exact to
    # round-off
    assert exc.value.critical_voltage == pytest.approx(np.sqrt((1 - 3.0**-6) / 9), rel=1e-9)


def test_the_fast_path_does_no_continuation():
    eq = solve_equilibrium(dm.Membrane(3.0), 0.1, 0.1)
    assert eq.stats.continuation_steps == 0 and eq.branch == "loading"
    assert "branch" in eq.summary() and "note" in eq.summary()


@pytest.mark.parametrize(
    ("args", "kwargs", "name"),
    [
        ((None, 0.1), {}, "membrane"),
        (("3", 0.1), {}, "membrane"),
        ((dm.Membrane(3.0, elements=2, order=2), float("nan")), {}, "pressure"),
        ((dm.Membrane(3.0, elements=2, order=2), -1.0), {}, "pressure"),
        ((dm.Membrane(3.0, elements=2, order=2), 0.1, "x"), {}, "voltage"),
        ((dm.Membrane(3.0, elements=2, order=2), 0.1), {"min_step": 0.0}, "min_step"),
        ((dm.Membrane(3.0, elements=2, order=2), 0.1), {"stretch_limit": 1.0}, "stretch_limit"),
        ((dm.Membrane(3.0, elements=2, order=2), 0.1), {"initial": [1.0, 2.0]}, "initial"),
    ],
)
def test_solve_equilibrium_validates_its_arguments(args, kwargs, name):
    with pytest.raises(dm.InputError, match=name):
        solve_equilibrium(*args, **kwargs)
