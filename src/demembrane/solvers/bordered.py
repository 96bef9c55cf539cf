"""Bordered band systems [[K, c], [rᵀ, d]] solved by sparse LU.

Such systems stay regular at limit points, where K alone is singular; they
are the linear algebra of pseudo-arclength continuation, volume control and
fold refinement.  Cost grows linearly with n (SuperLU on a banded pattern).
No physics here.
"""

from __future__ import annotations

import numpy as np


def band_to_sparse(band: np.ndarray, u: int):
    """Sparse copy of a band matrix stored as ``band[u + i - j, j]``."""
    from scipy import sparse  # lazy: a command that solves no path never imports SciPy

    n = band.shape[1]
    offsets = u - np.arange(2 * u + 1)
    return sparse.dia_matrix((band, offsets), shape=(n, n)).tocsc()


def solve_bordered(band, u, col, row, corner, rhs, rhs_last):
    """Solve [[K, col], [rowᵀ, corner]] [y; s] = [rhs; rhs_last].

    `col`, `row` may be 2-D (n × m) for an m-fold border; then `corner` is
    m × m and `rhs_last` has m entries.  Returns (y, s).
    """
    from scipy import sparse
    from scipy.sparse.linalg import splu

    K = band_to_sparse(band, u)
    col = np.atleast_2d(np.asarray(col, float).T).T
    row = np.atleast_2d(np.asarray(row, float).T).T
    corner = np.atleast_2d(corner)
    A = sparse.bmat([[K, sparse.csc_matrix(col)], [sparse.csc_matrix(row.T), corner]], format="csc")
    b = np.concatenate([rhs, np.atleast_1d(rhs_last)])
    try:
        sol = splu(A).solve(b)
    except RuntimeError as exc:  # SuperLU: "Factor is exactly singular"
        raise np.linalg.LinAlgError(str(exc)) from None
    n = band.shape[1]
    s = sol[n:]
    return sol[:n], (s[0] if s.size == 1 else s)
