"""The critical curve: the fold of the equilibria in the (P, φ) plane (paper §3, Fig. 5).

Two-parameter (fold) continuation: φ is stepped and the fold system — F(x; P) = 0 with
K singular, `solvers.fold` — solved for (x, P) from a secant predictor, halving the
step in φ when it does not converge (docs/numerics.md, Continuation).  The curve runs
from the critical pressure at φ = 0 to the flat membrane's loss of tension at P = 0.
All values are normalised (docs/model.md, Normalisation).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..membrane import Membrane, MembraneSpec, as_membrane
from ..solvers.eigen import lowest_eigenpairs
from ..solvers.fold import refine_fold
from .checks import integer_in
from .critical import critical_pressure, critical_voltage, inflation_holds_tension
from .display import SummaryHTML
from .problem import load_problem

# points per critical curve: ~5 ms each at the default mesh, and up to 40× as many where the
# fold goes on past the flat loss of tension, so 2000 is minutes, not hours
MAX_CURVE_POINTS = 2000


@dataclass(frozen=True, eq=False)
class CriticalCurve(SummaryHTML):
    """The critical curve in the (P, φ) plane at one prestretch (Fig. 5).

    `pressure` (P = pA/(μH)) and `voltage` (φ = Φ/(H√(μ/ε))) run from the pure-pressure
    end (φ = 0) to the pure-voltage end (P = 0).  `complete` is false where the fold
    continuation stopped early; `end` says where the curve ends.  `stats` has
    elapsed_s and points.
    """

    prestretch: float
    pressure: np.ndarray
    voltage: np.ndarray
    complete: bool = True
    end: str = ""
    stats: dict = field(default_factory=dict, repr=False)

    def _summary_fields(self) -> dict:
        return {"prestretch": self.prestretch, "pressure": self.pressure, "voltage": self.voltage}

    def to_xarray(self):
        import xarray as xr

        return xr.Dataset(
            {
                "pressure": ("point", self.pressure, {"units": "mu*H/A"}),
                "voltage": ("point", self.voltage, {"units": "H*sqrt(mu/epsilon)"}),
            },
            coords={"point": np.arange(len(self.pressure))},
            attrs={"prestretch": self.prestretch},
        )

    def plot(self, ax=None):
        """The curve in the (P, φ) plane (Fig. 5)."""
        from ..plotting import plot_critical_curves

        return plot_critical_curves([self], ax=ax)


def critical_curve(membrane: Membrane | MembraneSpec, *, points: int = 40) -> CriticalCurve:
    """Trace the fold in (P, φ) by fold continuation in φ (Fig. 5), `points` points in φ."""
    integer_in("points", points, 3, MAX_CURVE_POINTS)
    m = as_membrane(membrane)
    t0 = time.perf_counter()
    start = critical_pressure(m, 0.0)
    phi_end = critical_voltage(m, 0.0).voltage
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
    P_list, phi_list = [start.pressure], [0.0]
    # state of the continuation: the last fold (φ, x, P) and the one before it
    cur = (0.0, start.x, start.pressure)
    prev = None
    _, K0 = load_problem(m, "pressure", 0.0).fun(start.x, start.pressure)
    b = lowest_eigenpairs(K0, m.mass(), m.bandwidth, 1)[1][:, 0]
    stopped = False
    for phi in phis[1:]:
        step = _fold_at(m, phi, cur, prev, b)
        if step is None:
            stopped = True
            break
        prev, cur, b = step
        P_list.append(cur[2])
        phi_list.append(phi)
    if not past_flat:
        P_list.append(0.0)
        phi_list.append(phi_end)
    end = (
        f"the fold continues past the flat loss of tension (voltage={phi_end:.6g}) "
        f"and was followed to voltage={phi_list[-1]:.6g}, where it ends"
        if past_flat
        else f"the flat membrane's loss of tension at voltage={phi_end:.6g}"
    )
    return CriticalCurve(
        m.prestretch,
        np.array(P_list),
        np.array(phi_list),
        not stopped,
        end,
        {"elapsed_s": time.perf_counter() - t0, "points": len(P_list)},
    )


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
