"""The compiled shift-invert Lanczos solver (solvers/lanczos.py) and its dense fallback."""

import numpy as np
import pytest
from scipy.linalg import eigh

from demembrane.solvers import banded, lanczos
from demembrane.solvers.eigen import lowest_eigenpairs_compiled


def band(A, u):
    n = len(A)
    out = np.zeros((2 * u + 1, n))
    for j in range(n):
        for i in range(max(0, j - u), min(n, j + u + 1)):
            out[u + i - j, j] = A[i, j]
    return out


def random_pair(n, u, seed, shift=0.0):
    """A symmetric band K (indefinite when `shift` < 0) and a positive definite band M."""
    rng = np.random.default_rng(seed)
    K = np.zeros((n, n))
    M = np.zeros((n, n))
    for d in range(u + 1):
        k, m = rng.standard_normal(n - d), 0.1 * rng.standard_normal(n - d)
        K += np.diag(k, d) + (np.diag(k, -d) if d else 0)
        M += np.diag(m, d) + (np.diag(m, -d) if d else 0)
    K += np.diag(np.arange(n, dtype=float) ** 2 + shift)
    M += 2 * u * np.eye(n)
    return K, M


@pytest.mark.parametrize("k", [1, 5, 29, 30])  # 30 = every eigenpair of the 30 × 30 problem
@pytest.mark.parametrize("shift", [0.0, -40.0])  # -40: indefinite K, negative eigenvalues
def test_lowest_pairs_match_the_dense_solver(k, shift):
    K, M = random_pair(30, 3, seed=k, shift=shift)
    vals, vecs = lowest_eigenpairs_compiled(band(K, 3), band(M, 3), 3, k)
    ref = eigh(K, M, eigvals_only=True)[:k]
    # both are backward stable: agreement to a few ulps of the spectrum's scale (~900)
    np.testing.assert_allclose(vals, ref, rtol=1e-11, atol=1e-11 * np.abs(ref).max())
    np.testing.assert_allclose(vecs.T @ M @ vecs, np.eye(k), atol=1e-10)  # M-orthonormal
    # converged when the residual bound is 1e-8 of θ = 1/(λ − σ) (lanczos.RESIDUAL_TOL), so
    # ‖K y − λ M y‖ is about 1e-8 of ‖K‖ (diagonal up to n² ≈ 900); allow 10×
    np.testing.assert_allclose(K @ vecs, M @ vecs * vals, atol=1e-7 * np.abs(K).max())


def test_a_repeated_eigenvalue_is_caught_by_the_sturm_count():
    # K = diag(1, 1, 2, 3, …), M = I: a single-vector Krylov space holds one vector of the
    # double eigenvalue 1, so Lanczos alone would return 1, 2, 3 and miss a copy
    n, u = 20, 2
    d = np.r_[1.0, 1.0, np.arange(2.0, n)]
    K, M = band(np.diag(d), u), band(np.eye(n), u)
    sigma = -1.0
    ok, vals, _, _ = lanczos.lowest_pairs(K, M, u, 3, sigma)
    if ok:  # rounding may have found both copies; then the answer must be the true one
        np.testing.assert_allclose(vals, [1.0, 1.0, 2.0], rtol=1e-12)
    assert lanczos.negative_pivots(K, u, 1.5, M) == 2
    got, _ = lowest_eigenpairs_compiled(K, M, u, 3)  # the checked path: dense on a failed count
    np.testing.assert_allclose(got, [1.0, 1.0, 2.0], rtol=1e-12)


def test_negative_pivots_count_the_eigenvalues_below_the_shift():
    K, M = random_pair(25, 4, seed=3, shift=-30.0)
    ref = eigh(K, M, eigvals_only=True)
    for mu in [-50.0, -5.0, 0.5, 17.0, 300.0]:
        assert lanczos.negative_pivots(band(K, 4), 4, mu, band(M, 4)) == np.sum(ref < mu)


def test_band_cholesky_solves_and_refuses_an_indefinite_matrix():
    K, M = random_pair(20, 3, seed=1)
    T = lanczos.lower_rows(band(K, 3), 3, -1.0, band(M, 3))
    assert lanczos.band_cholesky(T, 3)
    x = np.arange(20.0)
    y = x.copy()
    lanczos.cholesky_solve(T, 3, y)
    np.testing.assert_allclose((K + M) @ y, x, rtol=1e-10, atol=1e-10)
    bad = lanczos.lower_rows(band(K, 3), 3, 1e3, band(M, 3))
    assert not lanczos.band_cholesky(bad, 3)
    assert banded.is_positive_definite(band(K + M, 3), 3)
