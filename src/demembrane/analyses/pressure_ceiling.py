"""The highest pressure the pressure path at one voltage reaches: one path for a whole
column of a tuning grid (paper §3, Fig. 4; §5, Fig. 9).

A load (P, φ) beyond the critical state is refused by `solve_equilibrium` after following
its own loading ray s·(P, φ) past the limit point to the end of the search
(`through_limit.continue_to_load`), about half a second a point.  A tuning grid has many
such loads at one voltage (a column of pressures); `pressure_ceiling` follows the
pressure path at that voltage once, through its fold (the critical pressure P_c) to the
end of the same search, and `Ceiling.refuses` a pressure above every pressure the path
reaches.  All values are normalised (docs/model.md, Normalisation).

Why a refusal is proven (not guessed):

* the path is `path.trace_path` in P at fixed φ from the unloaded state at φ (the state
  loading reaches first), every step a converged equilibrium, its limit points refined
  to ~1e-10 in P by the minimally augmented system (`solvers.fold.refine_fold`); it is
  followed to an apex stretch of max(10, 3λ0) — the end of the search of the loading
  ray — or until the pressure falls back below zero (where the ray's search ends too);
* `Ceiling.top` is the largest pressure anywhere on it (steps and refined maxima, so the
  fold P_c and any later maximum; a path with a peak of its steps' pressures and no
  refined maximum beside it gets no ceiling), and a pressure is refused only above
  top·(1 + `MARGIN`), a margin 100 times the fold's tolerance: the path holds no
  equilibrium at all at such a (P, φ), stable or not;
* a stable state the loading ray reached at s = 1 would be an axisymmetric equilibrium
  at voltage φ within the searched stretch.  For a material without a locking stretch
  (neo-Hookean, Mooney–Rivlin) the axisymmetric states at fixed φ form that one pressure
  path — the premise on which `through_limit` already refuses a stalled load beyond
  P_c(φ) — so there is none: the ray fails too, with the same meaning ("beyond the
  critical state; the critical pressure at voltage=φ is P_c").  A path that turns back
  up past its fold within the searched stretch (an N-shaped p–v curve) raises `top`
  with it, so a load it holds again is never refused.  A material with a locking
  stretch (Gent, Arruda–Boyce), whose loading stalls at the material's limit rather
  than past a fold, gets no ceiling: every point is solved on its own.

Where the path cannot be followed to the end of the search (a stall, the step budget, no
fold, a start that fails), there is no ceiling either: the column's points are solved one
by one as before.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DemembraneError
from ..membrane import Membrane
from .critical import beyond_critical
from .path import PathEnd, trace_path
from .problem import locking_stretch

#: Relative margin above the path's highest pressure before a load is refused: 100 times
#: the 1e-10 to which its fold is refined (the steps themselves are converged to 1e-10).
MARGIN = 1e-8

#: Continuation steps of the column's path (the loading ray's search takes at most 2000).
MAX_STEPS = 2000


@dataclass(frozen=True)
class Ceiling:
    """The pressure path at voltage φ of one membrane, followed to the end of the search.

    critical : P_c, its first fold (the critical pressure at φ, normalised μH/A).
    top : the largest pressure anywhere on the path (≥ P_c).
    end : how the path ends past the fold, as a clause of the refusal.
    """

    voltage: float
    critical: float
    top: float
    end: str

    def refuses(self, pressure: float) -> bool:
        """Whether no equilibrium at (`pressure`, φ) lies on the path (see the module)."""
        return pressure > self.top * (1.0 + MARGIN)

    def refusal(self, m: Membrane, pressure: float) -> str:
        """The sentence refusing (`pressure`, φ), as `solve_equilibrium` words it."""
        text = beyond_critical(m, pressure, self.voltage, self.critical)[0]
        return (
            f"no stable equilibrium at pressure={pressure:g}, voltage={self.voltage:g} for "
            f"prestretch={m.prestretch:g}: the load is beyond the critical state" + text + self.end
        )


def pressure_ceiling(m: Membrane, voltage: float) -> Ceiling | None:
    """The `Ceiling` of the pressure path at `voltage` (checked, ≥ 0), or None where no
    refusal can be proven from it (a stiffening material, a path that cannot be followed
    to the end of the search or has no fold; see the module)."""
    if np.isfinite(locking_stretch(m)):
        return None
    try:
        path = trace_path(
            m,
            0.0,
            voltage,
            parameter="pressure",
            max_steps=MAX_STEPS,
            apex_limit=1e9,  # no height limit: the search ends on the apex stretch
            harmonics=(0,),
        )
    except DemembraneError:
        return None
    maxima = [lp.value for lp in path.limit_points if lp.kind == "maximum"]
    if not maxima or path.limit_points[0].kind != "maximum":
        return None
    P = np.asarray(path.pressure)
    # each peak of the steps' pressures has a maximum of the path beside it: one whose
    # refinement failed would be missing from `top`, and then nothing is proven
    peaks = int(np.count_nonzero((P[1:-1] >= P[:-2]) & (P[1:-1] > P[2:])))
    if len(maxima) < peaks:
        return None
    if path.end == PathEnd.STRETCH_LIMIT:
        lam = float(path.apex_stretch[-1])
        end = (
            f"; past it the pressure at voltage={voltage:g} falls as the membrane inflates, "
            f"followed to apex stretch {lam:.3g} (the end of the search, max(10, "
            f"3·prestretch) = {max(10.0, 3.0 * m.prestretch):g}) without regaining the load"
        )
    elif path.end == PathEnd.FELL_BACK:
        end = (
            f"; past it the pressure path at voltage={voltage:g} turns back to zero pressure "
            "without regaining the load"
        )
    else:
        return None
    top = max(float(np.max(P)), *maxima)
    return Ceiling(float(voltage), float(maxima[0]), top, end)
