"""The single-mode (Mathieu) reduction of the membrane about its static state.

Mode n of the membrane under P and Φ = Φdc + Φac sin Ωt (eqs 24–25 of the paper,
docs/model.md), alone: a Mathieu equation whose stiffness is modulated by Φ².  Its first-
order principal tongue predicts where and how wide the membrane's principal tongue is
(`stability_chart` uses it to search, and draws it next to the traced tongue).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..membrane import Damping, Membrane, MembraneSpec, as_membrane
from ..solvers import banded
from .period_map import PeriodMap


@dataclass(frozen=True)
class MathieuReduction:
    """The single-mode reduction of the membrane about its static state (P, Φdc).

    Mode n, mass-normalised ψ: q̈ + ω_n²(1 + h(φac) sin Ω_e t) q = 0, with the stiffness
    modulation h = ψᵀ(∂K/∂s + ∂K/∂x·X_s)ψ/ω_n² · Δs, s = φ²: the direct part through the
    dielectric term and the part from the harmonic orbit X_s = −(K − Ω_e²M)⁻¹ ∂f/∂s (at the
    tip Ω_e = 2ω_n) it rides on.  Δs = 2Φdc·φac (the amplitude of Φ² at Ω), or φac²/2
    when Φdc = 0 (at 2Ω).  `depth` is h per unit Δs.  The mean of Φ² also rises by
    φac²/2, which moves ω_n² by `mean_depth`·ω_n² per unit s (the static X = −K⁻¹∂f/∂s):
    first order in the modulation when Φdc = 0, second order otherwise.

    mode : n (1-based).  omega_n : ω_n (normalised).  voltage : Φdc (normalised).
    zeta : the mode's viscous damping ratio ζ_n.
    """

    mode: int
    omega_n: float
    depth: float
    voltage: float
    mean_depth: float = 0.0
    zeta: float = 0.0

    def modulation(self, ac: float) -> float:
        """|h| at φac = `ac`."""
        ds = 2 * self.voltage * ac if self.voltage != 0.0 else 0.5 * ac * ac
        return abs(self.depth * ds)

    def principal_tongue(self, ac: float) -> tuple[float, float] | None:
        """First-order boundaries (Ω_left, Ω_right) of the principal tongue, AC frequency:
        Ω_e = 2ω_n(1 ∓ ¼√(h² − 16ζ²)) (Mathieu: δ = ¼ ± ε/2 without damping); None below
        the threshold h = 4ζ."""
        h = self.modulation(ac)
        if h < 4 * self.zeta:
            return None
        d = 0.25 * np.sqrt(h * h - 16 * self.zeta**2)
        f = 1.0 if self.voltage != 0.0 else 0.5
        w = self.omega_n * np.sqrt(max(1.0 + self.mean_depth * 0.5 * ac * ac, 0.0))
        return float(2 * w * (1 - d) * f), float(2 * w * (1 + d) * f)


def single_mode_reduction(
    membrane: Membrane | MembraneSpec,
    pressure: float,
    voltage: float,
    *,
    mode: int = 1,
    damping: Damping | None = None,
) -> MathieuReduction:
    """The `MathieuReduction` of `mode` about the static state at P = `pressure`,
    Φdc = `voltage` (normalised; derivatives by central differences); with `damping`, the
    mode's damping ratio too."""
    m = as_membrane(membrane, "dynamics")
    u = m.bandwidth
    pm = PeriodMap(m, pressure, voltage)
    x, K0 = pm.static.x, pm.stiffness
    M = banded.to_dense(m.mass(), u)

    def K(x, s):
        return banded.to_dense(m.residual_and_tangent(x, pressure, np.sqrt(s))[1], u)

    s0 = voltage * voltage
    e = 1e-4 * max(s0, 1e-2)  # a relative step in s = φ² (s0 ± e stays ≥ 0)
    psi, wn = pm.modes[:, mode - 1], float(pm.natural[mode - 1])
    lo = max(s0 - e, 0.0)
    Ks = (K(x, s0 + e) - K(x, lo)) / (s0 + e - lo)
    fs = (m.residual(x, pressure, np.sqrt(s0 + e)) - m.residual(x, pressure, np.sqrt(lo))) / (
        s0 + e - lo
    )
    X = -np.linalg.solve(K0 - (2 * wn) ** 2 * M, fs)
    h = 1e-6 / max(np.abs(X).max(), 1e-300)
    DK = (K(x + h * X, s0) - K(x - h * X, s0)) / (2 * h)
    depth = float(psi @ (Ks + DK) @ psi) / wn**2
    X0 = -np.linalg.solve(K0, fs)
    h0 = 1e-6 / max(np.abs(X0).max(), 1e-300)
    DK0 = (K(x + h0 * X0, s0) - K(x - h0 * X0, s0)) / (2 * h0)
    mean = float(psi @ (Ks + DK0) @ psi) / wn**2
    zeta = 0.0
    if damping is not None and damping.ratio > 0:
        zeta = float(damping.ratio_at(pm.natural)[mode - 1])
    return MathieuReduction(mode, wn, depth, float(voltage), mean, zeta)
