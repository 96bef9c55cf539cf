"""Fig. 9's tuning grid (issue 17): `tune` over λ0 = 1.1 and 3, 30 pressures × 3 voltages
each (180 points, 20 of them beyond the critical pressure), as `reproduce`'s fig09 runs
it, timed two ways in one process:

* before — every point solved on its own, a refusal proven by the load's own loading
  ray (the code before the column ceiling, `_tune_at(columns=False)`);
* now — `tune` as it is: once a point of a voltage's column is refused, one pressure
  path at that voltage refuses the column's loads above it (`analyses.pressure_ceiling`).

BLAS on one thread, as the CLI runs it.  Prints wall and CPU seconds (best of --repeat,
default 3; 5 with --quick, Fig. 9's quick grid of 10 pressures), the core count, and how
far the two agree (ω relative; stability, branch, flags; the refusals' critical state).
Asserts nothing.

Run: python benchmarks/tuning_speed.py [--quick] [--repeat N]
"""

from __future__ import annotations

import argparse
import functools
import os
import time
from contextlib import nullcontext as _as_is
from unittest import mock

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as the CLI does, before numpy loads

import numpy as np  # noqa: E402

from demembrane.analyses import tuning  # noqa: E402
from demembrane.membrane import MembraneSpec  # noqa: E402


def fig09_grid(n: int) -> list:
    """The points of Fig. 9's two tunings (`reproduce.frequencies.fig09`)."""
    a = tuning.tune(MembraneSpec(1.1), np.linspace(0.0, 1.2, n), [0.0, 0.1, 0.2])
    b = tuning.tune(MembraneSpec(3.0), np.linspace(0.0, 0.66, n), [0.0, 0.1, 0.15])
    return a.points + b.points


def run(variant: str, n: int) -> tuple[float, float, list]:
    """(wall, CPU, points) of one Fig. 9 grid computed the `variant` way."""
    one_by_one = functools.partial(tuning._tune_at, columns=False)
    with mock.patch.object(tuning, "_tune_at", one_by_one) if variant == "before" else _as_is():
        t0, c0 = time.perf_counter(), time.process_time()
        points = fig09_grid(n)
        return time.perf_counter() - t0, time.process_time() - c0, points


def agreement(points, reference) -> tuple[float, int, int]:
    """(largest relative ω difference, points whose stability, branch, flags, unstable
    harmonics, outcome or refusal's critical state differ, refusals)."""
    worst, differ, refused = 0.0, 0, 0
    for a, b in zip(points, reference, strict=True):
        same = (a.stable, a.branch, a.flags, a.unstable_harmonics) == (
            b.stable,
            b.branch,
            b.flags,
            b.unstable_harmonics,
        )
        differ += not same
        if a.omega is not None and b.omega is not None:
            worst = max(
                worst, float(np.max(np.abs(np.subtract(a.omega, b.omega)) / np.abs(b.omega)))
            )
        elif a.omega is None and b.omega is None:
            refused += 1
            differ += a.error.split("; past it")[0] != b.error.split("; past it")[0]
        else:
            differ += 1
    return worst, differ, refused


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="Fig. 9's quick grid (10 pressures)")
    ap.add_argument("--repeat", type=int, default=None)
    args = ap.parse_args()
    n = 10 if args.quick else 30
    repeat = args.repeat or (5 if args.quick else 3)
    fig09_grid(4)  # compile and load every kernel first (not timed)
    print(f"Fig. 9 grid, {6 * n} points, best of {repeat}, {os.cpu_count()} cores")
    variants = ("before", "now")
    best = {v: (np.inf, np.inf) for v in variants}
    results = {}
    for _ in range(repeat):  # interleaved, so that the machine's load falls on all alike
        for v in variants:
            wall, cpu, points = run(v, n)
            best[v] = (min(best[v][0], wall), min(best[v][1], cpu))
            results[v] = points
    for v in variants:
        wall, cpu = best[v]
        print(f"  {v:10s} wall {wall:7.2f} s   CPU {cpu:7.2f} s")
    print(f"  speed-up now vs before: wall ×{best['before'][0] / best['now'][0]:.2f}")
    for v in ("now",):
        worst, differ, refused = agreement(results[v], results["before"])
        print(
            f"  {v} vs before: ω within {worst:.1e} relative; {refused} refusals, "
            f"{differ} points whose outcome or critical state differs"
        )


if __name__ == "__main__":
    main()
