"""M⁻¹ for the time stepping: the one banded Cholesky solve, and the factors it uses.

The consistent mass M (`Membrane.mass`) couples no r to z, so it splits into two field
blocks, z at the even and r at the odd entries of the state vector, each banded with p
super-diagonals.  `mass_solve` applies M⁻¹ block by block: by a dense product with the
inverse of a small block (at most `DENSE_MASS_LIMIT` rows: SIMD-friendly, faster than two
triangular sweeps there), else by `cho_solve` on its banded Cholesky factor, so the cost
stays linear in the unknowns.  The implicit kick of damped velocity Verlet solves with
M + ½dt C (`damped_factor`) by the same `cho_solve`.
"""

from __future__ import annotations

from collections import namedtuple

import numba as nb
import numpy as np
from scipy.linalg import lapack

from ..errors import NumericalError

#: Field blocks of at most this many nodes apply M⁻¹ as a dense product; larger ones use
#: their banded Cholesky factors.
DENSE_MASS_LIMIT = 48

#: M⁻¹ by field: z, dz for the z block and r, dr for the r block are either the dense
#: inverses (`dense`; dz, dr unused) or the transposed banded Cholesky factors with the
#: reciprocals of their diagonals (`cho_solve`), of u = p super-diagonals.
MassInverse = namedtuple("MassInverse", ["z", "dz", "r", "dr", "u", "dense"])


@nb.njit(cache=True, inline="always")
def cho_solve(Ut, inv_diag, u, b, y, start, stride, tmp):
    """Solve A y_s = b_s for the entries start, start + stride, … of b and y.

    A = UᵀU with U upper banded (u super-diagonals), stored transposed,
    Ut[j, u + i − j] = U[i, j], and the reciprocals of its diagonal in `inv_diag`
    (`cholesky_factor`).  `tmp` holds at least n values.
    """
    n = Ut.shape[0]
    for j in range(n):  # Uᵀ w = b
        s = b[start + stride * j]
        for i in range(max(0, j - u), j):
            s -= Ut[j, u + i - j] * tmp[i]
        tmp[j] = s * inv_diag[j]
    for i in range(n - 1, -1, -1):  # U y = w
        s = tmp[i]
        for j in range(i + 1, min(n, i + u + 1)):
            s -= Ut[j, u + i - j] * tmp[j]
        tmp[i] = s * inv_diag[i]
        y[start + stride * i] = tmp[i]


@nb.njit(cache=True, inline="always")
def _dense_solve_field(Minv, b, y, start, tmp):
    """y_f = M_ff⁻¹ b_f by a dense product with the inverse, f the entries start::2."""
    n = Minv.shape[0]
    for j in range(n):
        tmp[j] = b[start + 2 * j]
    for i in range(n):
        s = 0.0
        for j in range(n):
            s += Minv[i, j] * tmp[j]
        y[start + 2 * i] = s


@nb.njit(cache=True, inline="always")
def mass_solve(mass, b, y, tmp):
    """y = M⁻¹ b (z dofs at even, r dofs at odd indices), `mass` a `MassInverse`."""
    if mass.dense:
        _dense_solve_field(mass.z, b, y, 0, tmp)
        _dense_solve_field(mass.r, b, y, 1, tmp)
    else:
        cho_solve(mass.z, mass.dz, mass.u, b, y, 0, 2, tmp)
        cho_solve(mass.r, mass.dr, mass.u, b, y, 1, 2, tmp)


def cholesky_factor(upper: np.ndarray, message: str):
    """(Ut, 1/diag) of A = UᵀU for `cho_solve`, from A's upper band (LAPACK form
    ``upper[u + i − j, j] = A[i, j]``, u + 1 rows); NumericalError(`message`) if A is not
    positive definite."""
    U, info = lapack.dpbtrf(np.ascontiguousarray(upper), lower=0)
    if info != 0:
        raise NumericalError(message)
    u, n = U.shape[0] - 1, U.shape[1]
    Ut = np.zeros((n, u + 1))  # Ut[j, u + i - j] = U[i, j]
    for j in range(n):
        for i in range(max(0, j - u), j + 1):
            Ut[j, u + i - j] = U[u + i - j, j]
    return Ut, 1.0 / U[u]


def _field_block(band: np.ndarray, u: int, start: int) -> np.ndarray:
    """The dense block A[start::2, start::2] of a band matrix A (u sub-diagonals)."""
    idx = np.arange(start, band.shape[1], 2)
    i, j = np.meshgrid(idx, idx, indexing="ij")
    inside = np.abs(i - j) <= u
    B = np.zeros(i.shape)
    B[inside] = band[(u + i - j)[inside], j[inside]]
    return B


def mass_inverse(membrane) -> MassInverse:
    """M⁻¹ of `membrane` by field block: dense inverses when a block has at most
    `DENSE_MASS_LIMIT` rows, else banded Cholesky factors."""
    M = membrane.mass()
    p = membrane.order
    dense = (membrane.n_dof + 1) // 2 <= DENSE_MASS_LIMIT
    out = []
    for start in (0, 1):
        B = _field_block(M, membrane.bandwidth, start)
        if dense:
            out += [np.ascontiguousarray(np.linalg.inv(B)), np.ones(B.shape[0])]
            continue
        ab = np.zeros((p + 1, B.shape[0]))
        for d in range(p + 1):
            ab[p - d, d:] = np.diagonal(B, d)
        out += cholesky_factor(ab, "mass matrix is not positive definite")
    return MassInverse(*out, p, dense)


@nb.njit(cache=True, inline="always")
def start_acceleration(mass, damping, f, v, a, rhs, tmp):
    """a = −M⁻¹(f + C v), the acceleration consistent with the damped kick (C v = 0 at rest
    or without damping, when a = −M⁻¹f); `rhs` and `tmp` are scratch."""
    n = v.size
    moving = False
    for i in range(n):
        moving = moving or v[i] != 0.0
    if damping.damped and moving:
        C = damping.C
        u = damping.u
        for i in range(n):
            acc = 0.0
            for j in range(max(0, i - u), min(n, i + u + 1)):
                acc += C[u + i - j, j] * v[j]
            rhs[i] = f[i] + acc
        mass_solve(mass, rhs, a, tmp)
    else:
        mass_solve(mass, f, a, tmp)
    for i in range(n):
        a[i] = -a[i]
