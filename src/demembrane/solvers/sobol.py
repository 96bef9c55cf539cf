"""Variance-based (Sobol) sensitivity indices by Saltelli's scheme.  No physics here.

The design (Saltelli 2002; Saltelli et al. 2010, *Comput. Phys. Commun.* 181, 259):
a scrambled Sobol sequence in 2d dimensions gives two N × d matrices A and B of points in
the unit cube; AB_i is A with its column i taken from B.  The model is evaluated on A, B
and every AB_i — N(d + 2) evaluations — and with f_A, f_B, f_ABi and V = Var[f_A ∪ f_B]:

* first order (Saltelli 2010, Table 2 (b)):  S_i = mean(f_B (f_ABi − f_A)) / V;
* total (Jansen 1999, Table 2 (f)):          S_Ti = mean((f_A − f_ABi)²) / (2V).

The outputs are centred on their mean over A and B first (E[f_ABi − f_A] = 0, so the
estimates keep their expectations, and an output with a large mean, e.g. f1 = 58.8 ± 1.5 Hz,
no longer swamps the first-order products).  The confidence intervals come from a
bootstrap over the N rows (the same rows of A, B and AB_i resampled together).  The
bootstrap treats the points as independent, so for a scrambled Sobol sample, whose error
falls faster than N^(−1/2), it overstates the error: the intervals are conservative.
Every estimator here is a function of arrays only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: The bootstrap resamples of a confidence interval.
BOOTSTRAP = 500


def saltelli_design(n: int, d: int, seed: int | None = 0) -> np.ndarray:
    """The unit-cube points of Saltelli's scheme: an array (d + 2, n, d) of A, B, AB_1 … AB_d.

    A and B are the two halves of one scrambled Sobol sample in 2d dimensions
    (`scipy.stats.qmc.Sobol`), its first `n` points of the next power of 2 (its
    balance needs a power of 2; n itself is best one).  `seed` fixes the scrambling.
    """
    from scipy.stats import qmc

    if not (isinstance(n, (int, np.integer)) and n >= 2 and d >= 1):
        raise ValueError(f"saltelli_design needs n ≥ 2 and d ≥ 1, got n={n!r}, d={d!r}")
    m = int(np.ceil(np.log2(n)))
    u = qmc.Sobol(2 * d, scramble=True, seed=seed).random_base2(m)[:n]
    a, b = u[:, :d], u[:, d:]
    out = np.empty((d + 2, n, d))
    out[0], out[1] = a, b
    for i in range(d):
        out[2 + i] = a
        out[2 + i, :, i] = b[:, i]
    return out


def _indices(fa, fb, fab):
    """(S, ST, V) of the evaluations fa (n,), fb (n,), fab (d, n)."""
    var = np.var(np.concatenate([fa, fb]))
    if not var > 0:
        nan = np.full(fab.shape[0], np.nan)
        return nan, nan, float(var)
    first = np.mean(fb * (fab - fa), axis=1) / var
    total = 0.5 * np.mean((fa - fab) ** 2, axis=1) / var
    return first, total, float(var)


@dataclass(frozen=True)
class SobolIndices:
    """First-order and total Sobol indices of one output, with bootstrap intervals.

    first, total : S_i, S_Ti (d,), dimensionless; NaN where the output does not vary.
    first_ci, total_ci : (d, 2) the bounds of the `level` confidence interval.
    variance : V, the output's variance over A and B (the output's unit squared).
    n : the rows N used (finite in every evaluation of the row).
    """

    first: np.ndarray
    total: np.ndarray
    first_ci: np.ndarray
    total_ci: np.ndarray
    variance: float
    n: int
    level: float = 0.95


def sobol_indices(
    values: np.ndarray, *, level: float = 0.95, resamples: int = BOOTSTRAP, seed: int = 0
) -> SobolIndices:
    """The Sobol indices of the evaluations `values` (d + 2, n) on `saltelli_design`.

    A row with a non-finite value in any of its d + 2 evaluations (a failed point) is
    left out of every estimate; `SobolIndices.n` counts those kept.
    """
    values = np.asarray(values, float)
    keep = np.all(np.isfinite(values), axis=0)
    v = values[:, keep]
    n = v.shape[1]
    d = v.shape[0] - 2
    if n < 2:
        nan = np.full(d, np.nan)
        return SobolIndices(nan, nan, np.full((d, 2), np.nan), np.full((d, 2), np.nan), np.nan, n)
    v = v - np.mean(v[:2])  # centred: the same expectations, far less estimator variance
    first, total, var = _indices(v[0], v[1], v[2:])
    rng = np.random.default_rng(seed)
    boot_f = np.empty((resamples, d))
    boot_t = np.empty((resamples, d))
    for k in range(resamples):
        j = rng.integers(0, n, n)
        boot_f[k], boot_t[k], _ = _indices(v[0, j], v[1, j], v[2:, j])
    q = [50 * (1 - level), 50 * (1 + level)]
    with np.errstate(invalid="ignore"):
        fci = np.nanpercentile(boot_f, q, axis=0).T if np.isfinite(boot_f).any() else None
        tci = np.nanpercentile(boot_t, q, axis=0).T if np.isfinite(boot_t).any() else None
    if fci is None or tci is None:
        fci = tci = np.full((d, 2), np.nan)
    return SobolIndices(first, total, fci, tci, var, n, level)
