"""A tuning grid refuses the loads beyond the critical pressure from one pressure path per
voltage (`pressure_ceiling`): every point must be what solving it on its own, its own
loading ray proving a refusal, gives (paper §5, Fig. 9)."""

import itertools

import pytest

import demembrane as dm
from demembrane.analyses.critical import critical_pressure
from demembrane.analyses.pressure_ceiling import pressure_ceiling
from demembrane.analyses.tuning import _tune_at
from demembrane.membrane import MembraneSpec

#: λ0 = 3 (Fig. 9b): P_c = 0.3817 at φ = 0.15 and 0.5207 at φ = 0.1, 0.6666 at φ = 0.  The
#: pressures are out of order, so that a point below the ceiling comes after the column's
#: first refusal and must still be solved (0.45 at φ = 0.1).
PRESSURES = [0.3, 0.6, 0.45, 0.55]
VOLTAGES = [0.0, 0.1, 0.15]
OPTIONS = (2, None, 0, tuple(range(9)))  # count, breakdown field, harmonic, harmonics


@pytest.fixture(scope="module")
def grids():
    spec = MembraneSpec(3.0)
    new = _tune_at(spec, PRESSURES, VOLTAGES, OPTIONS)
    # the reference: every point solved on its own, its own loading ray proving a refusal
    old = _tune_at(spec, PRESSURES, VOLTAGES, OPTIONS, columns=False)
    return new, old


def test_the_grid_is_the_grid_of_points_solved_one_by_one(grids):
    new, old = grids
    assert [(p.pressure, p.voltage) for p in new] == list(itertools.product(PRESSURES, VOLTAGES))
    for a, b in zip(new, old):
        assert (a.pressure, a.voltage) == (b.pressure, b.voltage)
        assert (a.stable, a.branch, a.flags, a.unstable_harmonics) == (
            b.stable,
            b.branch,
            b.flags,
            b.unstable_harmonics,
        ), a
        assert (a.omega is None) == (b.omega is None), a
        if a.omega is not None:
            assert a.omega == b.omega, a  # the same solve and eigen-solver on both sides
        else:
            # the refusal names the same critical state; only how the path past the
            # fold was followed (the load's own ray, or the column's pressure path) differs
            assert a.error.split("; past it")[0] == b.error.split("; past it")[0], a
            assert a.error.startswith("no stable equilibrium") and "critical pressure" in a.error


def test_the_column_refuses_without_a_ray_only_beyond_its_critical_pressure(grids):
    new, old = grids
    refused = [a for a, b in zip(new, old) if a.error != b.error]
    # the columns φ = 0.1 (one load beyond 0.5207 after the first) and φ = 0.15 (two)
    assert [(p.pressure, p.voltage) for p in refused] == [(0.45, 0.15), (0.55, 0.1), (0.55, 0.15)]
    # the point 0.45 at φ = 0.1 is below that column's ceiling: solved, with frequencies
    below = next(p for p in new if (p.pressure, p.voltage) == (0.45, 0.1))
    assert below.omega is not None and below.stable


@pytest.mark.parametrize("phi", [0.1, 0.15])
def test_the_ceiling_is_the_critical_pressure_of_the_path(phi):
    m = dm.Membrane(3.0)
    c = pressure_ceiling(m, phi)
    pc = critical_pressure(m, phi, harmonics=(0,)).pressure
    # both refine the same fold of the same discrete path to ~1e-10 in P
    assert c.critical == pytest.approx(pc, abs=1e-9)
    # nothing on the path past the fold rises above it (the neo-Hookean pressure falls)
    assert c.top == pytest.approx(c.critical, abs=1e-9)
    assert not c.refuses(c.critical) and c.refuses(c.critical * (1 + 1e-6))


def test_no_ceiling_for_a_stiffening_material():
    # past its fold a Gent membrane stiffens and may hold the load again (an upper branch):
    # its column proves nothing, and each of its points is solved on its own
    m = dm.Membrane(3.0, material=dm.gent(jm=97.2))
    assert pressure_ceiling(m, 0.1) is None


def test_a_column_is_followed_only_where_a_later_load_lies_beyond(monkeypatch):
    from demembrane.analyses import tuning

    calls = []
    monkeypatch.setattr(
        tuning, "pressure_ceiling", lambda m, phi: calls.append(phi) or pressure_ceiling(m, phi)
    )
    spec = MembraneSpec(3.0)
    # one refused load a column (as in Fig. 8): no path, the refusal is the ray's own
    [p] = _tune_at(spec, [0.6], [0.1], OPTIONS)
    assert p.omega is None and "followed to apex stretch" in p.error and calls == []
    # below the critical pressure 0.5207 after the refusal: nothing to refuse either
    _tune_at(spec, [0.6, 0.5], [0.1], OPTIONS)
    assert calls == []
