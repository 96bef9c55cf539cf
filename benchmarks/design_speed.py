"""Inverse-design benchmark (issue 18, item 3): `design vhb4905 --target "f1 = 70 Hz"` with
λ0 ∈ [2, 4] and p ∈ [20, 150] Pa free, best of N, with its forward evaluations.

Prints figures (CPU seconds of this process, and wall seconds, with the core count and
the load average: on a shared machine the wall time grows with the load, the CPU time not);
asserts nothing (timings on a shared machine are noisy).
Run: python benchmarks/design_speed.py [--repeat N] [--starts S]
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as the CLI does, before numpy loads

import time  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--starts", type=int, default=16)
    args = ap.parse_args()

    import demembrane as dm

    case = dm.load_case("vhb4905")
    free = {"prestretch": (2.0, 4.0), "pressure": (20.0, 150.0)}
    best_cpu = best_wall = float("inf")
    for _ in range(args.repeat):
        t, w = time.process_time(), time.perf_counter()
        res = dm.design(case, {"f1": 70.0}, free, starts=args.starts)
        best_cpu = min(best_cpu, time.process_time() - t)
        best_wall = min(best_wall, time.perf_counter() - w)
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"cores: {os.cpu_count()}; load average (1, 5, 15 min) at the end: {load}")
    print(
        f"design vhb4905, f1 = 70 Hz, λ0 and p free, {args.starts} starts: best of "
        f"{args.repeat}: {best_cpu:.2f} s CPU, {best_wall:.2f} s wall"
    )
    print(
        f"  {res.stats['evaluations']} forward evaluations, {res.stats['iterations']} SLSQP "
        f"iterations; design λ0 = {res.design['prestretch']:.6g}, p = "
        f"{res.design['pressure']:.6g} Pa, f1 error {res.achieved[0] / 70 - 1:.1e}, "
        f"worst slack {100 * res.worst:.3g}% ({res.binding}), "
        f"{'certified' if res.certified else 'NOT certified: ' + '; '.join(res.notes)}"
    )


if __name__ == "__main__":
    main()
