"""Banded linear algebra (LAPACK) for symmetric matrices stored in full band form.

A matrix with u sub- and super-diagonals is stored as ``band[u + i - j, j]``,
shape (2u + 1, n), the layout of `scipy.linalg.solve_banded`.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import blas, lapack, solve_banded


def solve(band: np.ndarray, u: int, rhs: np.ndarray) -> np.ndarray:
    """Solve K y = rhs by banded LU with partial pivoting (O(n u²))."""
    return solve_banded((u, u), band, rhs, check_finite=False)


def is_positive_definite(band: np.ndarray, u: int) -> bool:
    """True if the symmetric band matrix is positive definite (banded Cholesky)."""
    _, info = lapack.dpbtrf(band[: u + 1], lower=0)
    return info == 0


class BandLU:
    """LU factors of a band matrix, reused for many right-hand sides."""

    def __init__(self, band: np.ndarray, u: int):
        n = band.shape[1]
        ab = np.zeros((3 * u + 1, n))
        ab[u:] = band
        self.u = u
        self.lu, self.piv, info = lapack.dgbtrf(ab, u, u)
        if info > 0:
            raise np.linalg.LinAlgError("singular band matrix")

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        y, info = lapack.dgbtrs(self.lu, self.u, self.u, rhs, self.piv)
        return y


def to_dense(band: np.ndarray, u: int) -> np.ndarray:
    """Dense copy of a band matrix (for tests and small problems)."""
    n = band.shape[1]
    A = np.zeros((n, n))
    for d in range(-u, u + 1):
        i = np.arange(max(0, -d), min(n, n - d))
        A[i, i + d] = band[u - d, i + d]
    return A


def matvec(band, u, x):
    """y = A x for A in band form with u sub- and super-diagonals (BLAS dgbmv, whose
    layout ``band[u + i - j, j]`` this is)."""
    x = np.ascontiguousarray(x, dtype=float)
    n = x.size
    return blas.dgbmv(n, n, u, u, 1.0, np.asarray(band, dtype=float), x)
