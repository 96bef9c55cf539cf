"""Exact answers: flat-membrane Bessel frequencies, small deflection, boundary values."""

import numpy as np
import pytest
from scipy.special import jn_zeros

import demembrane as dm


def flat_frequencies(lam, phi, n=4, me=0.0):
    """docs/model.md, exact solutions: transverse j0,n√(1 − λ0⁻⁶ − φ²λ0²), radial
    j1,n√(1 + 3λ0⁻⁶ − φ²λ0²)."""
    t = jn_zeros(0, n) * np.sqrt((1 - lam**-6 - phi**2 * lam**2) / (1 + me))
    r = jn_zeros(1, n) * np.sqrt((1 + 3 * lam**-6 - phi**2 * lam**2) / (1 + me))
    kinds = ["out-of-plane"] * n + ["in-plane"] * n
    order = np.argsort(np.r_[t, r])
    return np.r_[t, r][order], [kinds[i] for i in order]


@pytest.mark.parametrize(
    "lam,phi,me", [(3.0, 0.0, 0.0), (3.0, 0.1, 0.0), (1.5, 0.3, 0.0), (2.0, 0.2, 4.0)]
)
def test_flat_membrane_bessel_frequencies(lam, phi, me):
    eq = dm.solve_equilibrium(dm.Membrane(lam, electrode_mass=me), 0.0, phi)
    assert eq.apex_height == 0.0
    md = dm.natural_modes(eq, count=8)
    exact, kinds = flat_frequencies(lam, phi, 6, me)
    # the default mesh (10 elements of order 6) converges as h^12: ~1e-12 for these modes
    np.testing.assert_allclose(md.omega, exact[:8], rtol=1e-8)
    assert md.kind == kinds[:8]


@pytest.mark.parametrize("lam,phi", [(3.0, 0.0), (2.0, 0.2), (1.2, 0.1)])
def test_small_deflection_apex_height(lam, phi):
    P = 1e-4
    eq = dm.solve_equilibrium(dm.Membrane(lam), P, phi)
    z0 = P * lam**4 / (4 * (lam**2 - lam**-4 - phi**2 * lam**4))
    # the linear theory neglects terms of relative order z0² (≈1e-8 here)
    assert eq.apex_height == pytest.approx(z0, rel=1e-6)


def test_boundary_values_and_centre(paper_case):
    eq, _ = paper_case
    assert eq.stretch2[-1] == pytest.approx(3.0, rel=1e-14)  # λ2(A) = λ0 exactly
    assert eq.r[0] == 0.0 and eq.z[-1] == 0.0
    # λ1 = λ2 at the centre, up to the discretisation error of z'(0) = 0 (natural BC)
    assert eq.stretch1[0] == pytest.approx(eq.stretch2[0], rel=1e-9)
    # both stretches are largest at the centre and fall monotonically (paper Fig. 3)
    assert np.all(np.diff(eq.stretch1) < 0) and np.all(np.diff(eq.stretch2) < 0)


def test_true_field_and_stresses(paper_case):
    eq, _ = paper_case
    np.testing.assert_allclose(eq.true_field, eq.stretch1 * eq.stretch2 * 0.1, rtol=1e-14)
    np.testing.assert_allclose(eq.sigma1, eq.stretch1 * eq.s1, rtol=1e-14)
    sigma2 = eq.stretch2**2 - (eq.stretch1 * eq.stretch2) ** -2 - eq.true_field**2  # eq (19)
    np.testing.assert_allclose(eq.sigma2, sigma2, rtol=1e-12)


def test_modes_are_normalised(paper_case):
    eq, md = paper_case
    m = eq.membrane
    for i in range(md.count):
        # ∫(r̂² + ẑ²) dR = 1, checked with a fine trapezoid on the nodal values
        R = eq.R
        val = np.trapezoid(md.r_hat[i] ** 2 + md.z_hat[i] ** 2, R)
        assert val == pytest.approx(1.0, rel=2e-2)  # trapezoid on ~60 nodes: ~1% error
    assert m.n_dof == md.stats["unknowns"]


def test_no_equilibrium_beyond_critical():
    with pytest.raises(dm.NoEquilibriumError, match="beyond the critical state") as exc:
        dm.solve_equilibrium(dm.Membrane(3.0), 2.0, 0.0)
    reached = exc.value.reached["pressure"]
    # the stable branch at λ0 = 3 ends at the pressure peak, below 2/λ0 (docs/model.md, exact
    # solutions)
    assert 0.3 < reached < 2 / 3
    with pytest.raises(dm.NoEquilibriumError):
        dm.solve_equilibrium(dm.Membrane(3.0), 0.0, 0.5)  # flat membrane loses tension
