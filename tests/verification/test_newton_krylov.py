"""Matrix-free periodic orbits (issue 17): Jacobian-vector products, the linear-map
preconditioner, Newton–Krylov shooting and Arnoldi Floquet multipliers against the dense
monodromy; and a tongue boundary on a finer mesh against the default one."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from demembrane.analyses import floquet, krylov
from demembrane.analyses.floquet import MembraneFloquetTest
from demembrane.analyses.period_map import PeriodMap
from demembrane.analyses.response import dynamic_membrane
from demembrane.analyses.shooting import shoot
from demembrane.membrane import integrator
from demembrane.membrane.dissipation import Damping

P, DC, AC, OMEGA = 0.1, 0.1, 0.01, 2.0  # the paper's §6 case


@pytest.fixture(scope="module", params=[None, 0.02], ids=["undamped", "damped"])
def orbit(request):
    """The harmonic orbit at Ω = 2 on the 39-unknown dynamics mesh, by dense shooting."""
    d = Damping(request.param) if request.param else None
    pm = PeriodMap(dynamic_membrane(3.0), P, DC, omega_min=OMEGA, damping=d)
    y, mon, _, _ = shoot(pm, OMEGA, AC, method="dense")
    return pm, y, mon


def test_products_are_the_dense_monodromy_times_a_vector(orbit):
    pm, y, mon = orbit
    J = krylov.Monodromy(pm, y, OMEGA, AC)
    V = np.random.default_rng(0).standard_normal((2 * pm.n, 3))
    for v in V.T:
        # the same discrete variational equation, banded instead of dense products: equal
        # to rounding over a period of steps (1e-12 of ‖mon‖·‖v‖, margin 10×)
        err = np.abs(J.matvec(v) - mon @ v).max()
        assert err <= 1e-11 * np.abs(mon).max() * np.abs(v).max() * pm.n
    assert J.products == 3
    # the whole monodromy with banded products equals the dense one
    ban = pm(y, OMEGA, AC, directions=np.eye(2 * pm.n))[1]
    assert np.abs(ban - mon).max() <= 1e-11 * np.abs(mon).max()


def test_linear_map_is_exact_without_forcing(orbit):
    """At φac = 0 the tangent dynamics about the static state is the linear map itself,
    so (Φ' − I)·(Φ_lin − I)⁻¹ r = r to rounding."""
    pm, _, _ = orbit
    ys = pm.static_state()
    mon0 = pm(ys, OMEGA, 0.0)[1]
    L = krylov.LinearMap(pm, OMEGA)
    r = np.random.default_rng(1).standard_normal(2 * pm.n)
    for sigma in (1.0, -1.0):
        z = L.solve(r, sigma)
        res = (mon0 - sigma * np.eye(2 * pm.n)) @ z - r
        # rounding of N = 384 steps on a ~1e5-scaled z: 1e-9 relative to ‖r‖ is 1e3× it
        assert np.abs(res).max() <= 1e-9 * np.abs(r).max()
    mu = np.sort_complex(np.linalg.eigvals(mon0))
    assert np.abs(np.sort_complex(L.multipliers()) - mu).max() <= 1e-9


def test_newton_krylov_finds_the_dense_orbit(orbit):
    pm, y, _ = orbit
    yk, J, it, res, products = krylov.newton_krylov(pm, OMEGA, AC)
    assert res <= 1e-10
    # both converged to 1e-10 of 1 + ‖y‖ (quadratically: far below it)
    assert np.abs(yk - y).max() <= 1e-9 * (1 + np.abs(y).max())
    # preconditioned by the linear map, GMRES needs far fewer products than the 2n = 78
    # columns of the dense monodromy, per Newton step
    assert products <= 20 * max(it, 1)
    assert isinstance(J, krylov.Monodromy)


@pytest.mark.parametrize("sigma", [-1.0, 1.0])
@pytest.mark.slow
def test_arnoldi_multipliers_agree_with_the_dense_monodromy(orbit, sigma):
    pm, y, mon = orbit
    J = krylov.Monodromy(pm, y, OMEGA, AC)
    mu, vec = J.near(sigma, 4)
    dense = np.linalg.eigvals(mon)
    nearest = dense[np.argsort(np.abs(dense - sigma))[:4]]
    # issue 17: agree to 1e-8 (each Arnoldi value against its nearest dense one, and the
    # same four found)
    for m in mu:
        assert np.abs(nearest - m).min() <= 1e-8
    for m in nearest:
        assert np.abs(mu - m).min() <= 1e-8
    # the eigenvectors are eigenvectors of the dense monodromy
    for m, v in zip(mu, vec.T):
        assert np.linalg.norm(mon @ v - m * v) <= 1e-7 * np.linalg.norm(v)


@pytest.mark.slow
def test_tongue_test_by_arnoldi_equals_the_dense_one(monkeypatch):
    """The Floquet test function of a tongue, with the multipliers by Arnoldi (forced on
    the 39-unknown mesh) and from the whole monodromy."""
    m = dynamic_membrane(3.0)
    dense = MembraneFloquetTest(m, P, DC, mode=1, k=1, omega_min=4.0)
    g_dense = dense(4.4, 0.02)
    monkeypatch.setattr(floquet, "ARNOLDI_LIMIT", 0)  # off by default (see floquet)
    monkeypatch.setattr("demembrane.analyses.shooting.KRYLOV_LIMIT", 0)
    arn = MembraneFloquetTest(m, P, DC, mode=1, k=1, omega_min=4.0)
    g_arn = arn(4.4, 0.02)
    assert abs(g_arn - g_dense) <= 1e-8 * max(1.0, abs(g_dense))
    assert arn.clear == dense.clear


def test_dense_tangents_chosen_for_small_meshes_only():
    assert not integrator.banded_tangents(39, 78)
    assert integrator.banded_tangents(39, 1)
    assert integrator.banded_tangents(1000, 2000)


def _left_boundary(membrane, a):
    """Ω of the left boundary of mode 1's principal tongue (k = 1) at φac = a, and 2ω1."""
    pm = PeriodMap(membrane, P, DC, omega_min=3.5)
    tip = 2 * pm.natural[0]
    g = MembraneFloquetTest(membrane, P, DC, mode=1, k=1, omega_min=3.5)
    return brentq(lambda om: g(om, a), 0.9 * tip, tip, xtol=1e-10), tip


@pytest.mark.slow
def test_tongue_boundary_on_a_finer_mesh_agrees_to_the_mesh_error():
    """The left boundary of the principal tongue at φac = 0.02 on 39 and 79 unknowns (the
    same time step: at Ω ≈ 4.5 the forcing, not the mesh, sets it).  Measured: the tip
    2ω1 moves by 1.0e-10 between the meshes, the boundary by 1.4e-9 (the tongue's width
    depends on the mode shape, which converges more slowly than its frequency), against a
    half-width of 0.052 at this φac."""
    b39, tip39 = _left_boundary(dynamic_membrane(3.0), 0.02)
    b79, tip79 = _left_boundary(dynamic_membrane(3.0, elements=10, order=4), 0.02)
    assert b39 < tip39 and b79 < tip79
    half = tip39 - b39
    assert abs(tip79 - tip39) <= 1e-8 * tip39  # the frequency converged: order 4 elements
    # the boundary agrees to the mesh error: a millionth of the half-width (measured 3e-8
    # of it), far below what a chart resolves
    assert abs(b79 - b39) <= 1e-6 * half


def test_newton_krylov_falls_back_where_gmres_needs_too_many_products():
    """A review's case on 79 unknowns (Φdc 0.1, φac 0.05, Ω 2): the forcing detunes the
    linear-map preconditioner and GMRES stalled, so Newton–Krylov failed where the dense
    Newton converges; the correction now falls back to the whole monodromy."""
    pm = PeriodMap(dynamic_membrane(3.0, elements=10, order=4), P, DC, omega_min=2.0)
    y_dense = shoot(pm, 2.0, 0.05, method="dense")[0]
    y_krylov, J, _, res = shoot(pm, 2.0, 0.05, method="krylov")
    assert res <= 1e-10 and isinstance(J, krylov.Monodromy)
    assert np.abs(y_krylov - y_dense).max() <= 1e-8 * (1 + np.abs(y_dense).max())
