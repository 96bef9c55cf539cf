"""Periodic-orbit benchmark (issues 9 and 17): the cost of one shooting Newton step against
the frequency (steps per period) and against the mesh — dense monodromy and matrix-free
Newton–Krylov, with the fitted exponents of cost against n —, Arnoldi Floquet multipliers
against the dense ones, the frequency-response continuation, and the full stability
chart of the paper's case.

Targets: a Newton step ≤ 50 ms; Newton–Krylov cost ∝ n^≤1.2 over 39…319 unknowns; Arnoldi
multipliers equal to the dense ones to 1e-8; the full map ≤ 60 s.  Prints figures (best
of 5, the core count first); asserts nothing.
Run: python benchmarks/periodic_speed.py [--quick] [--tongue]
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

from demembrane.analyses.frequency_response import frequency_response
from demembrane.analyses.krylov import Monodromy
from demembrane.analyses.period_map import PeriodMap
from demembrane.analyses.response import dynamic_membrane
from demembrane.analyses.shooting import shoot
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


def krylov_step(pm, omega, repeats=5):
    """Best time of one Newton–Krylov step (the map without tangents, then GMRES on the
    Jacobian-vector products to the first step's forcing term 1e-2) and its products."""
    y = pm.static_state()
    best, products = np.inf, 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        G = pm(y, omega, AC, tangent=False)[0] - y
        J = Monodromy(pm, y, omega, AC)
        J.solve(-G, 1.0, rtol=1e-2)
        best = min(best, time.perf_counter() - t0)
        products = J.products
    return best, products


def mesh_scaling(quick=False):
    """One Newton step at Ω = 2 on meshes of 39, 79, 159 and 319 unknowns: dense monodromy
    (2n tangent vectors, dense products up to DENSE_TANGENT_LIMIT unknowns, banded above)
    against Newton–Krylov, and the fitted exponents of cost against n."""
    print("\n== one Newton step at Ω = 2 against the mesh (order 4 elements) ==")
    print(
        f"{'n':>4} {'steps':>6} {'dense ms':>9} {'µs/step':>8} {'NK ms':>8} {'µs/step':>8} "
        f"{'products':>8}"
    )
    rows = []
    for ne in (5, 10, 20) if quick else (5, 10, 20, 40):
        mm = dynamic_membrane(3.0, elements=ne, order=4)
        pm = PeriodMap(mm, P, DC, omega_min=2.0)
        reps = 5 if mm.n_dof < 200 else 2
        # the dense step on 319 unknowns (638 tangent vectors) takes minutes: skipped
        td = newton_step(pm, 2.0, reps) if mm.n_dof < 200 else np.nan
        tk, prod = krylov_step(pm, 2.0, reps)
        rows.append((mm.n_dof, pm.steps, td, tk))
        print(
            f"{mm.n_dof:>4d} {pm.steps:>6d} {td * 1e3:>9.1f} {td / pm.steps * 1e6:>8.1f} "
            f"{tk * 1e3:>8.1f} {tk / pm.steps * 1e6:>8.1f} {prod:>8d}"
        )
    n, N, td, tk = (np.array(c, float) for c in zip(*rows))
    ok = np.isfinite(td)

    def fit(t, sel=slice(None)):
        return np.polyfit(np.log(n[sel]), np.log(t[sel]), 1)[0]

    print(
        f"fitted exponents of cost against n — per time step: dense {fit(td / N, ok):.2f} "
        f"(over n = {n[ok].astype(int).tolist()}), Newton–Krylov {fit(tk / N):.2f} (over "
        f"n = {n.astype(int).tolist()}); per Newton step (the steps per period grow with "
        f"ω_max, about as n): dense {fit(td, ok):.2f}, Newton–Krylov {fit(tk):.2f}"
    )


def arnoldi_check(quick=False):
    """Floquet multipliers nearest ∓1 by shift-invert Arnoldi on the Jacobian-vector
    products against the dense monodromy's, at the orbit at Ω = 2."""
    print("\n== Floquet multipliers nearest ∓1: Arnoldi (matrix-free) against dense ==")
    for ne in (5,) if quick else (5, 10):
        mm = dynamic_membrane(3.0, elements=ne, order=4)
        pm = PeriodMap(mm, P, DC, omega_min=2.0)
        y, mon, _, _ = shoot(pm, 2.0, AC, method="dense")
        t0 = time.perf_counter()
        dense = np.linalg.eigvals(pm(y, 2.0, AC)[1])
        td = time.perf_counter() - t0
        for sigma in (-1.0, 1.0):
            J = Monodromy(pm, y, 2.0, AC)
            t0 = time.perf_counter()
            mu, _ = J.near(sigma, 4)
            ta = time.perf_counter() - t0
            err = max(np.abs(dense - m).min() for m in mu)
            print(
                f"n = {mm.n_dof}, σ = {sigma:+.0f}: max |μ_Arnoldi − μ_dense| = {err:.1e} "
                f"over the 4 nearest; {J.products} products, {ta:.2f} s (dense monodromy + "
                f"eig {td * 1e3:.0f} ms)"
            )


def tongue_on_meshes():
    """Mode 1's principal tongue traced on the 39- and 79-unknown meshes: its widths at
    several φac differ by the mesh error."""
    print("\n== mode 1's principal tongue traced on 39 and 79 unknowns (Ω 4:5, φac ≤ 0.05) ==")
    out = {}
    for ne in (5, 10):
        mm = dynamic_membrane(3.0, elements=ne, order=4)
        t0 = time.perf_counter()
        ch = stability_chart(mm, P, DC, (4.0, 5.0), 0.05, modes=1, orders=(1,), workers=1)
        t = ch.tongue(1, 1)
        out[mm.n_dof] = t
        print(
            f"n = {mm.n_dof}: tip {t.tip:.10f}, {t.evaluations} evaluations, "
            f"{time.perf_counter() - t0:.1f} s"
        )
    for a in (0.01, 0.02, 0.03, 0.04, 0.05):
        w39, w79 = out[39].width_at(a), out[79].width_at(a)
        if w39 is None or w79 is None:
            print(f"φac = {a:.2f}: not traced across on {'39' if w39 is None else '79'}")
            continue
        d = max(abs(w79[0] - w39[0]), abs(w79[1] - w39[1]))
        print(
            f"φac = {a:.2f}: 39 → {w39[0]:.8f}…{w39[1]:.8f}; 79 → {w79[0]:.8f}…"
            f"{w79[1]:.8f}; largest difference {d:.1e}"
        )


def main(quick=False):
    print(f"cores: {os.cpu_count()}")
    m = dynamic_membrane(3.0)
    print("\n== one Newton step (dynamics mesh, 39 unknowns, 78 tangent vectors) ==")
    print(f"{'Ω':>6} {'steps':>6} {'ms/step':>9} {'µs per time step':>17}")
    for om in (0.5, 1.0, 2.0, 4.557, 12.0):
        pm = PeriodMap(m, P, DC, omega_min=om)
        t = newton_step(pm, om)
        print(f"{om:>6.3f} {pm.steps:>6d} {t * 1e3:>9.2f} {t / pm.steps * 1e6:>17.1f}")
    mesh_scaling(quick)
    arnoldi_check(quick)
    if "--tongue" in sys.argv:  # minutes: the 79-unknown trace is ~4× the 39 one's cost
        tongue_on_meshes()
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
