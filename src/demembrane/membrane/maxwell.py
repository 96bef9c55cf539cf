"""Finite viscoelasticity at a Gauss point: the Maxwell branches, compiled.

Finite viscoelasticity (Zhao, Koh & Suo 2011; Hong 2011): the free energy is an
equilibrium network plus Maxwell branches b, each a neo-Hookean spring of modulus μ_b acting
on the elastic stretches λ/ξ_b and a linear dashpot of relaxation time τ_b, with the
inelastic stretches ξ1, ξ2 (ξ3 = 1/(ξ1ξ2)) evolving by

    (1/ξ1) dξ1/dt = (2a1 − a2 − a3)/(6τ_b),   (1/ξ2) dξ2/dt = (2a2 − a1 − a3)/(6τ_b),

with a1 = (λ1/ξ1)², a2 = (λ2/ξ2)², a3 = 1/(a1a2).  The branch adds the nominal stresses
μ_b(a1 − a3)/λ1 and μ_b(a2 − a3)/λ2.  The internal variable w = ξ⁻² (one division per rate)
lives at every Gauss point and is advanced, in the same pass as the force, by Heun's
method (second order) between the stretches at t_n and t_{n+1}.
"""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(cache=True, inline="always")
def _wrate(l1s, l2s, w1, w2, c):
    """d(w1, w2)/dt for w = ξ⁻²: dw/dt = −2w (1/ξ)dξ/dt, with c = 1/(6τ)."""
    a1 = l1s * w1
    a2 = l2s * w2
    a3 = 1.0 / (a1 * a2)
    return -2.0 * w1 * c * (2 * a1 - a2 - a3), -2.0 * w2 * c * (2 * a2 - a1 - a3)


@nb.njit(cache=True, inline="always")
def viscoelastic_stresses(br, e, q, l1, l2, phi, dt, W1, W2):
    """The nominal stresses (W1, W2) of the network at Gauss point (e, q), with the
    equilibrium network scaled by `br.eq_factor` (not the dielectric term −φ²λ1λ2²) and
    the stresses of the branches `br` (`kernel_args.Branches`) added.

    If dt > 0, each branch's w = ξ⁻² is first advanced by Heun's method from the stretches
    of the last call (br.Lo1, br.Lo2) to (λ1, λ2) = (l1, l2), which are then stored.
    """
    f = br.eq_factor
    if f != 1.0:  # scale the network, not the dielectric term −φ²λ1λ2²
        W1 = f * W1 + (1.0 - f) * (-phi * phi * l1 * l2 * l2)
        W2 = f * W2 + (1.0 - f) * (-phi * phi * l2 * l1 * l1)
    nbr = br.mus.size
    if nbr:
        l1s = l1 * l1
        l2s = l2 * l2
        i1 = 1.0 / l1
        i2 = 1.0 / l2
        o1s = br.Lo1[e, q] ** 2
        o2s = br.Lo2[e, q] ** 2
        br.Lo1[e, q] = l1
        br.Lo2[e, q] = l2
        for b in range(nbr):
            x1 = br.w1[b, e, q]
            x2 = br.w2[b, e, q]
            if dt > 0.0:
                c = br.cs[b]
                k1, m1 = _wrate(o1s, o2s, x1, x2, c)
                k2, m2 = _wrate(l1s, l2s, x1 + dt * k1, x2 + dt * m1, c)
                x1 += 0.5 * dt * (k1 + k2)
                x2 += 0.5 * dt * (m1 + m2)
                br.w1[b, e, q] = x1
                br.w2[b, e, q] = x2
            a1 = l1s * x1
            a2 = l2s * x2
            a3 = 1.0 / (a1 * a2)
            W1 += br.mus[b] * (a1 - a3) * i1
            W2 += br.mus[b] * (a2 - a3) * i2
    return W1, W2


@nb.njit(cache=True, inline="always")
def xi_from_w(br, xi1, xi2):
    """The inelastic stretches ξ = w^(−½) of the branches `br` into xi1, xi2."""
    nbr, ne, nq = xi1.shape
    for b in range(nbr):
        for e in range(ne):
            for q in range(nq):
                xi1[b, e, q] = 1.0 / np.sqrt(br.w1[b, e, q])
                xi2[b, e, q] = 1.0 / np.sqrt(br.w2[b, e, q])
