"""Floquet test functions g(Ω, φac) of the Arnold tongues: negative inside a tongue.

Φ = Φdc + Φac sin Ωt (eq 24 of the paper, docs/model.md), so Φ² = Φdc² + 2ΦdcΦac sin Ωt + …
(eq 25) modulates the stiffness of the membrane, and its harmonic response (period T_e,
`periodic`) loses stability in tongues that grow from the tips Ω_e ≈ 2ω_n/k (Ω_e the
excitation frequency: Ω, or 2Ω when Φdc = 0): through a multiplier −1 (period doubling)
for odd k, through +1 for even k.

On a tongue's boundary g = (μ1 ∓ 1)(μ2 ∓ 1) = 0, where μ1, μ2 are the two Floquet
multipliers of the harmonic orbit whose eigenvectors carry most of mode n (a complex pair
on the unit circle outside, or damped inside it: g > 0; a real pair straddling ∓1 inside
the tongue: g < 0).  `MembraneFloquetTest` is that g for the membrane (the harmonic orbit
carried from the previous point by shooting), `MathieuTest` for the Mathieu equation.
They are traced by `solvers.tongue` (through `stability_chart.trace_tongue`).

Where another mode's multipliers meet the pair (a Krein collision: the boundary of a tongue
crosses a thin tongue of another mode, e.g. the k = 3 tongue of mode 4 on the left boundary
of mode 1's principal tongue in the paper's case), their eigenvectors mix: the pair, hence
g, is not defined.  `MembraneFloquetTest.clear` says so after each evaluation.
"""

from __future__ import annotations

import numpy as np

from ..errors import NumericalError
from ..membrane import Damping, Membrane, MembraneSpec, as_membrane
from ..solvers import banded
from .krylov import Monodromy, dense_monodromy
from .period_map import PeriodMap
from .shooting import shoot_or_ramp

#: Above this many unknowns the multipliers would come from shift-invert Arnoldi about ∓1
#: (the `NEAREST` nearest, `krylov.Monodromy.near`) instead of the whole monodromy; None
#: (the default): never.  A review found Arnoldi unfit for the tongue test: on a boundary,
#: where a multiplier is at ∓1, its inner solves stall; away from it the `NEAREST` often
#: miss mode n's pair among the many high modes near ∓1 (a wrong g); and it took 250–7000
#: products against the 2n of the whole monodromy.  Kept switchable for study.
ARNOLDI_LIMIT: int | None = None
#: How many multipliers nearest ∓1 Arnoldi finds (the pair and its neighbours, for
#: `clear`).
NEAREST = 6


def pair_test(mu, weight, target):
    """(μ1 − target)(μ2 − target) for the two multipliers μ of largest `weight`."""
    k = np.argsort(-weight)[:2]
    return float(((mu[k[0]] - target) * (mu[k[1]] - target)).real)


class MembraneFloquetTest:
    """g(Ω, φac) for tongue (n, k) of the membrane's harmonic response (see module doc).

    Parameters
    ----------
    membrane : Membrane or MembraneSpec (the dynamics mesh, `MeshSpec.named("dynamics")`).
    pressure, voltage : P and Φdc (normalised, docs/model.md).
    mode, k : the tongue's mode n (1-based) and order k (odd: multiplier −1; even: +1).
    omega_min : the lowest Ω it will be evaluated at (fixes the time step, `PeriodMap`).
    damping : optional `Damping`.

    After each evaluation `clear` says whether the pair is unambiguous: mode n carries
    more than half of the modal energy ω_j²|q_j|² + |q̇_j|² of the eigenvectors of exactly
    two multipliers (of all of them; of the `NEAREST` to ∓1 if Arnoldi is switched on,
    `ARNOLDI_LIMIT`).  Where another mode's multipliers collide with
    the pair (a Krein collision: a combination resonance crossing the tongue) the
    eigenvectors mix, the pair is not defined, and neither is the boundary g = 0.  `clear`
    is also False where the orbit's provider sets `unique` False: another harmonic orbit
    coexists with the one from rest (`tongue_orbits`).  `evaluations` counts the calls.
    """

    def __init__(
        self,
        membrane: Membrane | MembraneSpec,
        pressure: float,
        voltage: float,
        *,
        mode: int,
        k: int,
        omega_min: float,
        damping: Damping | None = None,
    ):
        m = as_membrane(membrane, "dynamics")
        self.pm = PeriodMap(m, pressure, voltage, damping=damping, omega_min=omega_min)
        pm = self.pm
        self.omega_n = pm.natural
        mass = banded.to_dense(m.mass(), m.bandwidth)
        self.psiM = pm.modes.T @ mass  # modal coordinates q = Ψᵀ M x
        self.mode = mode
        self.target = -1.0 if k % 2 else 1.0
        self.y = pm.static_state()
        self.a = 0.0
        self.evaluations = 0
        self.clear = True

    @property
    def dense_multipliers(self) -> bool:
        """Whether the multipliers come from the whole monodromy (not Arnoldi)."""
        return ARNOLDI_LIMIT is None or self.pm.n <= ARNOLDI_LIMIT

    def orbit(self, omega, a):
        """The harmonic orbit's state at t = 0 and its monodromy at (Ω, φac), from the
        last orbit found; the state is kept for the next call."""
        y, mon, _, _ = shoot_or_ramp(self.pm, omega, a, self.y)
        self.y, self.a = y, a
        return y, mon

    def __call__(self, omega, a):
        if a < 0 or omega <= 0:
            raise NumericalError("outside the chart")
        self.evaluations += 1
        _, mon = self.orbit(omega, a)
        if ARNOLDI_LIMIT is not None and self.pm.n > ARNOLDI_LIMIT and isinstance(mon, Monodromy):
            mu, vec = mon.near(self.target, NEAREST)
        else:
            mu, vec = np.linalg.eig(dense_monodromy(mon))
        n = self.pm.n
        q = self.psiM @ vec[:n]
        qd = self.psiM @ vec[n:]
        energy = (self.omega_n[:, None] ** 2) * np.abs(q) ** 2 + np.abs(qd) ** 2
        share = energy[self.mode - 1] / energy.sum(axis=0)
        s = np.sort(share)[::-1]
        # and the orbit is the one from rest (False where `tongue_orbits.PredictedOrbits`
        # found another harmonic orbit coexisting with it)
        self.clear = bool(s[1] > 0.5 > s[2]) and getattr(self, "unique", True)
        return pair_test(mu, share, self.target)


class MathieuTest:
    """g(Ω, a) for the Mathieu equation q̈ + 2ζω_n q̇ + ω_n²(1 + h·a cos Ωt) q = 0.

    With ω_n = h = 1, in Mathieu's form x'' + (δ + ε cos τ) x = 0 (τ = Ωt): δ = 1/Ω²,
    ε = a/Ω².  The monodromy is integrated to 1e-12 (DOP853); g = (μ1 ∓ 1)(μ2 ∓ 1) =
    1 ± tr M + det M for the ∓1 tongues (k odd / even).
    """

    def __init__(self, k, zeta=0.0, omega_n=1.0, depth=1.0):
        self.target = -1.0 if k % 2 else 1.0
        self.zeta, self.omega_n, self.depth = zeta, omega_n, depth

    def monodromy(self, omega, a):
        z, w, h = self.zeta, self.omega_n, self.depth

        def rhs(t, y):
            q, qd, p, pd = y
            c = w * w * (1.0 + h * a * np.cos(omega * t))
            return [qd, -2 * z * w * qd - c * q, pd, -2 * z * w * pd - c * p]

        from scipy.integrate import solve_ivp  # lazy: scipy's submodule is slow to import

        s = solve_ivp(rhs, (0, 2 * np.pi / omega), [1, 0, 0, 1], "DOP853", rtol=1e-12, atol=1e-14)
        y = s.y[:, -1]
        return np.array([[y[0], y[2]], [y[1], y[3]]])

    def __call__(self, omega, a):
        mu = np.linalg.eigvals(self.monodromy(omega, a))
        return pair_test(mu, np.ones(2), self.target)
