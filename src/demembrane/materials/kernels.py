"""Compiled point kernels of the built-in free energies.

Every built-in elastic energy is an isotropic function f(I1, I2) of the
invariants I1 = λ1² + λ2² + λ1⁻²λ2⁻² and I2 = λ1⁻² + λ2⁻² + λ1²λ2² of the
incompressible membrane (λ3 = 1/(λ1λ2), eqs 1–2), so it is symmetric in λ1
and λ2 by construction.  Energies are per reference volume in units of the
small-strain shear modulus μ.

The dielectric part under voltage control is the Legendre transform
Ŵ = W − Ẽ D̃ (docs/model.md).  For an ideal dielectric (eq 14) it is
−½ e φ² λ1²λ2², with φ the normalised nominal field Ẽ/√(μ/ε) and e the
permittivity relative to the reference permittivity ε (e = 1 for an ideal
dielectric).  A stretch-dependent permittivity e(λ1, λ2) keeps this closed
form, since the energy stays quadratic in D̃; it enters through `_dielectric`.

This module is the point kernel of the built-in laws (`materials.point`): `point`,
`stress` and `hat_points`, called with a `Law` whose model code (`NEO_HOOKEAN`, `GENT`,
`ARRUDA_BOYCE`, `MOONEY_RIVLIN`) selects f and whose parameter array holds its parameters.
The law f(I1, I2) and its derivatives are coded once, in `_elastic_f`; `stress` uses its
first derivatives only (inlined, so the compiler drops the rest).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .laws import AB_C, ARRUDA_BOYCE, GENT, MOONEY_RIVLIN, NEO_HOOKEAN

__all__ = [
    "AB_C",
    "ARRUDA_BOYCE",
    "GENT",
    "MOONEY_RIVLIN",
    "NEO_HOOKEAN",
    "hat_points",
    "point",
    "stress",
]


@nb.njit(cache=True, inline="always")
def _elastic_f(model, i1, i2, p):
    """f(I1, I2) and its derivatives f1, f2, f11, f12, f22 (units of μ)."""
    if model == NEO_HOOKEAN:
        return 0.5 * (i1 - 3.0), 0.5, 0.0, 0.0, 0.0, 0.0
    if model == GENT:
        jm = p[0]
        g = 1.0 - (i1 - 3.0) / jm
        if not g > 0.0:  # the Gent lock I1 − 3 ≥ Jm (or NaN)
            return np.inf, np.nan, np.nan, np.nan, np.nan, np.nan
        return -0.5 * jm * np.log(g), 0.5 / g, 0.0, 0.5 / (jm * g * g), 0.0, 0.0
    if model == ARRUDA_BOYCE:
        # p[0] = N = λm² (chain locking); p[1] = 1/(initial-modulus factor),
        # the factor 1 + 3/(5N) + 99/(175N²) + ..., so that f1(3) = ½ and the
        # small-strain shear modulus is exactly μ.
        n = p[0]
        if not i1 < 3.0 * n:  # chain stretch √(I1/3) at or beyond the locking stretch λm
            return np.inf, np.nan, np.nan, np.nan, np.nan, np.nan
        f = 0.0
        f1 = 0.0
        f11 = 0.0
        scale = 1.0
        for k in range(5):
            c = AB_C[k] / scale
            i = k + 1
            f += c * (i1**i - 3.0**i)
            f1 += c * i * i1 ** (i - 1)
            if i > 1:
                f11 += c * i * (i - 1) * i1 ** (i - 2)
            scale *= n
        s = p[1]
        return s * f, s * f1, 0.0, s * f11, 0.0, 0.0
    # Mooney–Rivlin: f = ½(1 − α)(I1 − 3) + ½α(I2 − 3), μ = 2(C1 + C2)
    a = p[0]
    f = 0.5 * (1.0 - a) * (i1 - 3.0) + 0.5 * a * (i2 - 3.0)
    return f, 0.5 * (1.0 - a), 0.5 * a, 0.0, 0.0, 0.0


@nb.njit(cache=True, inline="always")
def _dielectric(l1, l2, phi):
    """Ideal dielectric: Ŵ_d = −½ φ² (λ1λ2)² and its λ-derivatives (eq 14)."""
    c = -0.5 * phi * phi
    return (
        c * l1 * l1 * l2 * l2,
        2.0 * c * l1 * l2 * l2,
        2.0 * c * l1 * l1 * l2,
        2.0 * c * l2 * l2,
        4.0 * c * l1 * l2,
        2.0 * c * l1 * l1,
    )


@nb.njit(cache=True, inline="always")
def point(law, a, b, phi):
    """(Ŵ, Ŵ1, Ŵ2, Ŵ11, Ŵ12, Ŵ22) at the point (λ1, λ2) = (a, b) under φ, units of μ.

    Ŵ1 = s1 and Ŵ2 = s2 are the nominal stresses (eqs 7–8, 15–16) and the second
    derivatives the tangent moduli.  A point outside the admissible domain (λ ≤ 0, the
    Gent lock I1 − 3 ≥ Jm, the Arruda–Boyce locking I1 ≥ 3λm², or any non-finite result)
    gives Ŵ = inf and NaN derivatives.
    """
    if not (a > 0.0 and b > 0.0):
        return np.inf, np.nan, np.nan, np.nan, np.nan, np.nan
    ia2 = 1.0 / (a * a)
    ib2 = 1.0 / (b * b)
    j2 = ia2 * ib2  # λ3²
    i1 = a * a + b * b + j2
    i2 = ia2 + ib2 + a * a * b * b
    # invariant derivatives
    i1a = 2.0 * a - 2.0 * j2 / a
    i1b = 2.0 * b - 2.0 * j2 / b
    i1aa = 2.0 + 6.0 * j2 * ia2
    i1ab = 4.0 * j2 / (a * b)
    i1bb = 2.0 + 6.0 * j2 * ib2
    i2a = -2.0 * ia2 / a + 2.0 * a * b * b
    i2b = -2.0 * ib2 / b + 2.0 * b * a * a
    i2aa = 6.0 * ia2 * ia2 + 2.0 * b * b
    i2ab = 4.0 * a * b
    i2bb = 6.0 * ib2 * ib2 + 2.0 * a * a
    f, f1, f2, f11, f12, f22 = _elastic_f(law.model, i1, i2, law.params)
    d0, d1, d2, d11, d12, d22 = _dielectric(a, b, phi)
    w0 = f + d0
    w1 = f1 * i1a + f2 * i2a + d1
    w2 = f1 * i1b + f2 * i2b + d2
    w11 = f11 * i1a * i1a + 2.0 * f12 * i1a * i2a + f22 * i2a * i2a + f1 * i1aa + f2 * i2aa + d11
    w12 = (
        f11 * i1a * i1b
        + f12 * (i1a * i2b + i1b * i2a)
        + f22 * i2a * i2b
        + f1 * i1ab
        + f2 * i2ab
        + d12
    )
    w22 = f11 * i1b * i1b + 2.0 * f12 * i1b * i2b + f22 * i2b * i2b + f1 * i1bb + f2 * i2bb + d22
    if not (
        np.isfinite(w0)
        and np.isfinite(w1)
        and np.isfinite(w2)
        and np.isfinite(w11)
        and np.isfinite(w12)
        and np.isfinite(w22)
    ):
        return np.inf, np.nan, np.nan, np.nan, np.nan, np.nan
    return w0, w1, w2, w11, w12, w22


@nb.njit(cache=True, inline="always")
def stress(law, a, b, phi):
    """Nominal stresses (s1, s2) = (∂Ŵ/∂λ1, ∂Ŵ/∂λ2) at one point (eqs 15–16).

    The first derivatives of the same law `_elastic_f` as `point` (inlined: the compiler
    drops f and its second derivatives), with the stretch derivatives of the invariants
    written for the force alone.  NaN outside the admissible domain (the Gent lock, the
    Arruda–Boyce locking stretch), so that a trajectory leaving it shows it.
    """
    ia = 1.0 / a
    ib = 1.0 / b
    ia2 = ia * ia
    ib2 = ib * ib
    j2 = ia2 * ib2
    ab2 = a * a * b * b
    i1 = a * a + b * b + j2
    i2 = ia2 + ib2 + ab2
    _, f1, f2, _, _, _ = _elastic_f(law.model, i1, i2, law.params)
    c = phi * phi
    s1 = 2.0 * (f1 * (a - j2 * ia) + f2 * (ab2 * ia - ia2 * ia)) - c * ab2 * ia
    s2 = 2.0 * (f1 * (b - j2 * ib) + f2 * (ab2 * ib - ib2 * ib)) - c * ab2 * ib
    return s1, s2


@nb.njit(cache=True)
def hat_points(law, l1, l2, phi, out):
    """`point` at every point k of the arrays (l1, l2), into ``out[k] = (Ŵ, …, Ŵ22)``."""
    for k in range(l1.size):
        w = point(law, l1[k], l2[k], phi)
        for j in range(6):
            out[k, j] = w[j]
