"""The NumPy static loops (`vectorised_kernels`) agree with the compiled ones to round-off:
point kernels, energy, residual, tangent, mass, harmonic stiffness and mass, the spectrum."""

import numpy as np
import pytest

import demembrane as dm
from demembrane.materials import kernels, laws
from demembrane.materials.point import compiled_kernels, vectorised_kernels
from demembrane.membrane.harmonics import families, harmonic_system, layout

MATERIALS = [
    dm.neo_hookean(),
    dm.gent(20.0),
    dm.arruda_boyce(4.0),
    dm.mooney_rivlin(0.2),
]


def close(a, b, rel):
    """max |a − b| within `rel` of max |b|."""
    return np.max(np.abs(a - b)) <= rel * max(np.max(np.abs(b)), 1e-300)


@pytest.mark.parametrize("mat", MATERIALS, ids=lambda m: m.name)
def test_point_kernel(mat):
    rng = np.random.default_rng(0)
    a = rng.uniform(0.3, 4.0, 500)
    b = rng.uniform(0.3, 4.0, 500)
    a[:4] = [-1.0, 0.0, np.nan, np.inf]  # outside the domain: (inf, NaN, …)
    compiled = np.empty((a.size, 6))
    kernels.hat_points(mat.kernel.law, a, b, 0.3, compiled)
    vector = laws.hat_points(mat.kernel.law, a, b, 0.3)
    assert np.array_equal(np.isfinite(vector), np.isfinite(compiled))
    assert np.array_equal(np.isinf(vector), np.isinf(compiled))
    ok = np.isfinite(compiled)
    assert np.allclose(vector[ok], compiled[ok], rtol=1e-13, atol=0)


def test_switch_nests():
    assert compiled_kernels()
    with vectorised_kernels():
        assert not compiled_kernels()
        with vectorised_kernels():
            assert not compiled_kernels()
        assert not compiled_kernels()
    assert compiled_kernels()


@pytest.mark.parametrize("mat", MATERIALS[:2], ids=lambda m: m.name)
def test_membrane_loops(mat):
    m = dm.Membrane(3.0, material=mat, electrode_mass=0.3)
    eq = dm.solve_equilibrium(m, 0.1, 0.1)
    res, tan = m.residual_and_tangent(eq.x, 0.1, 0.1)
    mass, energy = m.mass(), m.energy(eq.x, 0.1, 0.1)
    with vectorised_kernels():
        res2, tan2 = m.residual_and_tangent(eq.x, 0.1, 0.1)
        mass2, energy2 = m.mass(), m.energy(eq.x, 0.1, 0.1)
        eq2 = dm.solve_equilibrium(m, 0.1, 0.1)
    assert np.max(np.abs(res2 - res)) < 1e-11
    assert close(tan2, tan, 1e-12) and close(mass2, mass, 1e-14)
    assert energy2 == pytest.approx(energy, rel=1e-14)
    assert np.max(np.abs(eq2.x - eq.x)) < 1e-12


@pytest.mark.parametrize("mat", MATERIALS[:2], ids=lambda m: m.name)
def test_harmonic_loops_and_spectrum(mat):
    m = dm.Membrane(3.0, material=mat, electrode_mass=0.3)
    eq = dm.solve_equilibrium(m, 0.1, 0.1)
    g = m.gauss_state(eq.x, 0.1)
    for n in range(4):
        for fam in families(n):
            lay = layout(m, n, fam)
            K, M = harmonic_system(m, g, 0.1, lay)
            with vectorised_kernels():
                K2, M2 = harmonic_system(m, g, 0.1, lay)
            assert close(K2, K, 1e-14) and close(M2, M, 1e-14)
    sp = dm.mode_spectrum(eq, harmonics="0:8", count=10)
    with vectorised_kernels():
        sp2 = dm.mode_spectrum(eq, harmonics="0:8", count=10)
    assert np.allclose(sp2.omega, sp.omega, rtol=1e-11, atol=0)
    assert list(sp2.kind) == list(sp.kind) and list(sp2.harmonic) == list(sp.harmonic)
    assert np.max(np.abs(sp2.surface_shares - sp.surface_shares)) < 1e-9


def test_banded_solvers_without_scipy():
    """`banded.solve` and `is_positive_definite` by NumPy's dense LAPACK agree with SciPy's
    banded ones; the dense eigenpairs (Rayleigh quotients) with the compiled Lanczos."""
    from demembrane.solvers import banded
    from demembrane.solvers.eigen import lowest_eigenpairs_compiled

    m = dm.Membrane(3.0)
    eq = dm.solve_equilibrium(m, 0.1, 0.1)
    _, K = m.residual_and_tangent(eq.x, 0.1, 0.1)
    M, u = m.mass(), m.bandwidth
    rhs = np.arange(m.n_dof, dtype=float)
    y = banded.solve(K, u, rhs)
    vals, _ = lowest_eigenpairs_compiled(K, M, u, 7)
    with vectorised_kernels():
        assert np.allclose(banded.solve(K, u, rhs), y, rtol=1e-12, atol=1e-12 * np.abs(y).max())
        assert banded.is_positive_definite(K, u) and banded.is_positive_definite(M, u)
        assert not banded.is_positive_definite(K - 10.0 * vals[0] * M, u)
        vals2, vecs2 = lowest_eigenpairs_compiled(K, M, u, 7)
    assert np.allclose(vals2, vals, rtol=1e-12, atol=0)
    assert np.allclose(vecs2.T @ banded.to_dense(M, u) @ vecs2, np.eye(7), atol=1e-12)


def test_natural_modes_without_scipy():
    """The paper's r–z modes by NumPy's dense solver (Rayleigh quotients) as by ARPACK."""
    eq = dm.solve_equilibrium(dm.Membrane(3.0), 0.1, 0.1)
    md = dm.natural_modes(eq, count=7)
    with vectorised_kernels():
        md2 = dm.natural_modes(eq, count=7)
    assert np.allclose(md2.omega, md.omega, rtol=1e-12, atol=0)
    assert list(md2.kind) == list(md.kind)
    assert np.max(np.abs(md2.z_hat - md.z_hat)) < 1e-10
