"""Observed convergence order from a fitted log–log slope equals the design order.

Design orders for elements of order p (uniform mesh size h):
* eigenvalues ω² and ω: 2p (Galerkin eigenvalues converge at twice the energy-norm rate);
* the volume, a smooth integral functional: 2p;
* the apex height z(0), a point value on the axis, where the axisymmetric Green's function
  is log-singular: p + 2 for even p (p + 1 for odd p, measured in benchmarks/).
"""

import numpy as np
import pytest

import demembrane as dm

from ..conftest import fitted_order


def _solve(ne, p):
    eq = dm.solve_equilibrium(dm.Membrane(3.0, elements=ne, order=p), 0.1, 0.1)
    return dm.natural_modes(eq, count=7).omega, eq.apex_height, eq.volume


def apex_order(p):
    """Design order of the apex height: p + 2 for even p, p + 1 for odd p."""
    return 2 * (p // 2) + 2


#: Relative errors below this are round-off, not discretisation error (the volume, a sum
#: over the elements, carries a few ulps: 1e-16 … 2e-15 measured against two references).
ROUND_OFF = 1e-14

# Meshes start where each quantity is asymptotic and stop before round-off (1e-13);
# the volume at p = 4 is already at round-off on 6 elements, so it is not fitted there.
CASES = [
    (2, [8, 16, 32, 64], ("omega", "apex", "volume")),
    (3, [4, 8, 16, 32], ("omega", "apex", "volume")),
    (4, [6, 8, 12, 16], ("omega", "apex")),
]


@pytest.mark.parametrize("p,meshes,quantities", CASES)
@pytest.mark.slow
def test_observed_orders(p, meshes, quantities, paper_reference):
    eq_ref, md_ref = paper_reference
    errs = {"omega": [], "apex": [], "volume": []}
    for ne in meshes:
        w, a, v = _solve(ne, p)
        errs["omega"].append(np.max(np.abs(w / md_ref.omega - 1)))
        errs["apex"].append(abs(a / eq_ref.apex_height - 1))
        errs["volume"].append(abs(v / eq_ref.volume - 1))
    h = 1 / np.array(meshes)
    design = {"omega": 2 * p, "volume": 2 * p, "apex": apex_order(p)}
    for q in quantities:
        # errors at round-off (`ROUND_OFF`: the volume at p = 3 on 32 elements is 2e-15,
        # and its rounding moved the fitted slope from 6.3 to 6.6 when the assembly's
        # summation order changed) are left out of the fit; at least three points remain
        e = np.array(errs[q])
        keep = e > ROUND_OFF
        assert keep.sum() >= 3, (q, e)
        # a slope fitted over a factor ≥ 2.7 in h lies within ±0.4 of its asymptote here;
        # the neighbouring orders are ≥ 1 away, so a wrong order cannot pass
        assert fitted_order(h[keep], e[keep]) == pytest.approx(design[q], abs=0.4), q


def test_default_discretisation_accuracy(paper_case, paper_reference):
    """ω1…ω7 of the paper's case to ≤ 1e-6 relative of the converged values."""
    np.testing.assert_allclose(paper_case[1].omega, paper_reference[1].omega, rtol=1e-6)
    assert paper_case[0].apex_height == pytest.approx(paper_reference[0].apex_height, rel=1e-9)
