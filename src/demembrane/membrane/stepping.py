"""The compiled time step of M ẍ + f(x; P, φ) = 0 for one material law: velocity Verlet,
written once, for trajectories and for the period map.

One step from (x_n, v_n, a_n):

    v½ = v_n + ½dt a_n,   x_{n+1} = x_n + dt v½,   f_{n+1} = f(x_{n+1}; P_{n+1}, φ_{n+1}),

then the end-of-step kick: without damping a_{n+1} = −M⁻¹f_{n+1}, v_{n+1} = v½ + ½dt a_{n+1}
(symplectic, second order, stable for dt < 2/ω_max); with Rayleigh damping C = αM + βK₀
(K₀ the tangent at the initial equilibrium) the kick is solved implicitly,

    (M + ½dt C) v_{n+1} = M v½ − ½dt f_{n+1},   a_{n+1} = 2(v_{n+1} − v½)/dt,

second order, and unconditionally stable in the damping term; M⁻¹ and the solve with
M + ½dt C are `membrane.mass`.  f = ∂Π/∂x is the exact residual of the discrete energy
(`membrane.kernels`), from the nominal stresses of the material's `stress` at the Gauss
points, with the Maxwell branches of finite viscoelasticity (`membrane.maxwell`) fused in
(`force_branches`).  For the period map the same steps also carry tangent vectors
(`membrane.tangents`), with the tangent K = ∂²Π/∂x² from the material's `hat_points`
(`force_tangent`), so the map and its derivative are those of the dynamics a trajectory
follows.

The material law comes in through the single import line of the point kernel below
(`materials.point`): this module is compiled as it stands for the built-in laws, and
`membrane.integrator` compiles a copy of it, with that line pointing at a formula's
generated point module, for a formula material.  So every import here is absolute.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from demembrane.materials.kernels import hat_points, stress
from demembrane.membrane.kernel_args import Branches, TrajectoryWork
from demembrane.membrane.kernels import FAST, assemble, fields, gauss_state
from demembrane.membrane.mass import cho_solve, mass_solve, start_acceleration
from demembrane.membrane.maxwell import viscoelastic_stresses, xi_from_w
from demembrane.membrane.tangents import tangent_drift, tangent_kick, tangent_start


@nb.njit(cache=True, fastmath=FAST)
def force_branches(law, mesh, br, P, phi, dt, x, work):
    """f = ∂Π/∂x at x into ``work.f``, with the equilibrium network and the branches `br`.

    The branches' w = ξ⁻² are advanced over dt in the same pass (`maxwell`; none for
    dt = 0).  Returns False if a point is inadmissible: λ ≤ 0, or the material's stress
    is NaN there (outside its domain, e.g. past the Gent lock).
    """
    r, z, Fr, Fz, out = work.r, work.z, work.Fr, work.Fz, work.f
    fields(x, mesh.lam0, r, z)
    Rq, wq, Nq, dNq, p = mesh.Rq, mesh.wq, mesh.Nq, mesh.dNq, mesh.p
    ne, nq = Rq.shape
    nn = Fr.size
    Fr[:] = 0.0
    Fz[:] = 0.0
    for e in range(ne):
        n0 = e * p
        for q in range(nq):
            rr = 0.0
            A = 0.0
            B = 0.0
            for k in range(p + 1):
                rr += Nq[q, k] * r[n0 + k]
                A += dNq[e, q, k] * r[n0 + k]
                B += dNq[e, q, k] * z[n0 + k]
            R = Rq[e, q]
            l1 = np.sqrt(A * A + B * B)
            l2 = rr / R
            if not (l1 > 0.0 and l2 > 0.0):
                return False
            W1, W2 = stress(law, l1, l2, phi)
            if not (np.isfinite(W1) and np.isfinite(W2)):  # outside the material's domain
                return False
            W1, W2 = viscoelastic_stresses(br, e, q, l1, l2, phi, dt, W1, W2)
            w = wq[e, q]
            c1 = w * R * W1 / l1
            ga = c1 * A
            gb = c1 * B + 0.5 * w * P * rr * rr
            gr = w * (W2 + P * rr * B)
            for k in range(p + 1):
                Fr[n0 + k] += ga * dNq[e, q, k] + gr * Nq[q, k]
                Fz[n0 + k] += gb * dNq[e, q, k]
    out[0] = Fz[0]
    for k in range(1, nn - 1):
        out[2 * k - 1] = Fr[k]
        out[2 * k] = Fz[k]
    return True


@nb.njit(cache=True)
def force_tangent(law, mesh, P, phi, x, t):
    """The tangent K = ∂²Π/∂x² at x into ``t.K`` (band form, u sub-diagonals) for banded
    tangents, else into the dense ``t.Kd``, with the residual into ``t.f`` (`Tangents`).
    Returns False for an inadmissible state (a stretch ≤ 0, or a point outside the
    material's domain)."""
    fields(x, mesh.lam0, t.r, t.z)
    rq, a, b, l1, l2 = gauss_state(t.r, t.z, mesh.Rq, mesh.Nq, mesh.dNq, mesh.p)
    hat = t.hat
    hat_points(law, l1.reshape(-1), l2.reshape(-1), phi, hat)
    for k in range(hat.shape[0]):
        if not np.isfinite(hat[k, 0]):
            return False
    assemble(
        hat,
        rq,
        a,
        b,
        l1,
        mesh.Rq,
        mesh.wq,
        mesh.Nq,
        mesh.dNq,
        mesh.p,
        P,
        mesh.dof_r,
        mesh.dof_z,
        t.f,
        t.K if t.banded else t.Kd,
        mesh.u if t.banded else -1,
        t.on,  # a runtime True, not a literal: `assemble` compiles once for both uses
    )
    return True


@nb.njit(cache=True, fastmath=FAST)
def verlet(law, mesh, mass, damping, maxwell, loads, record, tangents, x, v, dt):
    """Velocity Verlet from (x, v) under the loads P[k], φ[k] at t = t0 + k·dt.

    law: the material's `Law`; mesh: `MeshArrays`; mass: `MassInverse`; damping:
    `DampedKick` (`damped` False for none); maxwell: `MaxwellState` (no branches for empty
    `mus`; its ξ arrays end as the final internal state); loads: `LoadSamples`; record:
    `Recording` (z(0) and r'(0) at every step, x and v every `sample_every` steps);
    tangents: `Tangents` for a period map (the rows of dX, dV are carried along), or None
    for a trajectory (numba then prunes every tangent branch: a trajectory compiles none
    of the tangent kernels).
    The acceleration at the start is −M⁻¹(f + C v).  (x, v) end as the final state.
    Returns the number of steps done (fewer if a state became inadmissible: x is then
    that state).
    """
    n = x.size
    ne, nq = mesh.Rq.shape
    nn = ne * mesh.p + 1
    br = Branches(
        maxwell.eq_factor,
        maxwell.mus,
        1.0 / (6.0 * maxwell.taus),
        1.0 / maxwell.xi1**2,
        1.0 / maxwell.xi2**2,
        np.zeros((ne, nq)),  # the stretches of the last force call (set by the first)
        np.zeros((ne, nq)),
    )
    work = TrajectoryWork(
        np.empty(nn),
        np.empty(nn),
        np.empty(nn),
        np.empty(nn),
        np.empty(n),
        np.empty(n),
        np.empty(n),
        np.empty(n),
    )
    P, phi = loads.P, loads.phi
    if not force_branches(law, mesh, br, P[0], phi[0], 0.0, x, work):
        return 0
    if tangents is not None and not force_tangent(law, mesh, P[0], phi[0], x, tangents):
        return 0
    f, tmp, rhs, vnew, r = work.f, work.tmp, work.rhs, work.vnew, work.r
    a = np.empty(n)
    start_acceleration(mass, damping, f, v, a, rhs, tmp)
    if tangents is not None:
        tangent_start(tangents, mesh.u, mass, damping)
    apex, stretch, sample_every, samples, vsamples = record
    dN0, p, u = mesh.dN0, mesh.p, mesh.u
    damped, U, dU, ua, M = damping.damped, damping.U, damping.dU, damping.u, damping.M
    nsteps = P.size - 1
    for k in range(nsteps + 1):
        apex[k] = x[0]
        st = 0.0
        for j in range(p + 1):
            st += dN0[j] * r[j]
        stretch[k] = st
        if k % sample_every == 0:
            samples[k // sample_every, :] = x
            vsamples[k // sample_every, :] = v
        if k == nsteps:
            break
        for i in range(n):
            v[i] += 0.5 * dt * a[i]
            x[i] += dt * v[i]
        if tangents is not None and k == 0:
            tangent_drift(tangents, dt)  # the later steps' drifts come with the kick before
        if not force_branches(law, mesh, br, P[k + 1], phi[k + 1], dt, x, work):
            return k
        if tangents is not None and not force_tangent(law, mesh, P[k + 1], phi[k + 1], x, tangents):
            return k
        if damped:
            # (M + ½dt C) v_{n+1} = M v½ − ½dt f_{n+1}
            for i in range(n):
                acc = 0.0
                for j in range(max(0, i - ua), min(n, i + ua + 1)):
                    acc += M[ua + i - j, j] * v[j]
                rhs[i] = acc - 0.5 * dt * f[i]
            cho_solve(U, dU, ua, rhs, vnew, 0, 1, tmp)
            for i in range(n):
                a[i] = 2.0 * (vnew[i] - v[i]) / dt
                v[i] = vnew[i]
        else:
            mass_solve(mass, f, a, tmp)
            for i in range(n):
                a[i] = -a[i]
                v[i] += 0.5 * dt * a[i]
        if tangents is not None:
            tangent_kick(tangents, u, dt, mass, damping, k + 1 < nsteps)
    xi_from_w(br, maxwell.xi1, maxwell.xi2)
    return nsteps
