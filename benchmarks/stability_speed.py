"""Stability benchmark: continuation step, `critical`, Fig. 5, accuracy of P_c.

Prints figures; asserts nothing.  Run: python benchmarks/stability_speed.py
"""

from __future__ import annotations

import os
import time

import numpy as np

import demembrane as dm
from demembrane.analyses.critical import critical_pressure
from demembrane.analyses.critical_curve import critical_curve
from demembrane.analyses.problem import load_problem
from demembrane.solvers.continuation import continue_path


def step_time(elements, order=6, steps=40):
    m = dm.Membrane(3.0, elements=elements, order=order)
    fun, _, dfun = load_problem(m, "pressure", 0.1)

    def run():
        return list(
            continue_path(
                fun, dfun, m.bandwidth, m.flat_state(), 0.0, 0.02, ds_max=0.02, max_steps=steps
            )
        )

    run()
    t = time.perf_counter()
    out = run()
    return (time.perf_counter() - t) / (len(out) - 1), m.n_dof


def main():
    print(f"cores: {os.cpu_count()}")
    print("\n1. one pseudo-arclength step (predictor, corrector, tangent), warm")
    for ne in (10, 20, 40, 80, 160):
        t, n = step_time(ne)
        print(f"   {n:>5} unknowns: {t * 1e3:6.2f} ms per step")

    print("\n2. `critical` at prestretch 3, voltage 0.1 (solve time, warm)")
    m = dm.Membrane(3.0)
    critical_pressure(m, 0.1)
    ts = []
    for _ in range(5):
        t = time.perf_counter()
        c = critical_pressure(m, 0.1)
        ts.append(time.perf_counter() - t)
    print(f"   P_c = {c.pressure:.10f}; min {min(ts):.3f} s, median {np.median(ts):.3f} s")

    print("\n3. accuracy of P_c against mesh (reference 32 x 8)")
    ref = critical_pressure(dm.Membrane(3.0, elements=32, order=8), 0.1).pressure
    for ne, p in ((4, 6), (6, 6), (8, 6), (10, 6), (16, 6), (10, 4), (20, 4)):
        pc = critical_pressure(dm.Membrane(3.0, elements=ne, order=p), 0.1).pressure
        tag = "  <- default" if (ne, p) == (10, 6) else ""
        print(f"   {ne:>3} x {p}: P_c = {pc:.12f}, rel. error {abs(pc / ref - 1):.2e}{tag}")

    print("\n4. Fig. 5: critical curves, 4 prestretches x 40 points")
    t = time.perf_counter()
    for lam in (1.5, 2.0, 3.0, 4.0):
        cc = critical_curve(dm.Membrane(lam), points=40)
        print(f"   prestretch {lam:g}: {len(cc.pressure)} points, {cc.stats['elapsed_s']:.2f} s")
    print(f"   total {time.perf_counter() - t:.2f} s; target <= 10 s")


if __name__ == "__main__":
    main()
