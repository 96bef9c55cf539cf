"""Bifurcations into the non-axisymmetric harmonics along an equilibrium path (issue 15).

Along a path F(x; μ) = 0 (`problem.load_problem`) the axisymmetric state stays an
equilibrium, but it is stable only while the stiffness K_n of every harmonic n
(`membrane.harmonics`) is positive definite.  The axisymmetric r–z problem (n = 0) loses
it at the fold (`fold_search`); any other family — the n = 0 torsional one, or a harmonic
n ≥ 1 — loses it at a bifurcation, where its lowest ω² (the lowest eigenvalue of
(K_n, M_n)) crosses zero: the membrane buckles into n nodal diameters (bulging for small
n, wrinkling for large n where the tension is lost).

`HarmonicWatch` checks every family at each continuation step (a banded Cholesky each) and
keeps the first interval over which one loses positive definiteness; `refine` then finds
the crossing by Brent's method on that family's lowest ω², with the path point at each
trial from the pseudo-arclength corrector of the bracketing step (`solvers.continuation`),
so the bracket may reach across a fold.  The load is located to ~1e-12 relative.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import NumericalError
from ..membrane import Membrane
from ..membrane.harmonics import RZ, families, harmonic_system, layout
from ..solvers.continuation import corrector
from ..solvers.eigen import lowest_eigenpairs_compiled
from .harmonic_stability import stiffness_positive
from .problem import LoadProblem, setting

#: Brent's tolerances on the arclength s of the bracket (s and μ are O(1)/λ0 here, and
#: ω²(s) is smooth, so the load is found to ~1e-12 relative, well inside the 1e-8 asked).
S_XTOL = 1e-14
S_RTOL = 1e-12


def lowest_omega_squared(m: Membrane, x, pressure: float, voltage: float, n: int, family: str):
    """The lowest ω² of harmonic `n`, `family` about the state x at loads (P, φ)."""
    g = m.gauss_state(np.asarray(x, float), voltage)
    lay = layout(m, n, family)
    K, M = harmonic_system(m, g, pressure, lay)
    return float(lowest_eigenpairs_compiled(K, M, lay.bandwidth, 1)[0][0])


def watched_families(harmonics) -> list[tuple[int, str]]:
    """The (n, family) pairs a bifurcation can occur in: all but the r–z problem (the fold's)."""
    return [(n, f) for n in harmonics for f in families(n) if (n, f) != (0, RZ)]


@dataclass(frozen=True)
class Bifurcation:
    """A bifurcation of the path into harmonic `harmonic`, `family`, at load μ = `mu`.

    `x` is the state there; `evaluations` the lowest-ω² evaluations Brent took.
    """

    harmonic: int
    family: str
    mu: float
    x: np.ndarray = field(repr=False)
    evaluations: int = 0


@dataclass
class HarmonicWatch:
    """Watches the harmonic families along a continuation in `parameter`, `fixed` the
    other loads; `bracket` is (step before, step after, families lost) at the first
    loss of positive definiteness, `tension_lost` the load at the first step with a
    compressive principal stress (where the wrinkling harmonics n → ∞ lose stiffness)."""

    membrane: Membrane
    parameter: str
    fixed: object
    harmonics: tuple
    bracket: tuple | None = None
    tension_lost: float | None = None
    last: object = None

    def lost(self, x, mu: float) -> list[tuple[int, str]]:
        """The watched families whose K_n is not positive definite at (x, μ)."""
        m, P, phi = setting(self.membrane, self.parameter, mu, self.fixed)
        g = m.gauss_state(np.asarray(x, float), phi)
        return [
            (n, f)
            for n, f in watched_families(self.harmonics)
            if not stiffness_positive(m, g, P, n, f)
        ]

    def start(self, step) -> list[tuple[int, str]]:
        """Check the path's first point; returns the families already unstable there."""
        self.last = step
        self._tension(step)
        return self.lost(step.x, step.mu)

    def see(self, step) -> None:
        """Check one more step (after `start`), keeping the first bracket."""
        if self.bracket is None:
            lost = self.lost(step.x, step.mu)
            if lost:
                self.bracket = (self.last, step, lost)
        self._tension(step)
        self.last = step

    def see_end(self, x, mu: float) -> None:
        """Check the end point (x, μ) of the search (a refined fold) as a last step."""
        if self.bracket is None:
            lost = self.lost(x, mu)
            if lost:
                self.bracket = (self.last, _Point(np.asarray(x, float), float(mu)), lost)

    def _tension(self, step) -> None:
        if self.tension_lost is None:
            m, _, phi = setting(self.membrane, self.parameter, step.mu, self.fixed)
            g = m.gauss_state(step.x, phi)
            st = m.material.evaluate(g.l1, g.l2, phi)
            if np.any(g.l1 * st.s1 < 0) or np.any(g.l2 * st.s2 < 0):
                self.tension_lost = float(step.mu)


@dataclass(frozen=True)
class _Point:
    """An end point of a bracket that is not a continuation step (a refined fold)."""

    x: np.ndarray
    mu: float


def refine(watch: HarmonicWatch, problem: LoadProblem, xw: float) -> Bifurcation:
    """The first bifurcation in `watch.bracket`, located by Brent's method on the lowest
    ω² of each family lost there (the earliest along the path wins).

    The path point at arclength s from the step before is the pseudo-arclength corrector
    from y_a + s·t_a (the continuation's own metric, `xw` the weight of x).
    """
    a, b, lost = watch.bracket
    m = watch.membrane
    u = m.bandwidth
    ya = np.append(a.x, a.mu)
    t = a.tangent
    wt = t * xw**2
    wt[-1] = t[-1]
    s_b = float(wt @ (np.append(b.x, b.mu) - ya))
    points = {0.0: ya}

    def point(s):
        if s not in points:
            y, _ = corrector(problem.fun, problem.dfun, u, ya + s * t, t, xw=xw)
            if y is None:
                raise NumericalError(
                    f"the {watch.parameter} path could not be followed inside the bracket of a "
                    f"bifurcation near {watch.parameter}={a.mu:.6g}; try a finer mesh"
                )
            points[s] = y
        return points[s]

    def omega2(s, n, f):
        y = point(s)
        mm, P, phi = setting(m, watch.parameter, float(y[-1]), watch.fixed)
        return lowest_omega_squared(mm, y[:-1], P, phi, n, f)

    points[s_b] = np.append(b.x, b.mu)
    best = None
    for n, f in lost:
        if not omega2(0.0, n, f) > 0.0 or not omega2(s_b, n, f) < 0.0:
            # the Cholesky verdict and the eigenvalue disagree only at ω² ≈ 0: an end
            s_root, evals = (0.0 if omega2(0.0, n, f) <= 0.0 else s_b), 0
        else:
            from scipy.optimize import brentq  # lazy: scipy's submodule is slow to import

            s_root, info = brentq(
                omega2, 0.0, s_b, args=(n, f), xtol=S_XTOL, rtol=S_RTOL, full_output=True
            )
            evals = info.function_calls
        if best is None or s_root < best[0]:
            best = (s_root, n, f, evals)
    s_root, n, f, evals = best
    y = point(s_root)
    return Bifurcation(n, f, float(y[-1]), y[:-1].copy(), evals)
