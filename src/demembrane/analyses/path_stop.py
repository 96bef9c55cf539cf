"""Where an equilibrium path (`path.trace_path`) ends, and why.

`PathStop` is the continuation's stop rule: it ends the path at the apex-height or
apex-stretch limit, near the material's limit, at the requested stop, after a complete
snap-through, or when the parameter falls back below its start; `PathEnd` names the
reason and `PathStop.why` says it in words (`Path.note`).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from ..membrane import Membrane
from .problem import setting

#: A path stops when a Gauss point reaches this fraction of the material's limit (the Gent
#: lock, Arruda–Boyce locking): the load rises without bound towards it, so a path in P would
#: otherwise crawl on for ever at an apex stretch that no longer changes.
LIMIT_FRACTION = 0.99


class PathEnd(enum.Enum):
    """Why a path ends."""

    APEX_LIMIT = "apex height limit"
    STRETCH_LIMIT = "apex stretch limit"
    MATERIAL_LIMIT = "material's limit"
    STOP = "reached stop"
    SNAP_COMPLETE = "rose past its maximum again"
    FELL_BACK = "fell back below its start"
    MAX_STEPS = "step budget"
    STALLED = "continuation stalled"
    VOLUME_FAILED = "volume control failed"


@dataclass
class PathStop:
    """The stop rule of a path in `parameter` from `start`, the other loads `fixed`.

    Called with each continuation step; true ends the path, with the reason in `end`
    and `why`.  `stretch_limit` None means max(10, 3λ0), λ0 at the step.
    """

    membrane: Membrane
    parameter: str
    fixed: object
    start: float
    stop: float | None
    apex_limit: float
    stretch_limit: float | None
    rise_past_max: bool
    end: PathEnd | None = None
    why: str = ""
    maximum: float | None = None  # the parameter at the first maximum passed
    minimum_passed: bool = False
    direction: float = 1.0  # the sign of dμ/ds at the last step

    def __call__(self, step) -> bool:
        self.end, self.why = self._limit_reason(step) or self._turn_reason(step) or (None, "")
        return bool(self.why)

    def _limit_reason(self, step):
        """(end, words) when the step is past the apex height, the stretch or the material's
        limit; None otherwise."""
        m = self.membrane
        h = abs(m.apex_height(step.x))
        if h > self.apex_limit:
            return PathEnd.APEX_LIMIT, (
                f"stopped at the apex height limit: {h:.4g} > apex_limit = {self.apex_limit:g} (A)"
            )
        lam = _apex_stretch(m, step.x)
        limit = self.stretch_limit
        if limit is None:
            lam0 = step.mu if self.parameter == "prestretch" else m.prestretch
            limit = max(10.0, 3.0 * lam0)
        if lam > limit:
            return PathEnd.STRETCH_LIMIT, (
                f"stopped at the stretch limit: apex stretch {lam:.4g} > stretch_limit = "
                f"{limit:g}"
                + (" (the default, max(10, 3·prestretch))" if self.stretch_limit is None else "")
                + "; pass a larger stretch_limit to go further"
            )
        if m.material.limit is not None:
            g = setting(m, self.parameter, step.mu, self.fixed)[0].gauss_state(step.x, 0.0)
            ratio = m.material.limit_ratio(g.l1, g.l2)
            if ratio >= LIMIT_FRACTION:
                lim = m.material.limit
                return PathEnd.MATERIAL_LIMIT, (
                    f"stopped at {100 * ratio:.1f}% of the material's limit "
                    f"({lim.quantity} < {lim.parameter} = {lim.bound:g}): the load rises "
                    "without bound towards it"
                )
        return None

    def _turn_reason(self, step):
        """(end, words) at the requested stop, after a complete snap-through or a fall
        below the start; None otherwise.  Tracks the maxima and minima passed."""
        if self.stop is not None and step.mu >= self.stop:
            return PathEnd.STOP, f"reached stop = {self.stop:g}"
        d = np.sign(step.tangent[-1])
        if d < 0 < self.direction and self.maximum is None:
            self.maximum = step.mu
        if d > 0 > self.direction and self.maximum is not None:
            self.minimum_passed = True
        self.direction = d if d != 0 else self.direction
        if self.rise_past_max and self.minimum_passed and step.mu > self.maximum:
            return PathEnd.SNAP_COMPLETE, (
                f"the {self.parameter} rose past its maximum again (the snap-through is complete)"
            )
        if step.mu < self.start - 1e-12:
            return PathEnd.FELL_BACK, (
                f"the {self.parameter} fell back below its start, {self.start:g}"
            )
        return None


def _apex_stretch(m: Membrane, x) -> float:
    """λ1 = λ2 at the apex, r'(0), from the first element."""
    return float(m.mesh.dN_nodes[0, 0] @ m.fields(x)[0][: m.order + 1])
