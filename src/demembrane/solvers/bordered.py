"""Bordered band systems [[K, c], [rᵀ, d]] solved by dense or sparse LU.

Such systems stay regular at limit points, where K alone is singular; they
are the linear algebra of pseudo-arclength continuation, volume control and
fold refinement.  Small systems (`DENSE_LIMIT`) are solved dense, where the cost of
building a sparse matrix dominates; larger ones by SuperLU on the banded pattern, whose
cost grows linearly with n.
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


#: Up to this many unknowns (n + m) the bordered system is solved by dense LU with partial
#: pivoting (LAPACK dgesv), above it by SuperLU on the sparse pattern.  Measured per solve
#: on this 2-core machine, one BLAS thread, loaded (`benchmarks/bordered_speed.py`): dense
#: 0.24, 0.32, 1.7, 11 ms and SuperLU (building the sparse matrix included) 1.0, 2.0, 2.0,
#: 3.9 ms at n = 39, 117 (the static mesh), 235, 475.
DENSE_LIMIT = 200


def solve_bordered(band, u, col, row, corner, rhs, rhs_last):
    """Solve [[K, col], [rowᵀ, corner]] [y; s] = [rhs; rhs_last].

    `col`, `row` may be 2-D (n × m) for an m-fold border; then `corner` is
    m × m and `rhs_last` has m entries.  Returns (y, s).  Raises
    `numpy.linalg.LinAlgError` where the system is exactly singular.
    """
    col = np.atleast_2d(np.asarray(col, float).T).T
    row = np.atleast_2d(np.asarray(row, float).T).T
    corner = np.atleast_2d(corner)
    b = np.concatenate([rhs, np.atleast_1d(rhs_last)])
    n = band.shape[1]
    if n + col.shape[1] <= DENSE_LIMIT:
        from .banded import to_dense

        A = np.block([[to_dense(band, u), col], [row.T, corner]])
        sol = np.linalg.solve(A, b)  # LinAlgError where exactly singular
    else:
        from scipy import sparse
        from scipy.sparse.linalg import splu

        K = band_to_sparse(band, u)
        A = sparse.bmat(
            [[K, sparse.csc_matrix(col)], [sparse.csc_matrix(row.T), corner]], format="csc"
        )
        try:
            sol = splu(A).solve(b)
        except RuntimeError as exc:  # SuperLU: "Factor is exactly singular"
            raise np.linalg.LinAlgError(str(exc)) from None
    s = sol[n:]
    return sol[:n], (s[0] if s.size == 1 else s)
