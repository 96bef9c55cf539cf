"""Compiled assembly of the linearised membrane in one Fourier harmonic n (numba, cache=True).

About an axisymmetric equilibrium x₀ = r(R) e_r + z(R) e_z the perturbation

    δx = u_r(R) cos nΘ e_r + u_θ(R) sin nΘ e_θ + u_z(R) cos nΘ e_z

changes the surface deformation gradient F = [∂x/∂R, ∂x/(R∂Θ)] (3 × 2) by G.  In the
deformed frame {t = (r' e_r + z' e_z)/λ1, e_θ, n = (−z' e_r + r' e_z)/λ1} its components
split into a cos nΘ group (g11, g22, gn1) and a sin nΘ group (g21, g12, gn2):

    g11 = (r' u_r' + z' u_z')/λ1,   g22 = (u_r + n u_θ)/R,   gn1 = (r' u_z' − z' u_r')/λ1,
    g21 = u_θ',   g12 = −(r'(n u_r + u_θ) + n z' u_z)/(Rλ1),
    gn2 = (z'(n u_r + u_θ) − n r' u_z)/(Rλ1).

For an isotropic Ŵ(λ1, λ2; φ) — any function of the 2 × 2 surface Cauchy–Green tensor
C = FᵀF, whose principal axes at x₀ are the meridian and the parallel — the second
variation of Ŵ is (docs/model.md, "Every harmonic")

    δ²Ŵ = Ŵ11 g11² + 2Ŵ12 g11 g22 + Ŵ22 g22² + (Ŵ1/λ1)(g21² + gn1²) + (Ŵ2/λ2)(g12² + gn2²)
          + D (λ2 g21 + λ1 g12)²,   D = (Ŵ1/λ1 − Ŵ2/λ2)/(λ1² − λ2²),

and the pressure (follower) load −P·v, exact to second order, adds (after an integration
by parts that is exact for the fixed rim)

    δ²(−P v)/2π = P ∫ [2 r u_r u_z' + z'(u_r² + u_θ² + 2n u_r u_θ) − 2n r' u_θ u_z] dR.

The cos² and sin² averages over Θ are the same (½ for n ≥ 1, and the groups separate at
n = 0), so both the stiffness and the consistent mass (1 + mₑ)∫(u_r² + u_θ² + u_z²) R dR
are written for amplitudes with that common factor dropped; at n = 0 the (u_r, u_z) block
is exactly the tangent and mass of `kernels.assemble`.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .assembly import EQUAL_STRETCH


@nb.njit(cache=True, inline="always")
def shear_modulus(l1, l2, w1, w2, w11, w12, w22):
    """D = (Ŵ1/λ1 − Ŵ2/λ2)/(λ1² − λ2²), or its symmetric limit at λ1 ≈ λ2 (units of μ)."""
    if abs(l1 - l2) > EQUAL_STRETCH * l1:
        return (w1 / l1 - w2 / l2) / (l1 * l1 - l2 * l2)
    return 0.25 * ((w11 - w12 - w1 / l1) / (l1 * l1) + (w22 - w12 - w2 / l2) / (l2 * l2))


@nb.njit(cache=True, inline="always")
def _strain_coefficients(n, R, A, B, L1, Pm, Qm):
    """Pm[α, f], Qm[α, f]: strain α (g11, g22, gn1, g21, g12, gn2) of field f (u_r, u_θ,
    u_z) per unit shape-function value N and derivative dN: s_α = Pm[α, f] N + Qm[α, f] dN."""
    Pm[:, :] = 0.0
    Qm[:, :] = 0.0
    iR = 1.0 / R
    iRL = iR / L1
    # u_r
    Qm[0, 0] = A / L1
    Pm[1, 0] = iR
    Qm[2, 0] = -B / L1
    Pm[4, 0] = -A * n * iRL
    Pm[5, 0] = B * n * iRL
    # u_θ
    Pm[1, 1] = n * iR
    Qm[3, 1] = 1.0
    Pm[4, 1] = -A * iRL
    Pm[5, 1] = B * iRL
    # u_z
    Qm[0, 2] = B / L1
    Qm[2, 2] = A / L1
    Pm[4, 2] = -B * n * iRL
    Pm[5, 2] = -A * n * iRL


@nb.njit(cache=True, inline="always")
def _moduli_products(C, Pm, Qm, wR, CP, CQ, al, be, ga):
    """al = wR·PmᵀC Pm, be = wR·PmᵀC Qm, ga = wR·QmᵀC Qm, in place (no allocation)."""
    for a in range(6):
        for f in range(3):
            sp = 0.0
            sq = 0.0
            for c in range(6):
                sp += C[a, c] * Pm[c, f]
                sq += C[a, c] * Qm[c, f]
            CP[a, f] = sp
            CQ[a, f] = sq
    for f in range(3):
        for g in range(3):
            sa = 0.0
            sb = 0.0
            sc = 0.0
            for a in range(6):
                sa += Pm[a, f] * CP[a, g]
                sb += Pm[a, f] * CQ[a, g]
                sc += Qm[a, f] * CQ[a, g]
            al[f, g] = wR * sa
            be[f, g] = wR * sb
            ga[f, g] = wR * sc


@nb.njit(cache=True)
def assemble_harmonic(n, hat, rq, a, b, l1, l2, Rq, wq, Nq, dNq, p, P, dof, sgn, K, M, u, mf):
    """Stiffness K_n and consistent mass M_n of harmonic `n`, in band form.

    `dof[node, f]` is the free-dof index of field f (0: u_r, 1: u_θ, 2: u_z) at a node, or
    −1 where it is fixed; `sgn[node, f]` multiplies its shape function (−1 where two
    fields share one dof: u_θ(0) = −u_r(0) at n = 1).  `mf` = 1 + mₑ.  Band layout
    ``K[u + i - j, j]``.  Per Gauss point the bilinear form is written as 3 × 3 field
    blocks: K[(i, f), (j, g)] += α_fg NᵢNⱼ + β_fg Nᵢ dNⱼ + β_gf dNᵢ Nⱼ + γ_fg dNᵢ dNⱼ.
    """
    ne, nq = Rq.shape
    K[:, :] = 0.0
    M[:, :] = 0.0
    Pm = np.zeros((6, 3))
    Qm = np.zeros((6, 3))
    C = np.zeros((6, 6))
    al = np.zeros((3, 3))
    be = np.zeros((3, 3))
    ga = np.zeros((3, 3))
    CP = np.empty((6, 3))
    CQ = np.empty((6, 3))
    loc = np.empty((p + 1, 3), np.int64)
    sg = np.empty((p + 1, 3))
    for e in range(ne):
        n0 = e * p
        for i in range(p + 1):
            for f in range(3):
                loc[i, f] = dof[n0 + i, f]
                sg[i, f] = sgn[n0 + i, f]
        for q in range(nq):
            k = e * nq + q
            w = wq[e, q]
            R = Rq[e, q]
            A = a[e, q]
            B = b[e, q]
            L1 = l1[e, q]
            L2 = l2[e, q]
            w1 = hat[k, 1]
            w2 = hat[k, 2]
            D = shear_modulus(L1, L2, w1, w2, hat[k, 3], hat[k, 4], hat[k, 5])
            # the moduli of δ²Ŵ in the strains (g11, g22, gn1 | g21, g12, gn2)
            C[:, :] = 0.0
            C[0, 0] = hat[k, 3]
            C[0, 1] = C[1, 0] = hat[k, 4]
            C[1, 1] = hat[k, 5]
            C[2, 2] = w1 / L1
            C[3, 3] = w1 / L1 + D * L2 * L2
            C[3, 4] = C[4, 3] = D * L1 * L2
            C[4, 4] = w2 / L2 + D * L1 * L1
            C[5, 5] = w2 / L2
            _strain_coefficients(n, R, A, B, L1, Pm, Qm)
            wR = w * R
            _moduli_products(C, Pm, Qm, wR, CP, CQ, al, be, ga)
            # pressure (follower) load, weight w: P[r(u_r v_z' + v_r u_z')
            #   + z'(u_r v_r + u_θ v_θ + n(u_r v_θ + u_θ v_r)) − n r'(u_θ v_z + v_θ u_z)]
            wP = w * P
            al[0, 0] += wP * B
            al[1, 1] += wP * B
            al[0, 1] += wP * n * B
            al[1, 0] += wP * n * B
            al[1, 2] -= wP * n * A
            al[2, 1] -= wP * n * A
            be[0, 2] += wP * rq[e, q]
            mw = mf * wR
            for i in range(p + 1):
                Ni = Nq[q, i]
                dNi = dNq[e, q, i]
                for j in range(p + 1):
                    Nj = Nq[q, j]
                    dNj = dNq[e, q, j]
                    nn = Ni * Nj
                    nd = Ni * dNj
                    dn = dNi * Nj
                    dd = dNi * dNj
                    for f in range(3):
                        gi = loc[i, f]
                        if gi < 0:
                            continue
                        for g in range(3):
                            gj = loc[j, g]
                            if gj < 0:
                                continue
                            if abs(gi - gj) > u:
                                raise ValueError("harmonic assembly: bandwidth too small")
                            s = sg[i, f] * sg[j, g]
                            kij = al[f, g] * nn + be[f, g] * nd + be[g, f] * dn + ga[f, g] * dd
                            K[u + gi - gj, gj] += s * kij
                            if f == g:
                                M[u + gi - gj, gj] += s * mw * nn
