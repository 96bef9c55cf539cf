"""Acoustic-output benchmark (issue 19): 200 signal frequencies, 20 Hz–5 kHz log-spaced, of
a viscously damped case (the VHB 4905 preset with ζ = 0.05 at mode 1, a 2 kV DC bias and
0.5 kV AC), each a periodic steady state by shooting with its harmonics and THD, on the
local pool.

Target: ≤ 30 s on 2 cores.  The machine may be shared: the wall time is the best of
`REPEATS`, and the CPU time (this process and its workers) is printed beside it.
Prints figures (the core count first); asserts nothing.
Run: python benchmarks/acoustic_speed.py [--quick] [--workers N]
"""

from __future__ import annotations

import os
import resource
import sys
import time

import numpy as np

from demembrane import acoustic_response, load_case

REPEATS = 3


def cpu_seconds() -> float:
    """CPU time of this process and of its finished children (the pool's workers)."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def main():
    quick = "--quick" in sys.argv
    workers = 2
    if "--workers" in sys.argv:
        workers = int(sys.argv[sys.argv.index("--workers") + 1])
    count = 40 if quick else 200
    case = load_case(
        "vhb4905", ["damping.ratio=0.05", "loads.voltage=2kV", "loads.ac_voltage=0.5kV"]
    )
    freqs = np.geomspace(20.0, 5000.0, count)
    print(f"cores: {os.cpu_count()}, workers: {workers}, frequencies: {count} (20 Hz–5 kHz)")
    acoustic_response(case, freqs[:4], workers=1)  # compile the steppers (numba's cache)
    best, cpu = np.inf, np.nan
    for _ in range(1 if quick else REPEATS):
        c0, t0 = cpu_seconds(), time.perf_counter()
        res = acoustic_response(case, freqs, workers=workers)
        wall = time.perf_counter() - t0
        if wall < best:
            best, cpu = wall, cpu_seconds() - c0
    ok = int(res.converged.sum())
    methods = sorted(set(res.methods))
    runs = 1 if quick else REPEATS
    print(
        f"wall (best of {runs}): {best:.2f} s for {count} frequencies "
        f"({1e3 * best / count:.0f} ms each); CPU {cpu:.1f} s; target ≤ 30 s on 2 cores"
    )
    print(
        f"converged {ok}/{count} by {', '.join(methods)}; in a tongue: {int(res.in_tongue.sum())}"
    )
    spl = res.spl()[:, 0]
    print(f"SPL of the fundamental at 1 m: {np.nanmin(spl):.1f}…{np.nanmax(spl):.1f} dB; "
          f"THD {100 * np.nanmin(res.thd):.2f}…{100 * np.nanmax(res.thd):.1f}%")  # fmt: skip


if __name__ == "__main__":
    main()
