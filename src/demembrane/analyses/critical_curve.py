"""The critical curve: the fold of the equilibria in the (P, φ) plane (paper §3, Fig. 5).

Two-parameter (fold) continuation: φ is stepped and the fold system — F(x; P) = 0 with
K singular, `solvers.fold` — solved for (x, P) from a secant predictor, halving the
step in φ when it does not converge (docs/numerics.md, Continuation).  The curve runs
from the critical pressure at φ = 0 to the flat membrane's loss of tension at P = 0.
All values are normalised (docs/model.md, Normalisation).

At each φ the curve gives the first instability of the pressure path: the fold, or a
bifurcation into a harmonic n ≥ 1 (or the n = 0 torsional family) before it
(`critical.critical_pressure`).  The path at φ = 0 is watched at every step.  Below the
flat loss of tension every harmonic is stable at P = 0 (its out-of-plane stiffness is the
tension), so the region where a harmonic is unstable on the lower branch, if it reaches
the curve from inside, crosses the fold curve: each fold is checked against every
harmonic, and where one is unstable there the path at that φ is followed and watched
from P = 0 to locate the bifurcation.  Past the flat loss of tension (a path starting
inflated) every point's path is watched.  A region closed inside the stable domain,
touching neither the curve nor the axes, would be missed.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import DemembraneError
from ..membrane import Membrane, MembraneSpec, as_membrane
from ..solvers.eigen import lowest_eigenpairs
from ..solvers.fold import refine_fold
from .bifurcation import HarmonicWatch
from .checks import integer_in
from .critical import checked_harmonics, inflation_holds_tension, pressure_instability
from .display import SummaryHTML
from .equilibrium import span
from .flat import flat_critical_voltage
from .problem import load_problem

# points per critical curve: ~5 ms each at the default mesh, and up to 40× as many where the
# fold goes on past the flat loss of tension, so 2000 is minutes, not hours
MAX_CURVE_POINTS = 2000


@dataclass(frozen=True, eq=False)
class CriticalCurve(SummaryHTML):
    """The critical curve in the (P, φ) plane at one prestretch (Fig. 5).

    `pressure` (P = pA/(μH)), the first instability at each voltage (φ = Φ/(H√(μ/ε))),
    and `voltage` run from the pure-pressure end (φ = 0) to the pure-voltage end (P = 0).
    `kind` says what it is at each point ("fold", "bifurcation", "loss of tension" at
    the flat end, or "unknown" with P NaN where the path could not be watched),
    `harmonic` the harmonic n that goes unstable (0 at a fold, −1 at the flat end where
    every harmonic does, or where unknown), `fold_pressure` the fold's own pressure.
    `harmonics` are the harmonics checked.  `complete` is false where the fold
    continuation stopped early; `end` says where the curve ends.  `stats` has
    elapsed_s and points.
    """

    prestretch: float
    pressure: np.ndarray
    voltage: np.ndarray
    complete: bool = True
    end: str = ""
    stats: dict = field(default_factory=dict, repr=False)
    kind: np.ndarray = field(default_factory=lambda: np.array([], str))
    harmonic: np.ndarray = field(default_factory=lambda: np.array([], int))
    fold_pressure: np.ndarray = field(default_factory=lambda: np.array([]))
    harmonics: tuple = ()

    def _summary_fields(self) -> dict:
        return {
            "prestretch": self.prestretch,
            "pressure": self.pressure,
            "voltage": self.voltage,
            "kind": self.kind,
            "harmonics checked": span(self.harmonics),
        }

    def to_xarray(self):
        import xarray as xr

        return xr.Dataset(
            {
                "pressure": ("point", self.pressure, {"units": "mu*H/A"}),
                "voltage": ("point", self.voltage, {"units": "H*sqrt(mu/epsilon)"}),
                "kind": ("point", self.kind),
                "harmonic": ("point", self.harmonic, {"note": "-1: every harmonic at once"}),
                "fold_pressure": ("point", self.fold_pressure, {"units": "mu*H/A"}),
            },
            coords={"point": np.arange(len(self.pressure))},
            attrs={"prestretch": self.prestretch, "harmonics": span(self.harmonics)},
        )

    def plot(self, ax=None):
        """The curve in the (P, φ) plane (Fig. 5)."""
        from ..plotting import plot_critical_curves

        return plot_critical_curves([self], ax=ax)


def critical_curve(
    membrane: Membrane | MembraneSpec, *, points: int = 40, harmonics=None
) -> CriticalCurve:
    """Trace the fold in (P, φ) by fold continuation in φ (Fig. 5), `points` points in φ,
    and the first instability at each φ against `harmonics` (default 0 … 8)."""
    integer_in("points", points, 3, MAX_CURVE_POINTS)
    ns = checked_harmonics(harmonics)
    m = as_membrane(membrane)
    t0 = time.perf_counter()
    first = pressure_instability(m, 0.0, ns)
    start = first.fold
    if start is None:
        raise first.fold_error
    phi_end = flat_critical_voltage(m)
    # uniform in φ: near φ = 0 the curve is P ≈ P0 − cφ², vertical in the (P, φ) plane.
    # The last point, the flat end (a bifurcation of the flat state), is appended exactly.
    # Where inflation holds more voltage than the flat state (tension rising with the
    # stretch, small λ0), the fold goes on past φ_flat: it is followed at the same spacing
    # until it ends, and no flat end is appended.
    past_flat = inflation_holds_tension(m, phi_end * (1 + 1e-3) + 1e-6)
    if past_flat:
        h = max(phi_end, 0.05) / (points - 1)
        phis = h * np.arange(0, 40 * points)
    else:
        phis = np.linspace(0.0, phi_end, points)[:-1]
    rows = [(0.0, start.mu, *_first_of(first, start.mu))]
    # state of the continuation: the last fold (φ, x, P) and the one before it
    cur = (0.0, start.x, start.mu)
    prev = None
    _, K0 = load_problem(m, "pressure", 0.0).fun(start.x, start.mu)
    b = lowest_eigenpairs(K0, m.mass(), m.bandwidth, 1)[1][:, 0]
    stopped = False
    for phi in phis[1:]:
        step = _fold_at(m, phi, cur, prev, b)
        if step is None:
            stopped = True
            break
        prev, cur, b = step
        rows.append((phi, cur[2], *_first_at(m, phi, cur, ns, phi > phi_end)))
    if not past_flat:
        rows.append((phi_end, 0.0, 0.0, "loss of tension", -1))
    phi_list, folds, P_list, kinds, ns_list = (list(c) for c in zip(*rows))
    end = (
        f"the fold continues past the flat loss of tension (voltage={phi_end:.6g}) "
        f"and was followed to voltage={phi_list[-1]:.6g}, where it ends"
        if past_flat
        else f"the flat membrane's loss of tension at voltage={phi_end:.6g}"
    )
    return CriticalCurve(
        m.prestretch,
        np.array(P_list, float),
        np.array(phi_list, float),
        not stopped,
        end,
        {"elapsed_s": time.perf_counter() - t0, "points": len(P_list)},
        np.array(kinds, str),
        np.array(ns_list, int),
        np.array(folds, float),
        ns,
    )


def _first_of(inst, fold: float) -> tuple:
    """(P, kind, n) of the first instability `inst` of a pressure path whose fold is at
    P = `fold` (NaN where its bifurcation could not be located)."""
    b = inst.bifurcation
    if b is None:
        return fold, "fold", 0
    return b.mu, "bifurcation", b.harmonic


def _first_at(m: Membrane, phi: float, fold, ns, past_flat: bool) -> tuple:
    """(P, kind, n) of the first instability at voltage φ, the fold (φ, x, P) known.

    The path is watched from its start where a harmonic is unstable at the fold, or
    always past the flat loss of tension (see the module docstring).
    """
    _, x, P = fold
    lost = HarmonicWatch(m, "pressure", phi, ns).lost(x, P)
    if not past_flat and not lost:
        return P, "fold", 0
    try:
        inst = pressure_instability(m, phi, ns)
    except DemembraneError:
        # the path to the fold could not be watched (e.g. it starts unstable): unknown
        return np.nan, "unknown", lost[0][0] if lost else -1
    return _first_of(inst, P)


def _fold_at(m: Membrane, phi: float, cur, prev, b):
    """(prev, cur, b) after solving the fold at voltage φ from the last folds, or None.

    `cur` and `prev` are the last two folds (φ, x, P), `b` the border vector (the null
    vector of K at `cur`).  The step in φ is halved until the fold system converges
    (at most 10 times).
    """
    target = phi
    for _ in range(10):
        fun, resid, dfun = load_problem(m, "pressure", target)
        phi0, x0, P0 = cur
        if prev is not None:  # secant predictor from the last two folds
            r = (target - phi0) / (phi0 - prev[0])
            xg, Pg = x0 + r * (x0 - prev[1]), P0 + r * (P0 - prev[2])
        else:
            xg, Pg = x0, P0
        res = refine_fold(fun, resid, dfun, m.bandwidth, xg, Pg, b)
        if not res.converged or res.mu <= 0:
            res = refine_fold(fun, resid, dfun, m.bandwidth, x0, P0, b)
        if res.converged and res.mu > 0:
            prev, cur, b = cur, (target, res.x, res.mu), res.null_vector
            if target == phi:
                return prev, cur, b
            target = phi
        else:
            target = 0.5 * (phi0 + target)
    return None
