"""Vectorised (NumPy) element loops of the axisymmetric membrane: no compilation.

The same discrete energy as `kernels` (docs/model.md): per unit 2πμHA²,

    Π[r, z] = ∫₀¹ Ŵ(λ1, λ2; φ) R dR + ½ P ∫₀¹ r² z' dR,

λ1 = √(r'² + z'²) (eq 1), λ2 = r/R (eq 2), the second term −p·v (eq 3).  With
g(a, b, r) = Ŵ(√(a² + b²), r/R) R + ½ P r² b the density in a = r', b = z', the
residual ∂Π/∂x and the tangent ∂²Π/∂x² are the exact derivatives of the discrete energy,
the tangent in LAPACK band form ``band[u + i - j, j] = K[i, j]``.

Every Gauss-point quantity is an array over (element, point); the element matrices come
from one `numpy.einsum` over the points and are added into the band by `numpy.bincount`
on indices fixed by the mesh (`BandScatter`).  These are the loops a one-off command (an
equilibrium, its modes) runs a few dozen times, where compiling `kernels` would cost more
than it saves; the sums are the same up to the order of the additions (round-off).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Below this relative difference |λ1 − λ2|/λ1 the divided difference D of the harmonic
#: moduli (`assemble_harmonic`, `harmonic_kernels`) is replaced by its symmetric limit,
#: whose error is O((λ1 − λ2)²): at 1e-5 the truncation (≈ 1e-10 of the moduli) and the
#: cancellation of the quotient (≈ 1e-16/1e-5) are both below 1e-10.
EQUAL_STRETCH = 1e-5


@dataclass(frozen=True, eq=False)
class BandScatter:
    """Where the entries of the element matrices go in a band matrix (or a vector).

    Attributes
    ----------
    rows : (elements × local) free-dof index of each local entry, −1 where fixed.
    sign : (elements × local) ±1 multiplying each local shape function.
    n, u : size and number of sub-diagonals of the band matrix.
    """

    rows: np.ndarray
    sign: np.ndarray
    n: int
    u: int

    def vector(self, local: np.ndarray) -> np.ndarray:
        """Σ over elements of the local vectors `local` (elements × local), length n."""
        keep = self.rows >= 0
        w = (local * self.sign)[keep]
        return np.bincount(self.rows[keep], w, minlength=self.n)

    def band(self, local: np.ndarray) -> np.ndarray:
        """Σ over elements of the local matrices `local` (elements × local × local), in
        band form (2u + 1, n); ValueError if an entry falls outside the band."""
        gi = self.rows[:, :, None]
        gj = self.rows[:, None, :]
        keep = (gi >= 0) & (gj >= 0)
        gi, gj = np.broadcast_arrays(gi, gj)
        gi, gj = gi[keep], gj[keep]
        if gi.size and np.max(np.abs(gi - gj)) > self.u:
            raise ValueError("band assembly: bandwidth too small")
        s = self.sign[:, :, None] * self.sign[:, None, :]
        w = (local * s)[keep]
        flat = (self.u + gi - gj) * self.n + gj
        return np.bincount(flat, w, minlength=(2 * self.u + 1) * self.n).reshape(
            2 * self.u + 1, self.n
        )


def scatter(dof: np.ndarray, sign: np.ndarray, conn: np.ndarray, n: int, u: int) -> BandScatter:
    """The `BandScatter` of fields with free-dof map `dof` (nodes × fields) and shape
    function signs `sign` on elements `conn` (elements × p + 1): local entries ordered
    (node, field)."""
    ne = conn.shape[0]
    return BandScatter(
        dof[conn].reshape(ne, -1), sign[conn].reshape(ne, -1).astype(float), int(n), int(u)
    )


def gauss_state(r, z, Rq, Nq, dNq, conn):
    """r, r', z' and the stretches λ1, λ2 at every Gauss point, from nodal r and z.

    Returns arrays of shape (elements, points): rq, a = ∂r/∂R, b = ∂z/∂R, l1, l2.
    """
    re = r[conn]
    ze = z[conn]
    rq = re @ Nq.T
    a = np.einsum("eqk,ek->eq", dNq, re)
    b = np.einsum("eqk,ek->eq", dNq, ze)
    l1 = np.sqrt(a * a + b * b)
    l2 = rq / Rq
    return rq, a, b, l1, l2


def energy(hat, rq, b, Rq, wq, P):
    """Π = Σ_q w_q (Ŵ R + ½ P r² z') at Gauss points (units 2πμHA²)."""
    W = hat[:, 0].reshape(Rq.shape)
    return float(np.sum(wq * (W * Rq + 0.5 * P * rq**2 * b)))


def assemble(hat, rq, a, b, l1, Rq, wq, Nq, dNq, P, sc: BandScatter, tangent: bool):
    """(∂Π/∂x, ∂²Π/∂x² in band form or None): the residual and, if `tangent`, the tangent.

    `sc` scatters local entries ordered (node, field) with fields (r, z).
    """
    shape = Rq.shape
    W1 = hat[:, 1].reshape(shape)
    L = l1
    ga = Rq * W1 * a / L
    gb = Rq * W1 * b / L + 0.5 * P * rq * rq
    gr = hat[:, 2].reshape(shape) + P * rq * b
    ne, nq, nl = dNq.shape
    loc = np.empty((ne, nl, 2))
    loc[:, :, 0] = np.einsum("eq,eqi->ei", wq * ga, dNq) + (wq * gr) @ Nq
    loc[:, :, 1] = np.einsum("eq,eqi->ei", wq * gb, dNq)
    res = sc.vector(loc.reshape(ne, -1))
    if not tangent:
        return res, None
    W11 = hat[:, 3].reshape(shape)
    W12 = hat[:, 4].reshape(shape)
    W22 = hat[:, 5].reshape(shape)
    L2 = L * L
    L3 = L2 * L
    gaa = Rq * (W11 * a * a / L2 + W1 * b * b / L3)
    gab = Rq * (W11 * a * b / L2 - W1 * a * b / L3)
    gbb = Rq * (W11 * b * b / L2 + W1 * a * a / L3)
    gar = W12 * a / L
    gbr = W12 * b / L + P * rq
    grr = W22 / Rq + P * b
    N = np.broadcast_to(Nq, dNq.shape)
    k = np.empty((ne, nl, 2, nl, 2))
    dd = np.einsum("eqi,eqj->eqij", dNq, dNq)
    dn = np.einsum("eqi,eqj->eqij", dNq, N)
    nn = np.einsum("eqi,eqj->eqij", N, N)
    k[:, :, 0, :, 0] = np.einsum("eq,eqij->eij", wq * gaa, dd) + np.einsum(
        "eq,eqij->eij", wq * gar, dn + dn.transpose(0, 1, 3, 2)
    )
    k[:, :, 0, :, 0] += np.einsum("eq,eqij->eij", wq * grr, nn)
    rz = np.einsum("eq,eqij->eij", wq * gab, dd) + np.einsum(
        "eq,eqji->eij", wq * gbr, dn
    )  # K[r_i, z_j]: gab dNi dNj + gbr Ni dNj
    k[:, :, 0, :, 1] = rz
    k[:, :, 1, :, 0] = rz.transpose(0, 2, 1)
    k[:, :, 1, :, 1] = np.einsum("eq,eqij->eij", wq * gbb, dd)
    return res, sc.band(k.reshape(ne, 2 * nl, 2 * nl))


def assemble_mass(Rq, wq, Nq, sc: BandScatter, factor):
    """Consistent mass `factor`·∫ NᵢNⱼ R dR for r and z, in band form (`factor` = 1 + mₑ)."""
    ne, nq = Rq.shape
    nl = Nq.shape[1]
    m = np.einsum("eq,qi,qj->eij", wq * Rq * factor, Nq, Nq)
    k = np.zeros((ne, nl, 2, nl, 2))
    k[:, :, 0, :, 0] = m
    k[:, :, 1, :, 1] = m
    return sc.band(k.reshape(ne, 2 * nl, 2 * nl))


def _divided_shear(l1, l2, w1, w2, w11, w12, w22):
    """D = (Ŵ1/λ1 − Ŵ2/λ2)/(λ1² − λ2²), or its symmetric limit where |λ1 − λ2| ≤
    `EQUAL_STRETCH`·λ1 (`harmonic_kernels.shear_modulus` on arrays, units of μ)."""
    apart = np.abs(l1 - l2) > EQUAL_STRETCH * l1
    with np.errstate(divide="ignore", invalid="ignore"):
        quotient = (w1 / l1 - w2 / l2) / (l1 * l1 - l2 * l2)
    limit = 0.25 * ((w11 - w12 - w1 / l1) / (l1 * l1) + (w22 - w12 - w2 / l2) / (l2 * l2))
    return np.where(apart, quotient, limit)


def _harmonic_moduli(hat, l1, l2):
    """The moduli C (points × 6 × 6) of δ²Ŵ in the strains (g11, g22, gn1 | g21, g12, gn2)
    (`harmonic_kernels`)."""
    w1, w2, w11, w12, w22 = (hat[:, j] for j in range(1, 6))
    D = _divided_shear(l1, l2, w1, w2, w11, w12, w22)
    C = np.zeros((l1.size, 6, 6))
    C[:, 0, 0] = w11
    C[:, 0, 1] = C[:, 1, 0] = w12
    C[:, 1, 1] = w22
    C[:, 2, 2] = w1 / l1
    C[:, 3, 3] = w1 / l1 + D * l2 * l2
    C[:, 3, 4] = C[:, 4, 3] = D * l1 * l2
    C[:, 4, 4] = w2 / l2 + D * l1 * l1
    C[:, 5, 5] = w2 / l2
    return C


def _strain_coefficients(n, R, A, B, L1):
    """Pm, Qm (points × 6 × 3): strain α of field f per unit N and dN (`harmonic_kernels`)."""
    Pm = np.zeros((R.size, 6, 3))
    Qm = np.zeros((R.size, 6, 3))
    iR = 1.0 / R
    iRL = iR / L1
    Qm[:, 0, 0] = A / L1
    Pm[:, 1, 0] = iR
    Qm[:, 2, 0] = -B / L1
    Pm[:, 4, 0] = -A * n * iRL
    Pm[:, 5, 0] = B * n * iRL
    Pm[:, 1, 1] = n * iR
    Qm[:, 3, 1] = 1.0
    Pm[:, 4, 1] = -A * iRL
    Pm[:, 5, 1] = B * iRL
    Qm[:, 0, 2] = B / L1
    Qm[:, 2, 2] = A / L1
    Pm[:, 4, 2] = -B * n * iRL
    Pm[:, 5, 2] = -A * n * iRL
    return Pm, Qm


def assemble_harmonic(n, hat, rq, a, b, l1, l2, Rq, wq, Nq, dNq, P, sc, mf):
    """(K_n, M_n) of harmonic `n` in band form: `harmonic_kernels.assemble_harmonic` on
    arrays.  `sc` scatters local entries ordered (node, field), fields (u_r, u_θ, u_z);
    `mf` = 1 + mₑ.  Per Gauss point the bilinear form has 3 × 3 field blocks:
    K[(i, f), (j, g)] += α_fg NᵢNⱼ + β_fg Nᵢ dNⱼ + β_gf dNᵢ Nⱼ + γ_fg dNᵢ dNⱼ.
    """
    ne, nq, nl = dNq.shape
    R, A, B = Rq.ravel(), a.ravel(), b.ravel()
    C = _harmonic_moduli(hat, l1.ravel(), l2.ravel())
    Pm, Qm = _strain_coefficients(float(n), R, A, B, l1.ravel())
    wR = (wq * Rq).ravel()[:, None, None]
    Pt, Qt = Pm.transpose(0, 2, 1), Qm.transpose(0, 2, 1)
    al = wR * (Pt @ (C @ Pm))
    be = wR * (Pt @ (C @ Qm))
    ga = wR * (Qt @ (C @ Qm))
    # the pressure (follower) load: P[r(u_r v_z' + v_r u_z') + z'(u_r v_r + u_θ v_θ
    #   + n(u_r v_θ + u_θ v_r)) − n r'(u_θ v_z + v_θ u_z)]
    wP = (wq * P).ravel()
    al[:, 0, 0] += wP * B
    al[:, 1, 1] += wP * B
    al[:, 0, 1] += wP * n * B
    al[:, 1, 0] += wP * n * B
    al[:, 1, 2] -= wP * n * A
    al[:, 2, 1] -= wP * n * A
    be[:, 0, 2] += wP * rq.ravel()
    al, be, ga = (x.reshape(ne, nq, 3, 3) for x in (al, be, ga))
    N = np.broadcast_to(Nq, dNq.shape)
    k = np.einsum("eqfg,eqi,eqj->eifjg", al, N, N, optimize=True)
    k += np.einsum("eqfg,eqi,eqj->eifjg", be, N, dNq, optimize=True)
    k += np.einsum("eqgf,eqi,eqj->eifjg", be, dNq, N, optimize=True)
    k += np.einsum("eqfg,eqi,eqj->eifjg", ga, dNq, dNq, optimize=True)
    m1 = np.einsum("eq,qi,qj->eij", mf * wq * Rq, Nq, Nq)
    m = np.zeros((ne, nl, 3, nl, 3))
    for f in range(3):
        m[:, :, f, :, f] = m1
    shape = (ne, 3 * nl, 3 * nl)
    return sc.band(k.reshape(shape)), sc.band(m.reshape(shape))
