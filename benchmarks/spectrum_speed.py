"""Whole-spectrum benchmark: `mode_spectrum` n = 0…8 × 10 modes, warm and cold, and how
its cost grows with the number of harmonics and with the unknowns per harmonic.

Prints figures; asserts nothing.  Target (issue 15): ≤ 20 ms warm on the default mesh
(10 elements of order 6), cost linear in the harmonics and in the unknowns.  The warm
figure is printed as the median and the minimum of many runs; on a shared machine the
minimum is the cost of the work itself, so the breakdown and the growth use minima.
Run: python benchmarks/spectrum_speed.py
"""

from __future__ import annotations

import os
import subprocess
import sys
import time

import numpy as np

import demembrane as dm
from demembrane.membrane.harmonics import families, harmonic_system, layout
from demembrane.solvers import lanczos
from demembrane.solvers.eigen import lowest_eigenpairs_compiled

CASE = (3.0, 0.1, 0.1)  # the paper's §4 case: λ0, P, φ
COUNT = 10

COLD = """
import time
t0 = time.perf_counter()
import demembrane as dm
eq = dm.solve_equilibrium(dm.Membrane(3.0), 0.1, 0.1)
t1 = time.perf_counter()
dm.mode_spectrum(eq, harmonics="0:8", count=10)
t2 = time.perf_counter()
dm.mode_spectrum(eq, harmonics="0:8", count=10)
t3 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t2)
"""


def equilibrium(elements=10, order=6):
    lam, P, phi = CASE
    return dm.solve_equilibrium(dm.Membrane(lam, elements=elements, order=order), P, phi)


def timings(fun, runs):
    """(median, min) wall time of `fun()` in seconds, after one warm-up call."""
    fun()
    ts = []
    for _ in range(runs):
        t = time.perf_counter()
        fun()
        ts.append(time.perf_counter() - t)
    return float(np.median(ts)), float(min(ts))


def spectrum_time(eq, harmonics, runs):
    return timings(lambda: dm.mode_spectrum(eq, harmonics=harmonics, count=COUNT), runs)


def breakdown(eq, ns, runs=50):
    """Minimum times of the assembly of every K_n, M_n, of their eigen-solves and of the
    dof layouts (s)."""
    m = eq.membrane
    g = m.gauss_state(eq.x, eq.voltage)
    lays = [layout(m, n, f) for n in ns for f in families(n)]
    systems = [harmonic_system(m, g, eq.pressure, lay) for lay in lays]

    def assemble():
        for lay in lays:
            harmonic_system(m, g, eq.pressure, lay)

    def solve():
        for lay, (K, M) in zip(lays, systems):
            lowest_eigenpairs_compiled(K, M, lay.bandwidth, COUNT)

    def setup():
        for n in ns:
            for f in families(n):
                layout(m, n, f)

    return timings(assemble, runs)[1], timings(solve, runs)[1], timings(setup, runs)[1]


def lanczos_steps(eq, n):
    """Lanczos steps taken for the COUNT lowest modes of harmonic n ≥ 1."""
    m = eq.membrane
    lay = layout(m, n, "full")
    K, M = harmonic_system(m, m.gauss_state(eq.x, eq.voltage), eq.pressure, lay)
    return lanczos.lowest_pairs(K, M, lay.bandwidth, COUNT, -1e-3)[3]


def slope(x, t):
    """Fitted slope of log t against log x (1: linear cost)."""
    return float(np.polyfit(np.log(x), np.log(t), 1)[0])


def main():
    print(f"cores: {os.cpu_count()} (load average {os.getloadavg()[0]:.2f} at start)")
    eq = equilibrium()
    n_dof = layout(eq.membrane, 1, "full").n_dof

    print("\n1. spectrum n = 0…8, 10 modes per family (11 families + n = 9 for completeness)")
    med, best = spectrum_time(eq, "0:8", 200)
    print(f"   warm: median {med * 1e3:.2f} ms, min {best * 1e3:.2f} ms  (target <= 20 ms)")
    out = subprocess.run(
        [sys.executable, "-c", COLD], capture_output=True, text=True, check=True
    ).stdout
    t_eq, t_first, t_second = (float(v) for v in out.split())
    print(
        f"   cold (fresh process): import + equilibrium {t_eq:.2f} s, first spectrum "
        f"{t_first * 1e3:.1f} ms (numba cache load), second {t_second * 1e3:.1f} ms"
    )

    print("\n2. breakdown of one warm spectrum n = 0…8 (minima)")
    ns = list(range(10))  # mode_spectrum also solves n = 9 for complete_below (1 mode)
    t_asm, t_eig, t_lay = breakdown(eq, ns)
    print(f"   assembly of K_n, M_n: {t_asm * 1e3:6.2f} ms (10 harmonics, 11 families)")
    print(f"   eigen-solves:         {t_eig * 1e3:6.2f} ms (10 modes each)")
    print(f"   dof layouts:          {t_lay * 1e3:6.2f} ms")
    rest = best - t_asm - t_eig - t_lay
    print(
        f"   the rest (shapes, shares, sorting; the n = 9 solve asks 1 mode): {rest * 1e3:.2f} ms"
    )

    print("\n3a. cost against the number of harmonics (n = 0…N, default mesh)")
    Ns = [2, 4, 8, 16, 32]
    per = []
    for N in Ns:
        _, best = spectrum_time(eq, f"0:{N}", 60 if N < 16 else 20)
        per.append(best)
        print(
            f"   N = {N:>2}: {best * 1e3:7.2f} ms, {best / (N + 1) * 1e3:.3f} ms per harmonic; "
            f"Lanczos steps at n = N: {lanczos_steps(eq, N)}"
        )
    print(f"   fitted slope of time against N + 1: {slope(np.array(Ns) + 1.0, per):.2f}")

    print("\n3b. cost against the unknowns per harmonic (n = 0…8, order 6)")
    sizes, per = [], []
    for ne in (5, 10, 20, 40, 80):
        e = eq if ne == 10 else equilibrium(ne, 6)
        _, best = spectrum_time(e, "0:8", 60 if ne <= 20 else 20)
        nd = layout(e.membrane, 1, "full").n_dof
        sizes.append(nd)
        per.append(best)
        print(
            f"   {ne:>2} elements ({nd:>4} unknowns at n >= 1): {best * 1e3:7.2f} ms, "
            f"{best / 9 * 1e3:.3f} ms per harmonic"
        )
    print(f"   fitted slope of time against unknowns: {slope(sizes, per):.2f}")
    print(f"\n   (default mesh: {n_dof} unknowns per harmonic n >= 1)")


if __name__ == "__main__":
    main()
