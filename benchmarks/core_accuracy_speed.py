"""Core benchmark: accuracy against N, warm solve time, cost growth, CLI wall time.

Prints figures; asserts nothing (timings on a shared machine are noisy).
Run: python benchmarks/core_accuracy_speed.py
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time

import numpy as np

import demembrane as dm

CASE = dict(pressure=0.1, voltage=0.1)  # the paper's §4 case at λ0 = 3


def solve(elements, order, count=7):
    eq = dm.solve_equilibrium(dm.Membrane(3.0, elements=elements, order=order), **CASE)
    return eq, dm.natural_modes(eq, count=count)


def best_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times), statistics.median(times)


def main():
    print(f"cores: {os.cpu_count()}  python {sys.version.split()[0]}")
    eq_ref, md_ref = solve(48, 8)
    print("\n1. accuracy of omega_1..7 and apex height against a 48x8 reference")
    print(f"{'order':>5} {'elements':>8} {'unknowns':>8} {'max |dw/w|':>11} {'|dz0/z0|':>10}")
    for p, meshes in ((2, (8, 16, 32, 64)), (4, (4, 8, 16)), (6, (4, 6, 8, 10, 16))):
        for ne in meshes:
            eq, md = solve(ne, p)
            ew = np.max(np.abs(md.omega / md_ref.omega - 1))
            ez = abs(eq.apex_height / eq_ref.apex_height - 1)
            mark = "  <- default" if (ne, p) == (dm.Membrane(3.0).elements, 6) else ""
            print(f"{p:>5} {ne:>8} {eq.membrane.n_dof:>8} {ew:>11.2e} {ez:>10.2e}{mark}")

    print("\n2. warm in-process equilibrium + 7 modes, default mesh")
    mem = dm.Membrane(3.0)
    solve(mem.elements, mem.order)
    tmin, tmed = best_time(lambda: solve(mem.elements, mem.order), 30)
    te, _ = best_time(lambda: dm.solve_equilibrium(mem, **CASE), 30)
    eq = dm.solve_equilibrium(mem, **CASE)
    tm, _ = best_time(lambda: dm.natural_modes(eq, count=7), 30)
    print(
        f"   total {tmin * 1e3:.2f} ms (median {tmed * 1e3:.2f} ms); "
        f"equilibrium {te * 1e3:.2f} ms, modes {tm * 1e3:.2f} ms; target <= 30 ms"
    )

    print("\n3. cost growth with unknowns (order 6)")
    ns, ts = [], []
    for ne in (10, 20, 40, 80, 160, 320):
        solve(ne, 6)
        t, _ = best_time(lambda ne=ne: solve(ne, 6), 5)
        n = dm.Membrane(3.0, elements=ne).n_dof
        ns.append(n)
        ts.append(t)
        print(f"   {n:>6} unknowns: {t * 1e3:8.2f} ms  ({t / n * 1e6:.2f} us per unknown)")
    slope = np.polyfit(np.log(ns[2:]), np.log(ts[2:]), 1)[0]
    print(f"   fitted exponent of time ~ unknowns^k over the larger sizes: k = {slope:.2f}")

    print("\n4. warm CLI call (wall time of a fresh process)")
    cmd = [
        sys.executable,
        "-m",
        "demembrane",
        "modes",
        "--prestretch",
        "3",
        "--pressure",
        "0.1",
        "--voltage",
        "0.1",
        "--count",
        "7",
        "--json",
    ]
    subprocess.run(cmd, capture_output=True, check=True)
    walls = []
    for _ in range(5):
        t = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=True)
        walls.append(time.perf_counter() - t)
    print(f"   min {min(walls):.3f} s, median {statistics.median(walls):.3f} s; target <= 1 s")


if __name__ == "__main__":
    main()
