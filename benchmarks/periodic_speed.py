"""Periodic-orbit benchmark (issue 9): the cost of one shooting Newton step against the
frequency (steps per period) and the mesh, the frequency-response continuation, and the
full stability chart of the paper's case.

Targets: a Newton step ≤ 50 ms; the full map ≤ 60 s.  Prints figures; asserts nothing.
Run: python benchmarks/periodic_speed.py [--quick]
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

from demembrane.analyses.frequency_response import frequency_response
from demembrane.analyses.period_map import PeriodMap
from demembrane.analyses.response import dynamic_membrane
from demembrane.analyses.stability_chart import stability_chart
from demembrane.membrane.dissipation import Damping

P, DC, AC = 0.1, 0.1, 0.01  # the paper's §6 case


def newton_step(pm, omega, repeats=5):
    """Best time of one Newton step: the period map with its monodromy, then the solve."""
    y = pm.static_state()
    pm(y, omega, AC)  # compile / warm
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        yT, mon = pm(y, omega, AC)
        np.linalg.solve(mon - np.eye(y.size), y - yT)
        best = min(best, time.perf_counter() - t0)
    return best


def main(quick=False):
    print(f"cores: {os.cpu_count()}")
    m = dynamic_membrane(3.0)
    print("\n== one Newton step (dynamics mesh, 39 unknowns, 78 tangent vectors) ==")
    print(f"{'Ω':>6} {'steps':>6} {'ms/step':>9} {'µs per time step':>17}")
    for om in (0.5, 1.0, 2.0, 4.557, 12.0):
        pm = PeriodMap(m, P, DC, omega_min=om)
        t = newton_step(pm, om)
        print(f"{om:>6.3f} {pm.steps:>6d} {t * 1e3:>9.2f} {t / pm.steps * 1e6:>17.1f}")
    print("\n== one Newton step at Ω = 2 against the mesh ==")
    ns, ts = [], []
    for ne, p in ((5, 4), (8, 4), (10, 6)):
        mm = dynamic_membrane(3.0, elements=ne, order=p)
        pm = PeriodMap(mm, P, DC, omega_min=2.0)
        t = newton_step(pm, 2.0, 3)
        ns.append(mm.n_dof)
        ts.append(t / pm.steps)
        print(
            f"{ne}×{p}: {mm.n_dof} unknowns, {pm.steps} steps, {t * 1e3:.1f} ms "
            f"({t / pm.steps * 1e6:.0f} µs per time step)"
        )
    k = np.polyfit(np.log(ns), np.log(ts), 1)[0]
    print(
        f"cost per time step grows as n^{k:.2f} (dense n×n products on 2n tangent vectors: "
        "n³ at large n)"
    )
    print("\n== frequency response by continuation, Ω 2:3, 100 points ==")
    for d in (Damping(0.02), None):
        t0 = time.perf_counter()
        fr = frequency_response(m, P, DC, AC, 2.0, 3.0, 30 if quick else 100, damping=d)
        label = "ζ = 0.02" if d else "undamped"
        print(
            f"{label}: {len(fr.orbits)} orbits in {time.perf_counter() - t0:.1f} s; "
            f"{len(fr.events)} events; notes: {fr.notes}"
        )
    print("\n== the full stability chart of the paper's case (Ω 0.5:12, φac 0:0.05) ==")
    t0 = time.perf_counter()
    ch = stability_chart(m, P, DC, (0.5, 12.0), 0.05, modes=3 if quick else 7)
    el = time.perf_counter() - t0
    print(
        f"{len(ch.tongues)} tongues in {el:.1f} s on {os.cpu_count()} cores "
        f"({sum(t.evaluations for t in ch.tongues)} test-function evaluations)"
    )
    for t in ch.tongues:
        print(
            f"  mode {t.mode}, k = {t.k}: tip {t.tip:.4f}, {t.evaluations} evaluations, "
            f"{t.elapsed_s:.1f} s, width at 0.01: {t.width_at(0.01)}"
        )


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
