"""The built-in free energies at arrays of points, in NumPy (no compilation).

The laws of `materials.kernels` (their model codes and constants live here), written on
arrays: an isotropic elastic energy f(I1, I2) of the invariants I1 = λ1² + λ2² + λ1⁻²λ2⁻²,
I2 = λ1⁻² + λ2⁻² + λ1²λ2² (λ3 = 1/(λ1λ2), eqs 1–2), in units of μ, plus the ideal
dielectric −½φ²λ1²λ2² (eq 14, Legendre-transformed).  `hat_points` gives the same
(Ŵ, Ŵ1, Ŵ2, Ŵ11, Ŵ12, Ŵ22) as the compiled `kernels.hat_points`, by the same operations
in the same order, with inf and NaN outside the admissible domain; a one-off evaluation
(a static solve, its modes) uses it, the compiled time stepping the kernel.
"""

from __future__ import annotations

import numpy as np

NEO_HOOKEAN = 0
GENT = 1
ARRUDA_BOYCE = 2
MOONEY_RIVLIN = 3

# Arruda–Boyce eight-chain series (Arruda & Boyce 1993): C_i / N^(i-1), N = λm².
AB_C = np.array([0.5, 1.0 / 20.0, 11.0 / 1050.0, 19.0 / 7000.0, 519.0 / 673750.0])


def _elastic_f(model, i1, i2, p):
    """f(I1, I2) and its derivatives f1, f2, f11, f12, f22 at arrays (units of μ); NaN
    where f is inf (the Gent lock, the Arruda–Boyce locking stretch)."""
    zero = np.zeros_like(i1)
    if model == NEO_HOOKEAN:
        return 0.5 * (i1 - 3.0), zero + 0.5, zero, zero, zero, zero
    if model == GENT:
        jm = p[0]
        g = 1.0 - (i1 - 3.0) / jm
        ok = g > 0.0
        g = np.where(ok, g, np.nan)
        f = np.where(ok, -0.5 * jm * np.log(g), np.inf)
        return f, 0.5 / g, zero, 0.5 / (jm * g * g), zero, zero
    if model == ARRUDA_BOYCE:
        n = p[0]
        ok = i1 < 3.0 * n
        f = zero.copy()
        f1 = zero.copy()
        f11 = zero.copy()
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
        nan = np.where(ok, 1.0, np.nan)
        return np.where(ok, s * f, np.inf), s * f1 * nan, zero * nan, s * f11 * nan, zero, zero
    a = p[0]
    f = 0.5 * (1.0 - a) * (i1 - 3.0) + 0.5 * a * (i2 - 3.0)
    return f, zero + 0.5 * (1.0 - a), zero + 0.5 * a, zero, zero, zero


def hat_points(law, l1, l2, phi) -> np.ndarray:
    """(n × 6) array of (Ŵ, Ŵ1, Ŵ2, Ŵ11, Ŵ12, Ŵ22) at the points (λ1, λ2) = (`l1`, `l2`)
    under φ = `phi`, units of μ, for the built-in `law` (model code, parameters).

    Ŵ1 = s1 and Ŵ2 = s2 are the nominal stresses (eqs 7–8, 15–16), the second derivatives
    the tangent moduli.  A point outside the admissible domain (λ ≤ 0, the Gent lock
    I1 − 3 ≥ Jm, the Arruda–Boyce locking I1 ≥ 3λm², any non-finite result) gives the row
    (inf, NaN, …, NaN).
    """
    a = np.asarray(l1, float)
    b = np.asarray(l2, float)
    with np.errstate(all="ignore"):
        ia2 = 1.0 / (a * a)
        ib2 = 1.0 / (b * b)
        j2 = ia2 * ib2  # λ3²
        i1 = a * a + b * b + j2
        i2 = ia2 + ib2 + a * a * b * b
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
        c = -0.5 * phi * phi  # the ideal dielectric (eq 14) and its λ-derivatives
        out = np.empty((a.size, 6))
        out[:, 0] = f + c * a * a * b * b
        out[:, 1] = f1 * i1a + f2 * i2a + 2.0 * c * a * b * b
        out[:, 2] = f1 * i1b + f2 * i2b + 2.0 * c * a * a * b
        out[:, 3] = (
            f11 * i1a * i1a
            + 2.0 * f12 * i1a * i2a
            + f22 * i2a * i2a
            + f1 * i1aa
            + f2 * i2aa
            + 2.0 * c * b * b
        )
        out[:, 4] = (
            f11 * i1a * i1b
            + f12 * (i1a * i2b + i1b * i2a)
            + f22 * i2a * i2b
            + f1 * i1ab
            + f2 * i2ab
            + 4.0 * c * a * b
        )
        out[:, 5] = (
            f11 * i1b * i1b
            + 2.0 * f12 * i1b * i2b
            + f22 * i2b * i2b
            + f1 * i1bb
            + f2 * i2bb
            + 2.0 * c * a * a
        )
        bad = ~((a > 0.0) & (b > 0.0) & np.isfinite(out).all(axis=1))
    out[bad] = (np.inf, np.nan, np.nan, np.nan, np.nan, np.nan)
    return out
