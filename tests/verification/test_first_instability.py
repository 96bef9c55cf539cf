"""The first instability along the loading path, checked against every harmonic (issue 15).

The §3 path (pressure at fixed voltage φ) for λ0 = 1.5, 3, 5 and φ = 0, 0.1, against every
n ≤ 10: the axisymmetric fold comes first in all six cases, with every other harmonic far
from losing stiffness there (docs/stability.md).  Where the membrane loses tension (no
bending stiffness), the wrinkling harmonics go unstable first instead: the flat membrane
at its critical voltage loses every harmonic at once, and an inflated Gent membrane at a
small λ0 under voltage bifurcates into many nodal diameters before its fold.
"""

import numpy as np
import pytest

import demembrane as dm
from demembrane.analyses.bifurcation import lowest_omega_squared
from demembrane.analyses.loading import newton_at

SECTION3 = [(lam, phi) for lam in (1.5, 3.0, 5.0) for phi in (0.0, 0.1)]


@pytest.mark.parametrize("lam,phi", SECTION3)
@pytest.mark.slow
def test_the_fold_comes_first_on_the_section3_path(lam, phi):
    m = dm.Membrane(lam)
    c = dm.critical_pressure(m, phi, harmonics="0:10")
    assert c.kind == "fold" and c.harmonic == 0 and c.harmonics == tuple(range(11))
    assert c.tension_lost is None and c.note == ""
    # the same fold as the axisymmetric search alone (n = 0): the watch changes nothing
    # but what is looked at, so the two agree to the fold refinement's round-off
    assert c.fold == c.pressure
    assert c.pressure == pytest.approx(dm.critical_pressure(m, phi, harmonics=0).pressure, 1e-12)
    # at the fold every other family is far from zero: ω² of n = 1 is 3.3–3.7 and grows
    # with n (so n > 10 is stiffer still), the torsional one ~10 (units μ/(ρA²)).  The
    # margin 3.0 is an order of magnitude of ω², not a tolerance: nothing is near zero.
    w2 = [lowest_omega_squared(m, c.x, c.pressure, phi, n, "full") for n in range(1, 11)]
    assert min(w2) > 3.0 and np.all(np.diff(w2) > 0)
    assert lowest_omega_squared(m, c.x, c.pressure, phi, 0, "torsion") > 9.0


def test_the_flat_membrane_loses_every_harmonic_at_its_critical_voltage():
    m = dm.Membrane(3.0)
    c = dm.critical_voltage(m, 0.0)
    assert c.kind == "loss of tension" and c.harmonic is None and c.fold is None
    phi_c = np.sqrt(1 - 3.0**-6) / 3.0  # 1 − λ0⁻⁶ − φ²λ0² = 0 (neo-Hookean)
    assert c.voltage == pytest.approx(phi_c, rel=1e-10)
    x = m.flat_state()
    # the out-of-plane stiffness of every harmonic is the tension × its Laplacian, so
    # all lose it together at φ_c: 1e-6 on either side is decided cleanly (ω² ∝ 1e-6)
    below = dm.harmonic_stability(m, x, 0.0, phi_c * (1 - 1e-6), "0:10")
    above = dm.harmonic_stability(m, x, 0.0, phi_c * (1 + 1e-6), "0:10")
    assert below.stable
    assert above.unstable == tuple(range(11)) and not above.rz_stable
    assert above.torsion_stable  # the in-plane shear keeps its stiffness
    eq = dm.solve_equilibrium(m, 0.0, phi_c * (1 - 1e-6), harmonics="0:10")
    assert eq.stable and eq.unstable_harmonics == () and eq.flags() == []


@pytest.fixture(scope="module")
def wrinkling():
    """Gent (Jm = 97.2) at λ0 = 1.1 under voltage at P = 0.05: the rim loses tension."""
    m = dm.Membrane(1.1, material=dm.gent(jm=97.2))
    return m, dm.critical_voltage(m, 0.05, harmonics="0:40")


def test_a_wrinkling_bifurcation_comes_before_the_fold_where_tension_is_lost(wrinkling):
    m, c = wrinkling
    assert c.kind == "bifurcation" and c.family == "full"
    # the highest harmonic checked goes first: without bending stiffness K_n ~ n² σ_θ,
    # so the more nodal diameters, the sooner a compressive hoop stress destabilises it
    assert c.harmonic == 40
    assert c.voltage < c.fold  # the fold, for reference, comes later (0.6697)
    assert c.fold == pytest.approx(0.66969, abs=1e-4)  # a value of this mesh, to 1e-4
    # the path step with the first compressive stress lies at or before the bifurcation
    assert c.tension_lost is not None and c.tension_lost <= c.voltage
    assert "lost tension" in c.note
    # checking only n ≤ 8 misses it: the fold is reported, with the loss of tension noted
    c8 = dm.critical_voltage(m, 0.05)
    assert c8.kind == "fold" and c8.voltage == pytest.approx(c.fold, rel=1e-10)
    assert "lost tension" in c8.note


def test_the_bifurcation_is_located_to_1e8_in_the_load(wrinkling):
    m, c = wrinkling
    P, phi = c.pressure, c.voltage
    assert abs(lowest_omega_squared(m, c.x, P, phi, 40, "full")) < 1e-6
    for d, sign in ((-1e-8, 1.0), (1e-8, -1.0)):
        res = newton_at(m, c.x, P, phi * (1 + d))
        assert res.converged
        # ω²(φ) has slope ~1e3 here, so a step of 1e-8 in φ moves ω² by ~1e-5, far above
        # the eigensolver's and Newton's round-off (~1e-10)
        assert sign * lowest_omega_squared(m, res.x, P, phi * (1 + d), 40, "full") > 0


def test_the_path_and_the_equilibrium_name_the_unstable_harmonics(wrinkling):
    m, c = wrinkling
    res = newton_at(m, c.x, c.pressure, c.voltage * 1.001)
    eq = dm.analyses.build_equilibrium(m, res.x, c.pressure, c.voltage * 1.001, harmonics="0:40")
    assert not eq.stable and 40 in eq.unstable_harmonics and 0 not in eq.unstable_harmonics
    assert eq.summary()["unstable_harmonics"] == list(eq.unstable_harmonics)
    # the default check (n ≤ 8) calls the same state stable
    assert dm.analyses.build_equilibrium(m, res.x, c.pressure, c.voltage * 1.001).stable
