"""Generic quadrature and harmonic analysis (no physics): Gauss–Legendre integrals in one
variable, and the Fourier coefficients and spectral derivative of a periodic sampled signal."""

from __future__ import annotations

import numpy as np
from numpy.polynomial import legendre


def gauss_legendre(f, a: float, b: float, points: int = 64, panels: int = 1):
    """∫ₐᵇ f(t) dt by composite Gauss–Legendre quadrature (`panels` equal panels of
    `points` points each; exact for polynomials of degree 2·points − 1 on each panel).
    `f` takes an array of abscissae and returns values along its first axis."""
    x, w = legendre.leggauss(int(points))
    edges = np.linspace(a, b, int(panels) + 1)
    total = 0.0
    for lo, hi in zip(edges[:-1], edges[1:]):
        t = lo + (x + 1) * (hi - lo) / 2
        vals = np.asarray(f(t))
        total = total + np.tensordot(w * (hi - lo) / 2, vals, axes=(0, 0))
    return total


def fourier_coefficients(samples, orders):
    """Complex amplitudes ĉ_j of a periodic signal s(t) = c₀ + Σ_j Re(ĉ_j e^{ijωt}) from
    `samples` at N equally spaced times over one period [0, T) (along the first axis):
    ĉ_j = (2/N) Σ_n s_n e^{−2πijn/N} for the integer `orders` j ≥ 1 (j < N/2: below the
    Nyquist order), ĉ_0 the mean.  |ĉ_j| is the peak amplitude of order j."""
    s = np.asarray(samples)
    N = s.shape[0]
    spec = np.fft.fft(s, axis=0)
    orders = np.asarray(orders, int)
    if np.any(orders < 0) or np.any(2 * orders >= N):
        raise ValueError(f"orders must lie in [0, {(N - 1) // 2}] for {N} samples")
    scale = np.where(orders == 0, 1.0 / N, 2.0 / N)
    return spec[orders] * scale.reshape((-1,) + (1,) * (s.ndim - 1))


def spectral_derivative(samples, period: float):
    """ds/dt of the trigonometric interpolant of a periodic signal sampled at N equally
    spaced times over one period [0, `period`) (along the first axis); the Nyquist
    component (N even) is dropped, as it has no real derivative."""
    s = np.asarray(samples, float)
    N = s.shape[0]
    k = np.fft.fftfreq(N, d=1.0 / N)
    if N % 2 == 0:
        k[N // 2] = 0.0
    factor = (2j * np.pi / period) * k
    spec = np.fft.fft(s, axis=0) * factor.reshape((-1,) + (1,) * (s.ndim - 1))
    return np.fft.ifft(spec, axis=0).real
