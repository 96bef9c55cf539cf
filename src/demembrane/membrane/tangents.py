"""The variational equations of velocity Verlet: tangent vectors carried along a period map.

For shooting (`analyses.periodic`), the derivative of the discrete map (x₀, v₀) ↦ (x_N, v_N)
of `stepping.verlet` is propagated exactly, as tangent vectors (δx, δv) — the rows of dX,
dV — through each step:

    δv½ = δv + ½dt δa,   δx' = δx + dt δv½,   δf' = K(x') δx',
    undamped:  δa' = −M⁻¹δf',  δv' = δv½ + ½dt δa';
    damped:    (M + ½dt C) δv' = M δv½ − ½dt δf',  δa' = 2(δv' − δv½)/dt,

written v' = B1 v½ − B2 f' with B1 = (M + ½dt C)⁻¹M, B2 = ½dt (M + ½dt C)⁻¹ (B1 = I and
B2 = ½dt M⁻¹ without damping), and δa₀ = −M⁻¹(K δx₀ + C δv₀) at the start.  K is the exact
Hessian of the discrete energy (`kernels.assemble`), so with every unit vector as a start
the tangents at the end are the columns of the monodromy matrix of the map the state
follows.

Two ways to form the products, chosen by `kernel_args.Tangents.banded`:
- dense: K, C, M⁻¹, B1 and B2 as n × n matrices and one matrix product per step for all
  rows (BLAS-friendly; the cost per step is ~2m·n², m the number of rows);
- banded: each row multiplied by K and C in band form and solved with M (or M + ½dt C) by
  its banded Cholesky factor (`membrane.mass`), ~m·n·u per step (u the bandwidth).  This is
  the one for a few tangent vectors (the Jacobian-vector products of Newton–Krylov
  shooting, `analyses.krylov`) and for fine meshes, where the dense products grow as n³.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .kernels import FAST
from .mass import cho_solve, mass_solve


@nb.njit(cache=True, inline="always")
def band_to_dense(K, u, D):
    """D = the dense matrix of K in band form (u sub-diagonals)."""
    n = D.shape[0]
    for i in range(n):  # loops, not D[:, :] = 0: numba's array expressions are slower
        for j in range(n):
            D[i, j] = 0.0
    for j in range(n):
        for i in range(max(0, j - u), min(n, j + u + 1)):
            D[i, j] = K[u + i - j, j]


@nb.njit(cache=True, inline="always")
def band_times(K, u, x, y):
    """y = K x, K symmetric in full band form (``K[u + i − j, j] = K_ij``)."""
    n = x.size
    for i in range(n):
        s = 0.0
        for j in range(max(0, i - u), min(n, i + u + 1)):
            s += K[u + i - j, j] * x[j]
        y[i] = s


@nb.njit(cache=True, fastmath=FAST)
def tangent_start(t, u, mass, damping):
    """δa₀ = −(δx K + δv C) M⁻¹ for the rows of t.dX, t.dV (K, C and M⁻¹ symmetric)."""
    if t.banded:
        _banded_rows(t, u, 0.0, mass, damping, True)
        return
    dF = t.dX @ t.Kd  # K dense (`stepping.force_tangent`)
    if t.damped:
        dF += t.dV @ t.C
    t.dA[:, :] = -(dF @ t.Minv)


@nb.njit(cache=True, fastmath=FAST)
def tangent_drift(t, dt):
    """δv½ = δv + ½dt δa (into t.dV), δx' = δx + dt δv½: one pass over the rows (numba's
    whole-array expressions make temporaries and run several times slower)."""
    dX, dV, dA = t.dX, t.dV, t.dA
    h = 0.5 * dt
    for k in range(dX.shape[0]):
        for i in range(dX.shape[1]):
            w = dV[k, i] + h * dA[k, i]
            dV[k, i] = w
            dX[k, i] += dt * w


@nb.njit(cache=True, fastmath=FAST)
def tangent_kick(t, u, dt, mass, damping, drift):
    """δv' = B1 δv½ − B2 K δx' (t.K at x'), δa' = 2(δv' − δv½)/dt; with `drift`, then the
    next step's `tangent_drift` (in the same pass over the rows where the products are
    dense: one pass over dX, dV a step, and δa' is not stored).

    Banded: without damping δa' = −M⁻¹K δx', δv' = δv½ + ½dt δa'; with damping
    (M + ½dt C) δv' = M δv½ − ½dt K δx' by the kick's factor (`damping`, a `DampedKick`).
    """
    if t.banded:
        _banded_rows(t, u, dt, mass, damping, False)
        if drift:
            tangent_drift(t, dt)
        return
    dX, dVh, dA = t.dX, t.dV, t.dA
    # δx'·(K B2ᵀ), K dense (t.Kd, `stepping.force_tangent`): the n × n product first,
    # then one m × n × n product for the m rows (6n³ flops per step for the whole
    # monodromy, m = 2n, against 8n³ as (δx' K) B2ᵀ; BLAS beats a loop over K's band here)
    H = dX @ (t.Kd @ t.B2t)
    V = dVh @ t.B1t if t.damped else dVh
    c = 2.0 / dt
    h = 0.5 * dt
    # one pass: δv' = δv½ B1ᵀ − H, δa' = (2/dt)(δv' − δv½), then δv½ and δx' of the next step
    for k in range(H.shape[0]):
        if drift:
            for i in range(H.shape[1]):
                w = V[k, i] - H[k, i]
                w += h * (c * (w - dVh[k, i]))
                dVh[k, i] = w
                dX[k, i] += dt * w
        else:
            for i in range(H.shape[1]):
                w = V[k, i] - H[k, i]
                dA[k, i] = c * (w - dVh[k, i])
                dVh[k, i] = w


@nb.njit(cache=True, fastmath=FAST)
def _banded_rows(t, u, dt, mass, damping, start):
    """`tangent_start` (`start`) or `tangent_kick` row by row, K, M and C in band form."""
    n = t.dX.shape[1]
    f, g, tmp = np.empty(n), np.empty(n), np.empty(n)
    for k in range(t.dX.shape[0]):
        band_times(t.K, u, t.dX[k], f)
        if damping.damped and not start:  # (M + ½dt C) δv' = M δv½ − ½dt K δx'
            band_times(damping.M, u, t.dV[k], g)
            for i in range(n):
                g[i] -= 0.5 * dt * f[i]
            cho_solve(damping.U, damping.dU, damping.u, g, f, 0, 1, tmp)
            for i in range(n):
                t.dA[k, i] = (2.0 / dt) * (f[i] - t.dV[k, i])
                t.dV[k, i] = f[i]
            continue
        if damping.damped:  # δa₀ = −M⁻¹(K δx₀ + C δv₀)
            band_times(damping.C, u, t.dV[k], g)
            f += g
        mass_solve(mass, f, g, tmp)
        for i in range(n):
            t.dA[k, i] = -g[i]
            if not start:
                t.dV[k, i] += (0.5 * dt) * t.dA[k, i]
