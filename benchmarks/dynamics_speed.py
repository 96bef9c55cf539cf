"""Dynamics benchmark: step cost, amplitude accuracy against mesh, the 200-point sweep,
and the same scheme written with NumPy.

Prints figures; asserts nothing.  Run: python benchmarks/dynamics_speed.py [--quick]
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np
from scipy.linalg import cho_solve_banded

import demembrane as dm
from demembrane.analyses.integrate import integrate
from demembrane.analyses.load_history import LoadHistory
from demembrane.analyses.response import dynamic_membrane, respond
from demembrane.analyses.sweep import sweep
from demembrane.analyses.time_steps import STEPS_PER_PERIOD, stable_time_step

CASE = (0.1, 0.1, 0.01)  # P, φdc, φac of the paper's §6


def step_cost(m, repeats=7, duration=100.0):
    loads = LoadHistory.sinusoidal(CASE[0], CASE[1], CASE[2], 2.0)
    integrate(m, loads, 1.0)
    best = np.inf
    for _ in range(repeats):
        tr = integrate(m, loads, duration)
        best = min(best, tr.stats["step_us"])
    return best, tr.stats["steps"], tr.dt


def numpy_verlet(m, duration):
    """The same velocity Verlet, with the force and the mass solve in NumPy/SciPy."""
    mesh = m.mesh
    P, phi, ac, Om = CASE[0], CASE[1], CASE[2], 2.0
    x = dm.solve_equilibrium(m, P, phi).x.copy()
    v = np.zeros_like(x)
    dt = stable_time_step(m, x, P, phi)[0]
    n = int(np.ceil(duration / dt))
    M = m.mass()
    u = m.bandwidth
    cb = np.linalg.cholesky(_dense(M, u)).T  # upper factor, dense → band below
    U = np.zeros((u + 1, x.size))
    for d in range(u + 1):
        U[u - d, d:] = np.diagonal(cb, d)
    conn = mesh.conn
    W, R, Nq, dN = mesh.wq, mesh.Rq, mesh.Nq, mesh.dNq

    def force(x, phi):
        r, z = m.fields(x)
        re, ze = r[conn], z[conn]
        rr = re @ Nq.T
        A = np.einsum("eqk,ek->eq", dN, re)
        B = np.einsum("eqk,ek->eq", dN, ze)
        L = np.hypot(A, B)
        l2 = rr / R
        s1 = L - L**-3 * l2**-2 - phi**2 * L * l2**2
        s2 = l2 - l2**-3 * L**-2 - phi**2 * l2 * L**2
        ga = W * R * s1 * A / L
        gb = W * (R * s1 * B / L + 0.5 * P * rr**2)
        gr = W * (s2 + P * rr * B)
        fr = np.einsum("eq,eqk->ek", ga, dN) + gr @ Nq
        fz = np.einsum("eq,eqk->ek", gb, dN)
        Fr = np.zeros(mesh.n_nodes)
        Fz = np.zeros(mesh.n_nodes)
        np.add.at(Fr, conn, fr)
        np.add.at(Fz, conn, fz)
        return m.pack(Fr, Fz)

    a = -cho_solve_banded((U, False), force(x, phi))
    t0 = time.perf_counter()
    for k in range(n):
        v += 0.5 * dt * a
        x += dt * v
        a = -cho_solve_banded((U, False), force(x, phi + ac * np.sin(Om * (k + 1) * dt)))
        v += 0.5 * dt * a
    return (time.perf_counter() - t0) / n * 1e6, x


def _dense(M, u):
    from demembrane.solvers.banded import to_dense

    return to_dense(M, u)


def main(quick=False):
    print(f"cores: {os.cpu_count()}")
    m = dynamic_membrane(3.0)
    print(f"\n1. compiled step cost (best of 7), dynamics mesh {m.elements} x {m.order}")
    us, steps, dt = step_cost(m)
    print(f"   {m.n_dof} unknowns: {us:.2f} us per step (dt = {dt:.4g}); target <= 1.5 us")
    print("   growth with unknowns (order 4): us per step / unknowns")
    for ne in (5, 10, 20, 40, 80):
        mm = dm.Membrane(3.0, elements=ne, order=4, quadrature=5)
        c, _, _ = step_cost(mm, repeats=3, duration=20.0)
        print(
            f"   {mm.n_dof:>5} unknowns: {c:7.2f} us/step, {c / mm.n_dof * 1e3:6.1f} ns per "
            "unknown-step"
        )

    print("\n2. the same scheme in NumPy (same mesh, same dt)")
    us_np, x_np = numpy_verlet(m, 10.0 if quick else 30.0)
    print(f"   NumPy: {us_np:.1f} us per step -> compiled kernel is {us_np / us:.0f}x faster")

    print("\n3. displacement-amplitude accuracy over a 24-point sweep (fixed dt = 0.004)")
    oms = np.linspace(0.5, 12.0, 24)

    def amps(mm):
        rs = [respond(mm, *CASE, om, 300.0, dt=0.004) for om in oms]
        return np.array([r.amplitude for r in rs]), np.array([r.stretch_amplitude for r in rs])

    if not quick:
        ref = amps(dm.Membrane(3.0, elements=12, order=4))
        for ne, p, q in ((4, 4, 5), (5, 4, 5), (6, 4, 5), (8, 4, 5)):
            a, s = amps(dm.Membrane(3.0, elements=ne, order=p, quadrature=q))
            ea, es = np.abs(a / ref[0] - 1), np.abs(s / ref[1] - 1)
            tag = "  <- default" if (ne, p) == (m.elements, m.order) else ""
            print(
                f"   {ne} x {p}: amplitude error median {np.median(ea):.1e}, 90% "
                f"{np.percentile(ea, 90):.1e}, max {ea.max():.1e}; stretch median "
                f"{np.median(es):.1e}{tag}"
            )

    print("\n4. the 200-frequency sweep, T = 300, all cores (local process pool)")
    oms = np.linspace(0.5, 12.0, 200)
    dt_stable = stable_time_step(m, dm.solve_equilibrium(m, *CASE[:2]).x, *CASE[:2])[0]
    for spp in (STEPS_PER_PERIOD, 40):
        t = time.perf_counter()
        s = sweep(m, *CASE, oms, 300.0, progress=False, steps_per_period=spp)
        wall = time.perf_counter() - t
        steps = sum(int(np.ceil(300.0 / min(dt_stable, 2 * np.pi / (spp * om)))) for om in oms)
        print(
            f"   {spp} steps per AC period: {wall:.1f} s wall ({s.stats['elapsed_s']:.1f} s in "
            f"the pool), {steps / 1e6:.1f} M steps; target <= 20 s"
        )
    steps_total = 200 * int(np.ceil(300.0 / dt))
    print(
        f"   NumPy estimate for the same work on one core: {steps_total * us_np * 1e-6:.0f} s"
        f" ({steps_total * us_np * 1e-6 / wall:.0f}x the sweep's wall time)"
    )


def period_map_cost(repeats=7):
    """µs per step of one period-map pass on the dynamics mesh at the paper's §6 loads
    (Ω = 4.3, φac = 0.02, from the static state plus 0.01 of the first mode): carrying the
    2n tangent vectors of the monodromy (dense products) and carrying none."""
    from demembrane.analyses.period_map import PeriodMap

    P, phi, ac, om = CASE[0], CASE[1], 0.02, 4.3
    pm = PeriodMap(dm.MembraneSpec(3.0, mesh="dynamics"), P, phi, omega_min=om)
    y = pm.static_state()
    y[: pm.n] += 0.01 * pm.modes[:, 0]
    for tangent in (True, False):
        pm(y, om, ac, tangent=tangent)
        best = np.inf
        for _ in range(repeats):
            t = time.perf_counter()
            pm(y, om, ac, tangent=tangent)
            best = min(best, time.perf_counter() - t)
        what = f"{2 * pm.n} tangent vectors" if tangent else "no tangents"
        print(f"   {what:18s} {best / pm.steps * 1e6:6.2f} us/step ({pm.steps} steps a pass)")


def dissipative_cost():
    """Viscoelastic (three branches) and damped steps against the elastic step, same mesh."""
    from demembrane.membrane.dissipation import Damping, Viscoelastic

    m = dynamic_membrane(3.0)
    loads = LoadHistory.sinusoidal(CASE[0], CASE[1], CASE[2], 2.0)
    ve = Viscoelastic(0.61, (1.04, 1.06, 0.43), (209.6, 2263.9, 21137.7))
    runs = {
        "elastic": {},
        "viscoelastic (3 branches)": {"viscoelastic": ve},
        "damped (Rayleigh)": {"damping": Damping(0.05, kind="rayleigh", mode=3)},
        "viscoelastic + damped": {"viscoelastic": ve, "damping": Damping(0.05)},
    }
    best = {}
    for name, kw in runs.items():
        integrate(m, loads, 1.0, dt=0.005, **kw)
        best[name] = min(
            integrate(m, loads, 100.0, dt=0.005, **kw).stats["step_us"] for _ in range(5)
        )
    for name, us in best.items():
        print(f"   {name:28s} {us:6.2f} us/step  ({us / best['elastic']:.2f}x elastic)")


if __name__ == "__main__":
    main("--quick" in sys.argv)
    print("\n5. dissipative steps (best of 5, same dt = 0.005)")
    dissipative_cost()
    print("\n6. one period-map pass, dynamics mesh (best of 7)")
    period_map_cost()
