"""The lowest eigenpairs of K x = λ M x for symmetric band matrices, compiled (numba).

Shift-invert Lanczos in the M inner product with full reorthogonalisation: the shift σ
lies below the whole spectrum (K − σM positive definite, checked by its banded Cholesky
factorisation), so the largest eigenvalues θ = 1/(λ − σ) of (K − σM)⁻¹M are the lowest λ,
even when K is indefinite (an unstable state).  Each step costs one banded solve and one
band product, O(n·u), plus the reorthogonalisation, O(n·m) for m steps: the cost is linear
in the number of unknowns n for a fixed number of wanted pairs.

A single-vector Krylov method can miss a copy of an exactly repeated eigenvalue, so every
answer is checked by a Sturm count (Sylvester's law of inertia): the number of negative
pivots of the LDLᵀ factorisation of K − μM, with μ between the k-th and the next Ritz
value, must be k.  A failed count, a failed convergence or a breakdown returns ok = False
and the caller uses the dense solver.  No physics here.
"""

from __future__ import annotations

import numba as nb
import numpy as np

#: The Sturm count is taken at λ_k + STURM_OFFSET·(|λ_k| + |σ|): far above the error of a
#: converged λ_k (≈ 1e-13 relative), far below any gap the answer depends on.
STURM_OFFSET = 1e-7
#: At most this many Lanczos steps per wanted pair (plus 100): shift-invert below the
#: spectrum converges in about 2–3 per pair; the cap bounds memory for large meshes.
MAX_STEPS_PER_PAIR = 10
#: Residual bound |β s_m| ≤ RESIDUAL_TOL·θ of a converged Ritz pair: the eigenvalue error
#: is of order RESIDUAL_TOL²/(relative gap), ≈ 1e-14 for gaps of 1e-2 (measured on the
#: paper's §4 case, n ≤ 8: ≤ 9e-14 from the Rayleigh quotients of the vectors in extended
#: precision; the dense solver is off by up to 7e-13), the mode shape's of order 1e-8/gap.
RESIDUAL_TOL = 1e-8
#: β below this fraction of α: the Krylov space is invariant (exact eigenpairs found).
BREAKDOWN = 1e-14


@nb.njit(cache=True)
def lower_rows(A, u, shift, B):
    """T[j, d] = (A − shift·B)[j + d, j], d = 0…u: the lower band by rows (contiguous in d).

    A, B are symmetric in full band form ``A[u + i - j, j]``.
    """
    n = A.shape[1]
    T = np.zeros((n, u + 1))
    for j in range(n):
        for d in range(min(u, n - 1 - j) + 1):
            T[j, d] = A[u + d, j] - shift * B[u + d, j]
    return T


@nb.njit(cache=True)
def band_cholesky(T, u):
    """In place: T (from `lower_rows`) becomes L with L Lᵀ = the matrix, ``T[j, d] = L[j+d, j]``.

    False if the matrix is not positive definite.
    """
    n = T.shape[0]
    for j in range(n):
        d0 = T[j, 0]
        if not d0 > 0.0:
            return False
        d0 = np.sqrt(d0)
        T[j, 0] = d0
        top = min(u, n - 1 - j)
        for d in range(1, top + 1):
            T[j, d] /= d0
        for d1 in range(1, top + 1):
            l1 = T[j, d1]
            i = j + d1
            for d2 in range(d1, top + 1):
                T[i, d2 - d1] -= T[j, d2] * l1
    return True


@nb.njit(cache=True)
def cholesky_solve(T, u, x):
    """x ← (L Lᵀ)⁻¹ x in place, L from `band_cholesky`."""
    n = x.size
    for j in range(n):
        xj = x[j] / T[j, 0]
        x[j] = xj
        for d in range(1, min(u, n - 1 - j) + 1):
            x[j + d] -= T[j, d] * xj
    for j in range(n - 1, -1, -1):
        s = x[j]
        for d in range(1, min(u, n - 1 - j) + 1):
            s -= T[j, d] * x[j + d]
        x[j] = s / T[j, 0]


@nb.njit(cache=True)
def negative_pivots(A, u, shift, B):
    """Number of eigenvalues of (A, B) below `shift`: negative pivots of LDLᵀ of A − shift·B.

    Banded LDLᵀ without pivoting (the Sturm-sequence check of finite-element eigen
    solvers); −1 if a pivot is zero or not finite (the count is then unknown).
    """
    T = lower_rows(A, u, shift, B)
    n = T.shape[0]
    count = 0
    for j in range(n):
        d0 = T[j, 0]
        if not (np.isfinite(d0) and d0 != 0.0):
            return -1
        if d0 < 0.0:
            count += 1
        top = min(u, n - 1 - j)
        for d1 in range(1, top + 1):
            l1 = T[j, d1] / d0  # L[j + d1, j]
            i = j + d1
            for d2 in range(d1, top + 1):
                T[i, d2 - d1] -= T[j, d2] * l1
    return count


@nb.njit(cache=True)
def symmetric_product(T, u, x, y):
    """y = A x for A symmetric, given by its lower band by rows T (`lower_rows`)."""
    n = x.size
    for i in range(n):
        y[i] = 0.0
    for j in range(n):
        xj = x[j]
        s = T[j, 0] * xj
        for d in range(1, min(u, n - 1 - j) + 1):
            t = T[j, d]
            y[j + d] += t * xj
            s += t * x[j + d]
        y[j] += s


@nb.njit(cache=True)
def band_nonzeros(T, u):
    """The nonzero entries of a lower band by rows T (`lower_rows`), column by column:
    (start, offset, value), entries start[j] … start[j + 1] − 1 of column j being
    T[j, offset] = value.  A mass matrix couples each field to itself only, so most of
    its band is zero (two thirds for three interleaved fields)."""
    n = T.shape[0]
    start = np.zeros(n + 1, np.int64)
    for j in range(n):
        c = 0
        for d in range(min(u, n - 1 - j) + 1):
            if T[j, d] != 0.0:
                c += 1
        start[j + 1] = start[j] + c
    offset = np.empty(start[n], np.int64)
    value = np.empty(start[n])
    for j in range(n):
        c = start[j]
        for d in range(min(u, n - 1 - j) + 1):
            if T[j, d] != 0.0:
                offset[c] = d
                value[c] = T[j, d]
                c += 1
    return start, offset, value


@nb.njit(cache=True)
def sparse_symmetric_product(start, offset, value, x, y):
    """y = A x for A symmetric, given by the nonzeros of its lower band (`band_nonzeros`).

    The same sums as `symmetric_product` without the exact zeros (which add nothing)."""
    n = x.size
    for i in range(n):
        y[i] = 0.0
    for j in range(n):
        xj = x[j]
        s = 0.0
        for c in range(start[j], start[j + 1]):
            d = offset[c]
            t = value[c]
            if d == 0:
                s += t * xj
            else:
                y[j + d] += t * xj
                s += t * x[j + d]
        y[j] += s


@nb.njit(cache=True, fastmath={"reassoc", "contract"})
def _orthogonalise(Q, P, m, w):
    """w ← w − Qᵀ(P w) over the first m rows (P = Q M), modified Gram–Schmidt; returns the
    M-norm² of the part removed, |c|² (M-orthonormal rows).  The dot products may be
    reassociated (SIMD): a change of round-off only, ≈ 1e-16 of each coefficient."""
    n = w.size
    total = 0.0
    for i in range(m):
        c = 0.0
        for t in range(n):
            c += P[i, t] * w[t]
        total += c * c
        for t in range(n):
            w[t] -= c * Q[i, t]
    return total


@nb.njit(cache=True)
def lanczos_steps(L, Ms, u, Q, P, alpha, beta, j0, j1):
    """Lanczos steps j0 … j1 − 1 of (K − σM)⁻¹M in the M inner product, in place.

    L is the Cholesky factor of K − σM (`band_cholesky`), Ms = (start, offset, value) the
    nonzeros of M's lower band (`band_nonzeros`);
    rows 0 … j0 of Q (P = Q M) hold the M-orthonormal Lanczos vectors so far, alpha and
    beta the tridiagonal matrix (beta[j] couples rows j − 1 and j).  Returns the number of
    vectors reached; fewer than j1 when an invariant subspace is found (β ≈ 0).
    """
    n = Q.shape[1]
    w = np.empty(n)
    z = np.empty(n)
    for j in range(j0, j1):
        w[:] = P[j]
        cholesky_solve(L, u, w)
        alpha[j] = np.dot(P[j], w)
        # full reorthogonalisation in the M inner product (Qᵀ M w = P w), repeated once
        # when it removed most of w (the "twice is enough" criterion of Daniel et al.)
        removed = _orthogonalise(Q, P, j + 1, w)
        sparse_symmetric_product(Ms[0], Ms[1], Ms[2], w, z)
        b2 = np.dot(w, z)
        if b2 < removed:  # ‖w‖ fell below 1/√2 of its value before
            _orthogonalise(Q, P, j + 1, w)
            sparse_symmetric_product(Ms[0], Ms[1], Ms[2], w, z)
            b2 = np.dot(w, z)
        b = np.sqrt(b2) if b2 > 0.0 else 0.0
        beta[j + 1] = b
        if not b > BREAKDOWN * abs(alpha[j]):
            return j + 1
        if j + 1 < Q.shape[0]:
            Q[j + 1] = w / b
            P[j + 1] = z / b
    return j1


def lowest_pairs(K, M, u, k, sigma, tol=RESIDUAL_TOL, factor=None):
    """The k lowest eigenpairs of K x = λ M x: (ok, values, vectors as columns, steps).

    K, M are symmetric band matrices in full band form (M positive definite).  `sigma`
    must lie below the spectrum (K − σM positive definite; ok = False otherwise).
    Converged when the residual bound |β_{m+1} s_m| of each wanted Ritz pair is below
    `tol`·θ (the eigenvalue error is then of order tol²/gap relative), then checked by the
    Sturm count; the vectors are M-orthonormal.  ok = False asks for the dense solver.
    `factor`, if given, is the Cholesky factor of K − σM already computed by the caller
    (`band_cholesky` of `lower_rows(K, u, sigma, M)`), which is then not computed again.
    """
    from scipy.linalg import eigh_tridiagonal

    n = K.shape[1]
    k = int(k)
    fail = (False, np.zeros(k), np.zeros((n, k)), 0)
    if k > n:
        return fail
    if factor is None:
        L = lower_rows(K, u, sigma, M)
        if not band_cholesky(L, u):
            return fail
    else:
        L = factor
    Ms = band_nonzeros(lower_rows(M, u, 0.0, M), u)
    mmax = min(n, MAX_STEPS_PER_PAIR * k + 100)
    Q = np.zeros((mmax + 1, n))
    P = np.zeros((mmax + 1, n))
    alpha = np.zeros(mmax + 1)
    beta = np.zeros(mmax + 2)
    w = 1.0 + 0.5 * np.sin(1.7 * np.arange(n) + 0.3)  # weight in every mode, deterministic
    z = np.empty(n)
    sparse_symmetric_product(*Ms, w, z)
    nrm = np.sqrt(w @ z)
    Q[0], P[0] = w / nrm, z / nrm
    m, target = 0, min(mmax, 2 * k + 15)
    while True:
        reached = lanczos_steps(L, Ms, u, Q, P, alpha, beta, m, target)
        m = reached
        if m < k:
            return fail
        theta, S = eigh_tridiagonal(alpha[:m], beta[1:m])
        b = beta[m]
        top = np.arange(m - 1, m - 1 - k, -1)  # the k largest θ, largest first
        bound = np.abs(b * S[m - 1, top])
        if np.all(bound <= tol * np.abs(theta[top])) or b <= BREAKDOWN * abs(alpha[m - 1]):
            break
        if m >= mmax:
            return fail
        target = min(mmax, m + 5)
    vals = sigma + 1.0 / theta[top]
    vecs = Q[:m].T @ S[:, top]
    # the Sturm count just above the k-th value: 1e-7 of the scale is far above its error,
    # and far below any gap the answer depends on (half-way if the next Ritz value is nearer)
    mu = vals[-1] + STURM_OFFSET * (abs(vals[-1]) + abs(sigma))
    if m > k:
        mu = min(mu, 0.5 * (vals[-1] + sigma + 1.0 / theta[m - 1 - k]))
    ok = negative_pivots(K, u, mu, M) == k
    return ok, vals, vecs, m
