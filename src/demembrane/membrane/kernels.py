"""Compiled element loops of the axisymmetric membrane (numba, cache=True).

Per unit 2πμHA², the potential energy is (docs/model.md)

    Π[r, z] = ∫₀¹ Ŵ(λ1, λ2; φ) R dR + ½ P ∫₀¹ r² z' dR,

with λ1 = √(r'² + z'²) (eq 1) and λ2 = r/R (eq 2); the second term is −p·v
(eq 3).  With g(a, b, r) = Ŵ(√(a² + b²), r/R) R + ½ P r² b the density in
a = r', b = z', the residual is ∂Π/∂x and the tangent ∂²Π/∂x², both exact
derivatives of the discrete energy.  The tangent is stored in LAPACK band
form: ``band[u + i - j, j] = K[i, j]``.
"""

from __future__ import annotations

import numba as nb
import numpy as np

#: Floating-point licence for the hot loops of the time stepping: reassociation,
#: contraction (FMA) and reciprocal approximations, but not "no NaN/inf", so
#: admissibility checks hold.
FAST = {"reassoc", "contract", "arcp"}


@nb.njit(cache=True, inline="always")
def fields(x, lam0, r, z):
    """Nodal r and z (into `r`, `z`) of the state vector x, with the boundary values
    r(0) = 0, r(1) = λ0 = `lam0`, z(1) = 0 (`Membrane.fields`, compiled)."""
    n = r.size
    r[0] = 0.0
    r[n - 1] = lam0
    z[n - 1] = 0.0
    z[0] = x[0]
    for k in range(1, n - 1):
        r[k] = x[2 * k - 1]
        z[k] = x[2 * k]


@nb.njit(cache=True)
def gauss_state(r, z, Rq, Nq, dNq, p):
    """r, r', z' and the stretches λ1, λ2 at every Gauss point.

    Returns arrays of shape (elements, nq): rq, a = ∂r/∂R, b = ∂z/∂R, l1, l2.
    """
    ne, nq = Rq.shape
    rq = np.zeros((ne, nq))
    a = np.zeros((ne, nq))
    b = np.zeros((ne, nq))
    for e in range(ne):
        n0 = e * p
        for q in range(nq):
            sr = 0.0
            sa = 0.0
            sb = 0.0
            for k in range(p + 1):
                sr += Nq[q, k] * r[n0 + k]
                sa += dNq[e, q, k] * r[n0 + k]
                sb += dNq[e, q, k] * z[n0 + k]
            rq[e, q] = sr
            a[e, q] = sa
            b[e, q] = sb
    l1 = np.sqrt(a * a + b * b)
    l2 = rq / Rq
    return rq, a, b, l1, l2


@nb.njit(cache=True)
def energy(hat, rq, b, Rq, wq, P):
    """Π = Σ_q w_q (Ŵ R + ½ P r² z') at Gauss points (units 2πμHA²)."""
    ne, nq = Rq.shape
    s = 0.0
    for e in range(ne):
        for q in range(nq):
            k = e * nq + q
            s += wq[e, q] * (hat[k, 0] * Rq[e, q] + 0.5 * P * rq[e, q] ** 2 * b[e, q])
    return s


@nb.njit(cache=True)
def assemble(hat, rq, a, b, l1, Rq, wq, Nq, dNq, p, P, dof_r, dof_z, res, band, u, tangent):
    """Residual ∂Π/∂x into `res` and, if `tangent`, ∂²Π/∂x² into `band`.

    `dof_r[n]`, `dof_z[n]` give the free-dof index of node n's r and z, or −1
    where a boundary condition fixes it (r(0) = 0, r(1) = λ0, z(1) = 0).
    """
    ne, nq = Rq.shape
    res[:] = 0.0
    if tangent:
        band[:, :] = 0.0
    loc_r = np.empty(p + 1, np.int64)
    loc_z = np.empty(p + 1, np.int64)
    for e in range(ne):
        n0 = e * p
        for k in range(p + 1):
            loc_r[k] = dof_r[n0 + k]
            loc_z[k] = dof_z[n0 + k]
        for q in range(nq):
            k = e * nq + q
            w = wq[e, q]
            R = Rq[e, q]
            W1 = hat[k, 1]
            W2 = hat[k, 2]
            L = l1[e, q]
            A = a[e, q]
            B = b[e, q]
            rr = rq[e, q]
            # first derivatives of g
            ga = R * W1 * A / L
            gb = R * W1 * B / L + 0.5 * P * rr * rr
            gr = W2 + P * rr * B
            for i in range(p + 1):
                Ni = Nq[q, i]
                dNi = dNq[e, q, i]
                if loc_r[i] >= 0:
                    res[loc_r[i]] += w * (ga * dNi + gr * Ni)
                if loc_z[i] >= 0:
                    res[loc_z[i]] += w * gb * dNi
            if not tangent:
                continue
            W11 = hat[k, 3]
            W12 = hat[k, 4]
            W22 = hat[k, 5]
            L2 = L * L
            L3 = L2 * L
            gaa = R * (W11 * A * A / L2 + W1 * B * B / L3)
            gab = R * (W11 * A * B / L2 - W1 * A * B / L3)
            gbb = R * (W11 * B * B / L2 + W1 * A * A / L3)
            gar = W12 * A / L
            gbr = W12 * B / L + P * rr
            grr = W22 / R + P * B
            for i in range(p + 1):
                Ni = Nq[q, i]
                dNi = dNq[e, q, i]
                ri = loc_r[i]
                zi = loc_z[i]
                for j in range(p + 1):
                    Nj = Nq[q, j]
                    dNj = dNq[e, q, j]
                    rj = loc_r[j]
                    zj = loc_z[j]
                    if ri >= 0 and rj >= 0:
                        band[u + ri - rj, rj] += w * (
                            gaa * dNi * dNj + gar * (dNi * Nj + Ni * dNj) + grr * Ni * Nj
                        )
                    if ri >= 0 and zj >= 0:
                        band[u + ri - zj, zj] += w * (gab * dNi * dNj + gbr * Ni * dNj)
                    if zi >= 0 and rj >= 0:
                        band[u + zi - rj, rj] += w * (gab * dNi * dNj + gbr * dNi * Nj)
                    if zi >= 0 and zj >= 0:
                        band[u + zi - zj, zj] += w * gbb * dNi * dNj


@nb.njit(cache=True)
def assemble_mass(Rq, wq, Nq, p, dof_r, dof_z, band, u, factor):
    """Consistent mass (1 + mₑ) ∫ NᵢNⱼ R dR for r and z, in band form."""
    ne, nq = Rq.shape
    band[:, :] = 0.0
    for e in range(ne):
        n0 = e * p
        for q in range(nq):
            w = wq[e, q] * Rq[e, q] * factor
            for i in range(p + 1):
                for j in range(p + 1):
                    m = w * Nq[q, i] * Nq[q, j]
                    ri = dof_r[n0 + i]
                    rj = dof_r[n0 + j]
                    zi = dof_z[n0 + i]
                    zj = dof_z[n0 + j]
                    if ri >= 0 and rj >= 0:
                        band[u + ri - rj, rj] += m
                    if zi >= 0 and zj >= 0:
                        band[u + zi - zj, zj] += m
