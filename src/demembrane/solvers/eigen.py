"""Lowest eigenpairs of K x = ω² M x for symmetric band matrices.

Shift-invert Lanczos (ARPACK through `scipy.sparse.linalg.eigsh`) with the
banded LU of K − σM, so the cost grows linearly with the number of unknowns.
The shift σ is moved below the whole spectrum first (K − σM positive
definite, by banded Cholesky), so the k eigenvalues nearest σ are the k
lowest even when K is indefinite (an unstable state, ω² < 0).  Small
problems, and any case ARPACK cannot converge, use the dense generalised
solver (LAPACK through `scipy.linalg.eigh`).  No physics here.
"""

from __future__ import annotations

import numpy as np

from ..errors import NumericalError
from ..materials.point import compiled_kernels
from . import banded

#: Below this many unknowns the dense solver is used outright (exact, fast).
DENSE_SIZE = 40
#: Largest problem the dense solver takes as a fallback (O(n³) time, O(n²) memory).
DENSE_FALLBACK_SIZE = 3000


def signed_sqrt(w2):
    """ω = sign(ω²)·√|ω²|: the project's signed frequency (negative when ω² < 0, unstable).

    −0.0 is returned as 0.0, so a zero frequency never prints as "-0".
    """
    w2 = np.asarray(w2, float)
    return np.sign(w2) * np.sqrt(np.abs(w2)) + 0.0


def band_matvec(band, u):
    """A callable x -> A x for a band matrix (BLAS)."""
    return lambda x: banded.matvec(band, u, np.ascontiguousarray(x, dtype=float).ravel())


def lowest_eigenpairs(K, M, u, k, sigma=-1.0, tol=1e-13):
    """The k lowest eigenvalues and M-orthonormal eigenvectors.

    Parameters
    ----------
    K, M : band matrices (2u + 1, n), symmetric; M positive definite.
    k : number of eigenpairs (clipped to n − 1).
    sigma : first shift tried; it is moved down (σ → 4σ − 1) until K − σM
        is positive definite, i.e. below every eigenvalue.

    Within `vectorised_kernels` (a one-off command) the dense solver by NumPy alone, its
    eigenvalues the Rayleigh quotients of its vectors, up to `DENSE_FALLBACK_SIZE` unknowns.

    Returns
    -------
    (values ascending, vectors as columns)

    Raises
    ------
    NumericalError
        K or M has non-finite entries, M is not positive definite, or the
        problem is too large for the dense fallback after ARPACK failed.
    """
    K = np.asarray(K, float)
    M = np.asarray(M, float)
    n = K.shape[1]
    k = max(1, min(int(k), n - 1))
    # LAPACK prints to stderr (and ARPACK fails obscurely) on NaN or inf: refuse them here
    if not (np.all(np.isfinite(K)) and np.all(np.isfinite(M))):
        raise NumericalError(
            "the stiffness or mass matrix has non-finite entries (the state is outside the "
            "material's domain or the solution diverged)"
        )
    if not compiled_kernels() and n <= DENSE_FALLBACK_SIZE:  # a one-off: NumPy alone
        _, vecs = _dense_numpy(K, M, u, k)
        return rayleigh_quotients(K, M, u, vecs), vecs
    if not banded.is_positive_definite(M, u):
        raise NumericalError("the mass matrix is not positive definite")
    if n <= DENSE_SIZE:
        return _dense(K, M, u, k)
    from scipy.sparse.linalg import ArpackError

    sigma = _shift_below_spectrum(K, M, u, float(sigma))
    try:
        return _shift_invert(K, M, u, k, sigma, tol)
    except (ArpackError, np.linalg.LinAlgError):
        # a highly degenerate cluster at the shift (e.g. a flat membrane that has just
        # lost tension: every transverse ω² = 0) can defeat Lanczos; dense is exact
        if n > DENSE_FALLBACK_SIZE:
            raise NumericalError(
                f"the eigen-solver (shift-invert Lanczos) did not converge for {n} unknowns, "
                f"too many for the dense fallback (at most {DENSE_FALLBACK_SIZE}); "
                "use a coarser mesh"
            ) from None
        return _dense(K, M, u, k)


def lowest_eigenpairs_compiled(K, M, u, k):
    """The k lowest eigenpairs (values ascending, M-orthonormal vectors as columns).

    Compiled shift-invert Lanczos with a Sturm-count check (`solvers.lanczos`), O(n) per
    call; the dense solver where the check fails (a repeated eigenvalue, no convergence),
    and within `vectorised_kernels` (no compilation, no SciPy) up to `DENSE_FALLBACK_SIZE`
    unknowns, its eigenvalues the Rayleigh quotients of its vectors.
    Same arguments and errors as `lowest_eigenpairs`; k is clipped to n.
    """
    K = np.asarray(K, float)
    M = np.asarray(M, float)
    n = K.shape[1]
    k = max(1, min(int(k), n))
    if not (np.all(np.isfinite(K)) and np.all(np.isfinite(M))):
        raise NumericalError(
            "the stiffness or mass matrix has non-finite entries (the state is outside the "
            "material's domain or the solution diverged)"
        )
    if not compiled_kernels() and n <= DENSE_FALLBACK_SIZE:
        _, vecs = _dense_numpy(K, M, u, k)
        return rayleigh_quotients(K, M, u, vecs), vecs
    from . import lanczos

    if not lanczos.band_cholesky(lanczos.lower_rows(M, u, 0.0, M), u):
        raise NumericalError("the mass matrix is not positive definite")
    sigma = -1e-3
    for _ in range(200):  # a shift below the spectrum: K − σM positive definite
        factor = lanczos.lower_rows(K, u, sigma, M)
        if lanczos.band_cholesky(factor, u):
            break
        sigma = 4.0 * sigma - 1.0
    else:
        raise NumericalError("no shift below the spectrum found (the eigenvalues are unbounded)")
    ok, vals, vecs, _ = lanczos.lowest_pairs(K, M, u, k, sigma, factor=factor)
    if ok:
        return vals, vecs
    if n > DENSE_FALLBACK_SIZE:
        raise NumericalError(
            f"the eigen-solver (compiled Lanczos) did not converge or failed its Sturm check "
            f"for {n} unknowns, too many for the dense fallback (at most "
            f"{DENSE_FALLBACK_SIZE}); use a coarser mesh"
        )
    return _dense(K, M, u, k)


def rayleigh_quotients(K, M, u, vecs):
    """vᵀKv / vᵀMv of each column v of `vecs`, from the band matrices themselves.

    The dense solver's eigenvalues carry the round-off of its reduction to standard form
    (up to 7e-13 relative on the paper's §4 case); the quotient of its vectors, whose error
    enters squared, is as accurate as the compiled Lanczos' (≈ 1e-14).
    """
    Kv = banded.to_dense(K, u) @ vecs
    Mv = banded.to_dense(M, u) @ vecs
    return np.einsum("ij,ij->j", vecs, Kv) / np.einsum("ij,ij->j", vecs, Mv)


def _dense_numpy(K, M, u, k):
    """The k lowest pairs of K x = λ M x by NumPy alone: M = L Lᵀ, the eigenpairs of
    L⁻¹ K L⁻ᵀ, x = L⁻ᵀ y (M-orthonormal); NumericalError if M is not positive definite."""
    try:
        L = np.linalg.cholesky(banded.to_dense(M, u))
    except np.linalg.LinAlgError:
        raise NumericalError("the mass matrix is not positive definite") from None
    A = np.linalg.solve(L, np.linalg.solve(L, banded.to_dense(K, u)).T)
    w, Y = np.linalg.eigh(0.5 * (A + A.T))
    return w[:k], np.linalg.solve(L.T, Y[:, :k])


def _shift_below_spectrum(K, M, u, sigma):
    """A shift σ ≤ `sigma` with K − σM positive definite (below every eigenvalue)."""
    sigma = min(sigma, -1e-3)
    for _ in range(200):
        if banded.is_positive_definite(K - sigma * M, u):
            return sigma
        sigma = 4.0 * sigma - 1.0
    raise NumericalError("no shift below the spectrum found (the eigenvalues are unbounded)")


def _dense(K, M, u, k):
    from scipy.linalg import LinAlgError, eigh

    try:
        vals, vecs = eigh(banded.to_dense(K, u), banded.to_dense(M, u), subset_by_index=[0, k - 1])
    except (LinAlgError, ValueError) as exc:
        raise NumericalError(f"the dense eigen-solver failed ({exc})") from None
    return vals, vecs


def _shift_invert(K, M, u, k, sigma, tol):
    from scipy.sparse.linalg import LinearOperator, eigsh

    n = K.shape[1]
    lu = banded.BandLU(K - sigma * M, u)
    op = LinearOperator((n, n), matvec=lu.solve, dtype=float)
    Mop = LinearOperator((n, n), matvec=band_matvec(M, u), dtype=float)
    Kop = LinearOperator((n, n), matvec=band_matvec(K, u), dtype=float)
    ncv = min(n, max(2 * k + 1, 20))
    v0 = np.ones(n)
    vals, vecs = eigsh(
        Kop, k=k, M=Mop, sigma=sigma, OPinv=op, ncv=ncv, tol=tol, v0=v0, maxiter=100 + 20 * k
    )
    order = np.argsort(vals)
    return vals[order], vecs[:, order]
