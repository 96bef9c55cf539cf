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

    Returns arrays of shape (elements, nq): rq, a = ∂r/∂R, b = ∂z/∂R, l1, l2.  (One loop,
    no whole-array expressions: numba makes a temporary for each, slowly.)
    """
    ne, nq = Rq.shape
    rq = np.empty((ne, nq))
    a = np.empty((ne, nq))
    b = np.empty((ne, nq))
    l1 = np.empty((ne, nq))
    l2 = np.empty((ne, nq))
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
            l1[e, q] = np.sqrt(sa * sa + sb * sb)
            l2[e, q] = sr / Rq[e, q]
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
    """Residual ∂Π/∂x into `res` and, if `tangent`, ∂²Π/∂x² into `band`: in band form
    (u sub-diagonals), or for u = −1 the dense n × n matrix (the time stepping's dense
    tangent products, `membrane.tangents`).

    `dof_r[n]`, `dof_z[n]` give the free-dof index of node n's r and z, or −1
    where a boundary condition fixes it (r(0) = 0, r(1) = λ0, z(1) = 0).  Each element's
    entries are summed over its Gauss points in local arrays (`_point_tangent`), then
    scattered once.
    """
    ne, nq = Rq.shape
    m = p + 1
    for i in range(res.size):
        res[i] = 0.0
    if tangent:
        for i in range(band.shape[0]):
            for j in range(band.shape[1]):
                band[i, j] = 0.0
    fr = np.empty(m)
    fz = np.empty(m)
    k = np.empty((3, m, m))  # K_rr, K_rz (row r_i, column z_j) and K_zz of one element
    for e in range(ne):
        for i in range(m):
            fr[i] = 0.0
            fz[i] = 0.0
            for j in range(m):
                k[0, i, j] = 0.0
                k[1, i, j] = 0.0
                k[2, i, j] = 0.0
        for q in range(nq):
            c = e * nq + q
            w = wq[e, q]
            R = Rq[e, q]
            W1 = hat[c, 1]
            L = l1[e, q]
            A = a[e, q]
            B = b[e, q]
            rr = rq[e, q]
            # w × the first derivatives of g
            ga = w * R * W1 * A / L
            gb = w * (R * W1 * B / L + 0.5 * P * rr * rr)
            gr = w * (hat[c, 2] + P * rr * B)
            for i in range(m):
                fr[i] += ga * dNq[e, q, i] + gr * Nq[q, i]
                fz[i] += gb * dNq[e, q, i]
            if tangent:
                _point_tangent(hat[c], w, R, L, A, B, rr, P, Nq[q], dNq[e, q], k)
        n0 = e * p
        for i in range(m):
            ri = dof_r[n0 + i]
            zi = dof_z[n0 + i]
            if ri >= 0:
                res[ri] += fr[i]
            if zi >= 0:
                res[zi] += fz[i]
            if not tangent:
                continue
            for j in range(m):
                rj = dof_r[n0 + j]
                zj = dof_z[n0 + j]
                if ri >= 0 and rj >= 0:
                    _add(band, u, ri, rj, k[0, i, j])
                if ri >= 0 and zj >= 0:
                    _add(band, u, ri, zj, k[1, i, j])
                if zi >= 0 and rj >= 0:
                    _add(band, u, zi, rj, k[1, j, i])
                if zi >= 0 and zj >= 0:
                    _add(band, u, zi, zj, k[2, i, j])


@nb.njit(cache=True, inline="always")
def _add(K, u, i, j, v):
    """K_ij += v, K in band form (u sub-diagonals) or, for u < 0, dense."""
    if u < 0:
        K[i, j] += v
    else:
        K[u + i - j, j] += v


@nb.njit(cache=True, inline="always")
def _point_tangent(hat, w, R, L, A, B, rr, P, N, dN, k):
    """Add one Gauss point's w·∂²g to an element's K_rr, K_rz, K_zz (`k`, `assemble`);
    `hat` = (Ŵ, …, Ŵ22) there, N and dN the shape functions and their R-derivatives."""
    W1 = hat[1]
    W11 = hat[3]
    L2 = L * L
    L3 = L2 * L
    gaa = w * R * (W11 * A * A / L2 + W1 * B * B / L3)
    gab = w * R * (W11 * A * B / L2 - W1 * A * B / L3)
    gbb = w * R * (W11 * B * B / L2 + W1 * A * A / L3)
    gar = w * hat[4] * A / L
    gbr = w * (hat[4] * B / L + P * rr)
    grr = w * (hat[5] / R + P * B)
    m = N.size
    for i in range(m):
        # row i of gaa dNᵢdNⱼ + gar (dNᵢNⱼ + NᵢdNⱼ) + grr NᵢNⱼ, gab dNᵢdNⱼ + gbr NᵢdNⱼ and
        # gbb dNᵢdNⱼ, each as (its factor of row i)·(dNⱼ, Nⱼ)
        ad = gaa * dN[i] + gar * N[i]
        an = gar * dN[i] + grr * N[i]
        bd = gab * dN[i] + gbr * N[i]
        cd = gbb * dN[i]
        for j in range(m):
            k[0, i, j] += ad * dN[j] + an * N[j]
            k[1, i, j] += bd * dN[j]
            k[2, i, j] += cd * dN[j]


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
