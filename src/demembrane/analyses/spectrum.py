"""The dominant frequency of a response and its class relative to the excitation
(harmonic, superharmonic, subharmonic; paper §6, eq 25)."""

from __future__ import annotations

import numpy as np
from scipy.linalg import eigh

from ..solvers import banded
from .trajectory import Trajectory

#: The measured part of a run must span this many periods of the response's lowest
#: frequency ω_low (the subharmonic Ω_exc/2 or the first natural frequency ω1, whichever is
#: lower) for the dominant frequency to be resolved; a shorter run is flagged (its amplitude
#: stands, its dominant frequency and class do not).  The Hann window's main lobe spans ±2
#: bins of 2π/T: with 4 periods of ω_low a bin is ω_low/4 wide, so peaks at ω_low and 2ω_low
#: (the subharmonic and the harmonic of one excitation) lie 4 bins apart, outside each
#: other's main lobe.
SPECTRUM_PERIODS = 4

HARMONIC = "harmonic"
SUPERHARMONIC = "superharmonic"
SUBHARMONIC = "subharmonic"
OTHER = "other"


def dominant_frequency(t: np.ndarray, y: np.ndarray) -> float:
    """Angular frequency of the largest spectral peak of y(t) (mean removed).

    Hann window, zero-padded FFT and a parabolic fit of the log-magnitude
    around the peak: accurate to a small fraction of 2π/T.
    """
    y = np.asarray(y, float) - np.mean(y)
    n = y.size
    if n < 8 or not np.any(y):
        return 0.0
    dt = (t[-1] - t[0]) / (n - 1)
    nfft = 1 << int(np.ceil(np.log2(4 * n)))
    spec = np.abs(np.fft.rfft(y * np.hanning(n), nfft))
    k = int(np.argmax(spec[1:])) + 1
    if 1 <= k < spec.size - 1:
        a, b, c = np.log(spec[k - 1 : k + 2] + 1e-300)
        k = k + 0.5 * (a - c) / (a - 2 * b + c)
    return float(2 * np.pi * k / (nfft * dt))


def classify(dominant: float, omega: float, tol: float = 0.1) -> str:
    """harmonic (≈ Ω), superharmonic (≈ 2Ω), subharmonic (≈ Ω/2) or other.

    `tol` is the accepted relative deviation of dominant/Ω from 1, 2 or ½.
    """
    if omega <= 0 or dominant <= 0:
        return OTHER
    ratio = dominant / omega
    for target, name in ((1.0, HARMONIC), (2.0, SUPERHARMONIC), (0.5, SUBHARMONIC)):
        if abs(ratio / target - 1) <= tol:
            return name
    return OTHER


def first_natural_frequency(traj: Trajectory) -> float:
    """ω1 of the membrane about the initial state of `traj` (under the loads at t = 0)."""
    m = traj.membrane
    P0 = float(np.asarray(traj.loads.pressure(np.array([0.0])))[0])
    phi0 = abs(float(np.asarray(traj.loads.voltage(np.array([0.0])))[0]))
    _, K = m.residual_and_tangent(traj.samples[0], P0, phi0)
    w2 = eigh(
        banded.to_dense(K, m.bandwidth),
        banded.to_dense(m.mass(), m.bandwidth),
        eigvals_only=True,
        subset_by_index=[0, 0],
    )[0]
    return float(np.sqrt(abs(w2)))


def spectrum_flag(traj: Trajectory, excitation: float, measured: float) -> tuple:
    """A flag (one message, or none) when the `measured` time spans fewer than
    `SPECTRUM_PERIODS` periods of the response's lowest frequency: the subharmonic
    `excitation`/2, or ω1 (`first_natural_frequency`) if lower."""
    low = min(0.5 * excitation, first_natural_frequency(traj))
    if not low > 0:
        low = 0.5 * excitation
    periods = measured * low / (2 * np.pi)
    if periods >= SPECTRUM_PERIODS:
        return ()
    return (
        f"dominant frequency not resolved: the measured run spans {periods:.3g} periods of "
        f"the response's lowest frequency (the subharmonic or mode 1), fewer than "
        f"{SPECTRUM_PERIODS}; the amplitude stands, the dominant frequency and the response "
        "class do not: lengthen the run",
    )
