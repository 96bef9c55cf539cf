"""Observed convergence of the whole spectrum: ω of harmonics n = 1, 2, 5 under h- and
p-refinement, on the paper's §4 case (λ0 = 3, P = 0.1, φ = 0.1).

The reference is a much finer mesh (48 elements of order 8), whose ω agree with 64 × 8 to
≤ 7e-13 relative; every error fitted below is ≥ 1e-11, so the reference's own error moves
no slope by more than ~0.01.  Design orders:

* h-refinement at order p: ω converges as h^(2p) (a Galerkin eigenvalue converges at twice
  the energy-norm rate h^p, and ω = √ω² keeps the relative rate), as for the r–z modes
  (tests/verification/test_convergence.py);
* p-refinement on a fixed mesh: the equilibrium and the modes are analytic in R, so the
  error decays exponentially in p, ln(error) ≈ c − b·p: measured on 4 elements, p = 2 … 6,
  b = 5.19, 4.67, 3.78 for n = 1, 2, 5 (a factor of 44–180 per order), and ≥ 2.97 in every
  single step.
"""

import numpy as np
import pytest

import demembrane as dm

from ..conftest import fitted_order

HARMONICS = (1, 2, 5)
#: Modes k = 1 … MODES of each harmonic are compared (the worst relative error is fitted).
MODES = 4


def harmonic_omegas(elements, order):
    """{n: ω_{n,1…MODES}} of the paper's case on `elements` elements of order `order`."""
    eq = dm.solve_equilibrium(dm.Membrane(3.0, elements=elements, order=order), 0.1, 0.1)
    s = dm.mode_spectrum(eq, harmonics=list(HARMONICS), count=MODES)
    # the MODES lowest of each harmonic (the list is sorted by ω), every kind
    return {n: s.omega[s.harmonic == n][:MODES] for n in HARMONICS}


@pytest.fixture(scope="module")
def reference():
    return harmonic_omegas(48, 8)


def worst_errors(meshes, reference):
    """{n: [max_k |ω_{n,k}/ω_ref − 1| for each (elements, order) in meshes]}."""
    errs = {n: [] for n in HARMONICS}
    for ne, p in meshes:
        w = harmonic_omegas(ne, p)
        for n in HARMONICS:
            errs[n].append(float(np.max(np.abs(w[n] / reference[n] - 1))))
    return errs


# Meshes start where each slope is asymptotic and stop before the floor of 1.5–3e-13 where
# refinement saturates (the reference and the solver tolerances); measured errors: p = 2,
# 6.8e-4 … 2.5e-8; p = 3, 4.3e-4 … 5.5e-11; p = 4, 5.3e-7 … 1.9e-12 (n = 1 on 16 × 4, still
# 6–13 × the floor, local slope 7.99).
H_CASES = [(2, [8, 16, 32, 64]), (3, [4, 8, 16, 32]), (4, [6, 8, 12, 16])]


@pytest.mark.parametrize("p,meshes", H_CASES, ids=lambda c: str(c))
@pytest.mark.slow
def test_h_refinement_order_is_2p(p, meshes, reference):
    errs = worst_errors([(ne, p) for ne in meshes], reference)
    h = 1 / np.array(meshes)
    for n in HARMONICS:
        # measured fitted slopes 3.97–3.99 (p = 2), 5.92–5.94 (p = 3), 7.95–7.98 (p = 4); a slope
        # fitted over a factor ≥ 2.7 in h lies within ±0.4 of its asymptote, and the
        # neighbouring orders (2p ± 1, 2p ± 2) are ≥ 1 away, so a wrong order cannot pass
        assert fitted_order(h, errs[n]) == pytest.approx(2 * p, abs=0.4), f"n = {n}"


P_ORDERS = [2, 3, 4, 5, 6]


@pytest.mark.slow
def test_p_refinement_is_exponential(reference):
    errs = worst_errors([(4, p) for p in P_ORDERS], reference)
    orders = np.array(P_ORDERS, float)
    for n in HARMONICS:
        e = np.array(errs[n])
        # exponential: ln e linear in p with decay b (measured 5.19, 4.67, 3.78 for n = 1, 2,
        # 5); b > ln 20 = 3.0 asks for a factor ≥ 20 per order, which no fixed algebraic
        # rate sustains over p = 2 … 6
        b = -np.polyfit(orders, np.log(e), 1)[0]
        assert b > np.log(20.0), f"n = {n}: decay {b:.2f} per order"
        # and no step slows to an algebraic rate: an error ∝ p^(−s) would give a ratio
        # ((p + 1)/p)^s → 1, falling step by step; measured every ratio ≥ 19 (2.97 in ln)
        steps = np.log(e[:-1] / e[1:])
        assert np.all(steps > np.log(10.0)), f"n = {n}: steps {np.round(steps, 2)}"
