"""Bordered solves (`solvers.bordered.solve_bordered`): dense LU against SuperLU per system
size, the measurement behind `bordered.DENSE_LIMIT`.

A band matrix of the static mesh's shape (bandwidth 5, as the r–z tangent of order-4
elements) with a one-column border, the system of a pseudo-arclength corrector step.  Prints
the time per solve of each path, best of 5 repeats of 200 solves, with the core count;
asserts nothing.

Run: python benchmarks/bordered_speed.py [--sizes 39 117 235 475 955]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from demembrane.solvers import bordered


def system(n: int, u: int = 5, seed: int = 0):
    """A diagonally dominant band matrix (2u + 1, n) and a border: (band, col, row)."""
    rng = np.random.default_rng(seed)
    band = rng.standard_normal((2 * u + 1, n))
    band[u] += 4 * u  # the diagonal
    return band, rng.standard_normal(n), rng.standard_normal(n)


def per_solve(n: int, limit: int, repeat: int = 5, count: int = 200) -> float:
    """Best time per solve (s) with `bordered.DENSE_LIMIT` set to `limit`."""
    band, col, row = system(n)
    rhs = np.ones(n)
    saved, bordered.DENSE_LIMIT = bordered.DENSE_LIMIT, limit
    try:
        best = np.inf
        for _ in range(repeat):
            t0 = time.perf_counter()
            for _ in range(count):
                bordered.solve_bordered(band, 5, col, row, 0.5, rhs, 1.0)
            best = min(best, (time.perf_counter() - t0) / count)
    finally:
        bordered.DENSE_LIMIT = saved
    return best


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", type=int, nargs="+", default=[39, 117, 235, 475, 955])
    a = p.parse_args(argv)
    print(f"bordered solve per system, {os.cpu_count()} cores (ms; best of 5 × 200)")
    print(f"  {'n':>6} {'dense':>8} {'SuperLU':>8}")
    for n in a.sizes:
        dense, sparse = per_solve(n, 10**9), per_solve(n, 0)
        print(f"  {n:>6} {1e3 * dense:8.3f} {1e3 * sparse:8.3f}", flush=True)


if __name__ == "__main__":
    main()
