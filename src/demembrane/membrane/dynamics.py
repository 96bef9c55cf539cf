"""Compiled pieces of the explicit time stepping of M ẍ + f(x; P, φ) = 0.

f = ∂Π/∂x is the exact residual of the discrete energy (see `kernels`) and M the
consistent mass.  Here: the force (`residual_branches`, fused with the material law and
with the Maxwell branches of `dissipative`) and M⁻¹ (`mass_solve`, per field: the
consistent mass couples no r to z).  The step itself, velocity Verlet (symplectic, second
order, stable for dt < 2/ω_max), is `dissipative.verlet`.  These loops live in `membrane`
rather than `solvers` because numba cannot cache a compiled integrator that takes a
compiled force function as an argument.  Built-in materials only: a material defined by
formula is rejected by `analyses.response.integrate` with a clear error.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ..materials.kernels import stress_point


@nb.njit(cache=True, inline="always")
def _fields(x, lam0, r, z):
    n = r.size
    r[0] = 0.0
    r[n - 1] = lam0
    z[n - 1] = 0.0
    z[0] = x[0]
    for k in range(1, n - 1):
        r[k] = x[2 * k - 1]
        z[k] = x[2 * k]


#: Floating-point licence for the hot loops: reassociation, contraction (FMA) and
#: reciprocal approximations, but not "no NaN/inf", so admissibility checks hold.
FAST = {"reassoc", "contract", "arcp"}


@nb.njit(cache=True, inline="always")
def _wrate(l1s, l2s, w1, w2, c):
    """d(w1, w2)/dt for w = ξ⁻²: dw/dt = −2w (1/ξ)dξ/dt, with c = 1/(6τ)."""
    a1 = l1s * w1
    a2 = l2s * w2
    a3 = 1.0 / (a1 * a2)
    return -2.0 * w1 * c * (2 * a1 - a2 - a3), -2.0 * w2 * c * (2 * a2 - a1 - a3)


@nb.njit(cache=True, fastmath=FAST)
def residual_branches(
    x,
    lam0,
    r,
    z,
    P,
    phi,
    model,
    params,
    eq_factor,
    mus,
    cs,
    w1,
    w2,
    Lo1,
    Lo2,
    dt,
    Rq,
    wq,
    Nq,
    dNq,
    p,
    Fr,
    Fz,
    out,
):
    """f = ∂Π/∂x at x with the equilibrium network scaled by `eq_factor` plus the branches.

    In the same pass: if dt > 0, each branch's w = ξ⁻² is advanced by Heun's method from
    the stretches of the last call (held in Lo1, Lo2; cs = 1/(6τ) per branch) to those of
    x, and Lo1, Lo2 are updated.  Returns False if a point is inadmissible: λ ≤ 0, or the
    stress kernel gives NaN (outside the material's domain, e.g. past the Gent lock).
    """
    _fields(x, lam0, r, z)
    ne, nq = Rq.shape
    nn = Fr.size
    Fr[:] = 0.0
    Fz[:] = 0.0
    nbr = mus.size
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
            W1, W2 = stress_point(model, params, l1, l2, phi)
            if not (np.isfinite(W1) and np.isfinite(W2)):  # outside the material's domain
                return False
            if eq_factor != 1.0:  # scale the network, not the dielectric term −φ²λ1λ2²
                W1 = eq_factor * W1 + (1.0 - eq_factor) * (-phi * phi * l1 * l2 * l2)
                W2 = eq_factor * W2 + (1.0 - eq_factor) * (-phi * phi * l2 * l1 * l1)
            if nbr:
                l1s = l1 * l1
                l2s = l2 * l2
                i1 = 1.0 / l1
                i2 = 1.0 / l2
                o1s = Lo1[e, q] ** 2
                o2s = Lo2[e, q] ** 2
                Lo1[e, q] = l1
                Lo2[e, q] = l2
                for b in range(nbr):
                    x1 = w1[b, e, q]
                    x2 = w2[b, e, q]
                    if dt > 0.0:
                        c = cs[b]
                        k1, m1 = _wrate(o1s, o2s, x1, x2, c)
                        k2, m2 = _wrate(l1s, l2s, x1 + dt * k1, x2 + dt * m1, c)
                        x1 += 0.5 * dt * (k1 + k2)
                        x2 += 0.5 * dt * (m1 + m2)
                        w1[b, e, q] = x1
                        w2[b, e, q] = x2
                    a1 = l1s * x1
                    a2 = l2s * x2
                    a3 = 1.0 / (a1 * a2)
                    W1 += mus[b] * (a1 - a3) * i1
                    W2 += mus[b] * (a2 - a3) * i2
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


@nb.njit(cache=True, inline="always")
def cho_solve_field(Ut, inv_diag, u, b, y, start, tmp):
    """Solve M_ff y_f = b_f for one field f (the entries start::2 of b and y).

    M_ff = UᵀU with U upper banded, stored transposed: Ut[j, u + i − j] = U[i, j],
    and the reciprocals of its diagonal in `inv_diag`.  The consistent mass
    couples no r to z, so each field has its own band of width p.
    """
    n = Ut.shape[0]
    for j in range(n):  # Uᵀ w = b
        s = b[start + 2 * j]
        for i in range(max(0, j - u), j):
            s -= Ut[j, u + i - j] * tmp[i]
        tmp[j] = s * inv_diag[j]
    for i in range(n - 1, -1, -1):  # U y = w
        s = tmp[i]
        for j in range(i + 1, min(n, i + u + 1)):
            s -= Ut[j, u + i - j] * tmp[j]
        tmp[i] = s * inv_diag[i]
        y[start + 2 * i] = tmp[i]


@nb.njit(cache=True, inline="always")
def dense_solve_field(Minv, b, y, start, tmp):
    """y_f = M_ff⁻¹ b_f by a dense product with the precomputed inverse (small fields)."""
    n = Minv.shape[0]
    for j in range(n):
        tmp[j] = b[start + 2 * j]
    for i in range(n):
        s = 0.0
        for j in range(n):
            s += Minv[i, j] * tmp[j]
        y[start + 2 * i] = s


@nb.njit(cache=True, inline="always")
def mass_solve(Uz, dz, Ur, dr, u, dense, b, y, tmp):
    """y = M⁻¹ b with z dofs at even and r dofs at odd indices.

    With `dense`, Uz and Ur are the inverses of the field blocks (fastest for
    small meshes); otherwise their banded Cholesky factors (linear in n).
    """
    if dense:
        dense_solve_field(Uz, b, y, 0, tmp)
        dense_solve_field(Ur, b, y, 1, tmp)
    else:
        cho_solve_field(Uz, dz, u, b, y, 0, tmp)
        cho_solve_field(Ur, dr, u, b, y, 1, tmp)
