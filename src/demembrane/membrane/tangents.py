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
follows.  The products are dense (2n tangent vectors of n entries, `kernel_args.Tangents`).
"""

from __future__ import annotations

import numba as nb

from .kernels import FAST


@nb.njit(cache=True, inline="always")
def band_to_dense(K, u, D):
    """D = the dense matrix of K in band form (u sub-diagonals)."""
    n = D.shape[0]
    D[:, :] = 0.0
    for j in range(n):
        for i in range(max(0, j - u), min(n, j + u + 1)):
            D[i, j] = K[u + i - j, j]


@nb.njit(cache=True, fastmath=FAST)
def tangent_start(t, u):
    """δa₀ = −(δx K + δv C) M⁻¹ for the rows of t.dX, t.dV (K, C and M⁻¹ symmetric)."""
    band_to_dense(t.K, u, t.Kd)
    dF = t.dX @ t.Kd
    if t.damped:
        dF += t.dV @ t.C
    t.dA[:, :] = -(dF @ t.Minv)


@nb.njit(cache=True, fastmath=FAST)
def tangent_drift(t, dt):
    """δv½ = δv + ½dt δa (into t.dV), δx' = δx + dt δv½."""
    dV = t.dV
    dX = t.dX
    dV[:, :] = dV + (0.5 * dt) * t.dA
    dX += dt * dV


@nb.njit(cache=True, fastmath=FAST)
def tangent_kick(t, u, dt):
    """δv' = B1 δv½ − B2 K δx' (t.K at x'), δa' = 2(δv' − δv½)/dt."""
    band_to_dense(t.K, u, t.Kd)
    dVh = t.dV
    dVn = (dVh @ t.B1t if t.damped else dVh) - (t.dX @ t.Kd) @ t.B2t
    t.dA[:, :] = (2.0 / dt) * (dVn - dVh)
    dVh[:, :] = dVn
