"""The compiled period map of the membrane and its derivative (the variational equations).

For shooting (`analyses.periodic`): velocity Verlet — the time step of `dissipative.verlet`,
with the same implicit end-of-step kick under Rayleigh damping C = αM + βK₀ — under
P constant and φ(t) = φdc + φac sin Ωt (eq 24), from a state (x₀, v₀) at t₀ over `nsteps`
steps, together with the exact derivative of that discrete map, propagated as tangent
vectors (δx, δv):

    δv½ = δv + ½dt δa,   δx' = δx + dt δv½,   δf' = K(x', t') δx',
    undamped:  δa' = −M⁻¹δf',  δv' = δv½ + ½dt δa';
    damped:    (M + ½dt C) δv' = M δv½ − ½dt δf',  δa' = 2(δv' − δv½)/dt.

With every unit vector as a start, the tangents at the end are the columns of the monodromy
matrix of the discrete map, so Newton on x(T) − x(0) converges quadratically and the Floquet
multipliers are those of the map itself.  The tangent K is the exact Hessian of the
discrete energy (`kernels.assemble`), so this map is the derivative of the same flow that
`integrate` steps.  Built-in materials only.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ..materials.kernels import hat_points
from .dynamics import FAST, _fields
from .kernels import assemble, gauss_state


@nb.njit(cache=True)
def force_tangent(
    x, lam0, P, phi, model, params, Rq, wq, Nq, dNq, p, dof_r, dof_z, u, r, z, hat, f, K, tangent
):
    """f = ∂Π/∂x and, if `tangent`, K = ∂²Π/∂x² (band form, u sub-diagonals) at x.

    Returns False for an inadmissible state (a stretch ≤ 0, or a Gent lock).
    """
    _fields(x, lam0, r, z)
    rq, a, b, l1, l2 = gauss_state(r, z, Rq, Nq, dNq, p)
    hat_points(model, params, l1.reshape(-1), l2.reshape(-1), phi, hat)
    for k in range(hat.shape[0]):
        if not np.isfinite(hat[k, 0]):
            return False
    assemble(hat, rq, a, b, l1, Rq, wq, Nq, dNq, p, P, dof_r, dof_z, f, K, u, tangent)
    return True


@nb.njit(cache=True, inline="always")
def _band_to_dense(K, u, D):
    n = D.shape[0]
    D[:, :] = 0.0
    for j in range(n):
        for i in range(max(0, j - u), min(n, j + u + 1)):
            D[i, j] = K[u + i - j, j]


@nb.njit(cache=True, fastmath=FAST)
def period_map(
    x,
    v,
    dX,
    dV,
    t0,
    dt,
    nsteps,
    P,
    dc,
    ac,
    omega,
    lam0,
    model,
    params,
    Rq,
    wq,
    Nq,
    dNq,
    p,
    dof_r,
    dof_z,
    u,
    Minv,
    C,
    B1,
    B2,
    damped,
    apex,
    states,
):
    """Advance (x, v) and the tangent vectors (rows of dX, dV) by `nsteps` steps from t₀.

    φ(t) = dc + ac·sin(Ωt).  Dense n×n matrices: Minv = M⁻¹, C the damping matrix, and
    the end-of-step kick v' = B1 v½ − B2 f' with B1 = (M + ½dt C)⁻¹M, B2 = ½dt (M + ½dt C)⁻¹
    (B1 = I and B2 = ½dt M⁻¹ without damping, when B1 is not used).  The acceleration at
    the start is −M⁻¹(f + Cv), consistent with the damped kick, so the map depends on
    (x, v) alone.  The tangents go through as matrix products.  Records z(0) at every step
    in `apex` (nsteps + 1 values), and x at every step in the rows of `states` if it has
    nsteps + 1 rows (pass no rows otherwise).  Pass dX with no rows for the state alone.
    Returns the number of steps done (fewer if the state became inadmissible: a stretch
    ≤ 0, or the stress kernel's NaN outside the material's domain).
    """
    n = x.size
    m = dX.shape[0]
    ne, nq = Rq.shape
    nn = ne * p + 1
    r = np.empty(nn)
    z = np.empty(nn)
    hat = np.empty((ne * nq, 6))
    f = np.empty(n)
    K = np.zeros((2 * u + 1, n))
    Kd = np.zeros((n, n))
    tang = m > 0
    phi = dc + ac * np.sin(omega * t0)
    if not force_tangent(
        x, lam0, P, phi, model, params, Rq, wq, Nq, dNq, p, dof_r, dof_z, u, r, z, hat, f, K, tang
    ):
        return 0
    # a0 = −M⁻¹(f + C v), δa0 = −M⁻¹(K δx + C δv)  (Minv, K, C symmetric)
    a = -(Minv @ (f + C @ v)) if damped else -(Minv @ f)
    if tang:
        _band_to_dense(K, u, Kd)
        dF = dX @ Kd
        if damped:
            dF += dV @ C
        dA = -(dF @ Minv)
    else:
        dA = np.zeros((0, n))
    B1t = np.ascontiguousarray(B1.T)
    B2t = np.ascontiguousarray(B2.T)
    keep = states.shape[0] == nsteps + 1
    apex[0] = x[0]
    if keep:
        states[0, :] = x
    for k in range(nsteps):
        vh = v + 0.5 * dt * a
        x += dt * vh
        phi = dc + ac * np.sin(omega * (t0 + (k + 1) * dt))
        if not force_tangent(
            x,
            lam0,
            P,
            phi,
            model,
            params,
            Rq,
            wq,
            Nq,
            dNq,
            p,
            dof_r,
            dof_z,
            u,
            r,
            z,
            hat,
            f,
            K,
            tang,
        ):
            return k
        vn = (B1 @ vh if damped else vh) - B2 @ f
        a = (2.0 / dt) * (vn - vh)
        v[:] = vn
        if tang:
            dVh = dV + (0.5 * dt) * dA
            dX += dt * dVh
            _band_to_dense(K, u, Kd)
            dVn = (dVh @ B1t if damped else dVh) - (dX @ Kd) @ B2t
            dA = (2.0 / dt) * (dVn - dVh)
            dV[:, :] = dVn
        apex[k + 1] = x[0]
        if keep:
            states[k + 1, :] = x
    return nsteps
