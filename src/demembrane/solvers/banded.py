"""Banded linear algebra (LAPACK) for symmetric matrices stored in full band form.

A matrix with u sub- and super-diagonals is stored as ``band[u + i - j, j]``,
shape (2u + 1, n), the layout of `scipy.linalg.solve_banded`.  Within
`vectorised_kernels` (a one-off command: an equilibrium and its modes, a few dozen small
systems) `solve` and `is_positive_definite` take the dense matrix to NumPy's LAPACK
instead, so that such a command never imports SciPy (a third of its start-up).
"""

from __future__ import annotations

import functools

import numpy as np

from ..materials.point import compiled_kernels


def solve(band: np.ndarray, u: int, rhs: np.ndarray) -> np.ndarray:
    """Solve K y = rhs by banded LU with partial pivoting (O(n u²); dense LU, O(n³), within
    `vectorised_kernels`)."""
    if not compiled_kernels():
        return np.linalg.solve(to_dense(band, u), rhs)
    from scipy.linalg import solve_banded

    return solve_banded((u, u), band, rhs, check_finite=False)


def is_positive_definite(band: np.ndarray, u: int) -> bool:
    """True if the symmetric band matrix is positive definite (banded Cholesky; dense
    Cholesky within `vectorised_kernels`)."""
    if not compiled_kernels():
        try:
            np.linalg.cholesky(to_dense(band, u))
        except np.linalg.LinAlgError:
            return False
        return True
    from scipy.linalg import lapack

    _, info = lapack.dpbtrf(band[: u + 1], lower=0)
    return info == 0


class BandLU:
    """LU factors of a band matrix, reused for many right-hand sides."""

    def __init__(self, band: np.ndarray, u: int):
        from scipy.linalg import lapack

        n = band.shape[1]
        ab = np.zeros((3 * u + 1, n))
        ab[u:] = band
        self.u = u
        self.lu, self.piv, info = lapack.dgbtrf(ab, u, u)
        if info > 0:
            raise np.linalg.LinAlgError("singular band matrix")

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        from scipy.linalg import lapack

        y, info = lapack.dgbtrs(self.lu, self.u, self.u, rhs, self.piv)
        return y


def to_dense(band: np.ndarray, u: int) -> np.ndarray:
    """Dense copy of a band matrix (for tests and small problems)."""
    n = band.shape[1]
    i, j = _band_indices(n, u)
    A = np.zeros((n, n))
    A[i, j] = band[u + i - j, j]
    return A


@functools.lru_cache(maxsize=16)
def _band_indices(n: int, u: int) -> tuple:
    """(i, j) of every entry of an n × n matrix within u of the diagonal (read-only)."""
    i, j = np.nonzero(np.abs(np.subtract.outer(np.arange(n), np.arange(n))) <= u)
    i.flags.writeable = j.flags.writeable = False
    return i, j


def matvec(band, u, x):
    """y = A x for A in band form with u sub- and super-diagonals (BLAS dgbmv, whose
    layout ``band[u + i - j, j]`` this is)."""
    from scipy.linalg import blas

    x = np.ascontiguousarray(x, dtype=float)
    n = x.size
    if n < 2 * u + 1:  # SciPy's dgbmv wrapper refuses a matrix narrower than its band
        return to_dense(np.asarray(band, dtype=float), u) @ x
    return blas.dgbmv(n, n, u, u, 1.0, np.asarray(band, dtype=float), x)
