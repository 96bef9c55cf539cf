"""Snap-through of a strain-stiffening membrane at fixed voltage (paper §3).

Under pressure control the p–v curve of a stiffening material (Gent, Arruda–Boyce)
rises to a maximum, falls to a minimum and rises again.  Loading past the maximum the
membrane jumps, at that pressure, to the stable state on the upper branch; unloading
past the minimum it jumps back down.  `snap_through` traces the pressure path
(`path.trace_path`) and solves both jumps' end states.  All values are normalised
(docs/model.md, Normalisation).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field

import numpy as np

from ..errors import InputError, NumericalError
from ..membrane import Membrane, MembraneSpec, as_membrane
from .checks import loads
from .display import SummaryHTML
from .path import LimitPoint, Path, PathEnd, trace_path
from .problem import default_stretch_limit, locking_stretch
from .solve import solve_equilibrium

#: Continuation steps of the snap-through trace.
MAX_STEPS = 2000


@dataclass(frozen=True)
class Jump:
    """A jump between stable branches at `pressure`: the volume (A³) and apex height (A)
    before and after it."""

    pressure: float
    volume_before: float
    volume_after: float
    apex_height_before: float
    apex_height_after: float

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True, eq=False)
class SnapThrough(SummaryHTML):
    """Snap-through of a strain-stiffening membrane at fixed voltage (paper §3).

    Attributes
    ----------
    maximum, minimum : LimitPoint, the pressure's maximum and the minimum after it.
    jump_up : the jump at the maximum, from the lower to the upper branch.
    jump_down : the jump at the minimum, from the upper to the lower branch.
    path : the traced Path.
    """

    maximum: LimitPoint
    minimum: LimitPoint
    jump_up: Jump
    jump_down: Jump
    path: Path = field(repr=False, default=None)

    def _summary_fields(self) -> dict:
        return {
            "maximum pressure": self.maximum.pressure,
            "minimum pressure": self.minimum.pressure,
            **{f"jump up {k}": v for k, v in self.jump_up.to_dict().items()},
        }

    def to_xarray(self):
        """The traced path, with the limit points and jumps as attributes."""
        ds = self.path.to_xarray()
        ds.attrs["snap_through"] = json.dumps(self.to_dict())
        return ds

    def plot(self, ax=None):
        return self.path.plot(ax=ax)

    def to_dict(self) -> dict:
        def lp(p):
            return {
                "pressure": p.pressure,
                "voltage": p.voltage,
                "volume": p.volume,
                "apex_height": p.apex_height,
                "apex_stretch": p.apex_stretch,
            }

        return {
            "maximum": lp(self.maximum),
            "minimum": lp(self.minimum),
            "jump_up": self.jump_up.to_dict(),
            "jump_down": self.jump_down.to_dict(),
        }


def snap_through(
    membrane: Membrane | MembraneSpec,
    voltage: float = 0.0,
    *,
    stop_pressure: float | None = None,
    ds: float = 0.02,
) -> SnapThrough:
    """Both limit points of a snap-through at voltage φ and the jumps between stable branches.

    The pressure path is traced until it rises past its maximum again, up to
    98% of the material's equibiaxial limit stretch (the pressure rises
    without bound before it, so a minimum lies well inside) or, for a material
    without one, an apex stretch of max(10, 3λ0), within 2000 steps of arclength `ds`,
    or until the pressure passes `stop_pressure`.
    A neo-Hookean membrane (also Mooney–Rivlin with α = 0) has no
    snap-through: its pressure only falls past the maximum, as it inflates
    without bound; it is refused at once, without a trace.

    Raises
    ------
    InputError
        No snap-through: the traced path has no maximum followed by a minimum
        (the message says how far it was traced and why it ended).
    NumericalError
        The trace ended (step budget, a stalled step) before it could tell.
    """
    m = as_membrane(membrane)
    _, phi = loads(0.0, voltage)
    setting = f"prestretch={m.prestretch:g}, voltage={phi:g}"
    if _never_stiffens(m.material):
        raise InputError(
            f"no snap-through at {setting} for {_material_words(m.material)}: it does not "
            "stiffen, so past its maximum (the critical pressure) the pressure only falls as "
            "the membrane inflates and no minimum follows; snap-through needs a "
            "strain-stiffening material (e.g. gent, arruda-boyce)"
        )
    P0 = 0.0 if m.prestretch > 1.0 + 1e-6 else 1e-3  # a slack membrane starts inflated
    path = trace_path(
        m,
        P0,
        phi,
        parameter="pressure",
        ds=ds,
        ds_max=4 * ds,
        max_steps=MAX_STEPS,
        apex_limit=max(50.0, 20.0 * m.prestretch),
        stretch_limit=_snap_stretch_limit(m),
        stop=stop_pressure,
        rise_past_max=True,
    )
    maxima = [p for p in path.limit_points if p.kind == "maximum"]
    minima = [p for p in path.limit_points if p.kind == "minimum" and maxima]
    minima = [p for p in minima if p.volume > maxima[0].volume]
    if not maxima or not minima:
        _refuse_no_snap(m, setting, path, maxima)
    mx, mn = maxima[0], minima[0]
    up = _branch_state(m, phi, path, mx, mn, mx.pressure * (1 - 1e-9), upper=True)
    down = _branch_state(m, phi, path, mx, mn, mn.pressure * (1 + 1e-9), upper=False)
    jump_up = Jump(mx.pressure, mx.volume, up.volume, mx.apex_height, up.apex_height)
    jump_down = Jump(mn.pressure, mn.volume, down.volume, mn.apex_height, down.apex_height)
    return SnapThrough(mx, mn, jump_up, jump_down, path)


def _branch_state(m, phi, path: Path, mx: LimitPoint, mn: LimitPoint, P: float, upper: bool):
    """The stable state at pressure P on the upper branch (past the minimum's volume) or
    the lower one (before the maximum's volume), by Newton from the traced path."""
    vols = path.volume
    Ps = path.pressure
    ref = mn.volume if upper else mx.volume
    best = None
    for i in range(len(Ps) - 1):
        lo, hi = sorted((Ps[i], Ps[i + 1]))
        beyond = vols[i] > ref if upper else vols[i + 1] < ref
        if lo <= P <= hi and beyond and (best is None or (upper and best is None)):
            t = (P - Ps[i]) / (Ps[i + 1] - Ps[i]) if Ps[i + 1] != Ps[i] else 0.0
            best = (1 - t) * path.states[i] + t * path.states[i + 1]
            if upper:
                break
    if best is None:
        # the trace's own limit is no option of snap_through: name no keyword to pass
        why = (path.note or "no reason given").split("; pass a larger")[0]
        why = why.replace("stretch_limit = ", "the end of the snap-through trace, ")
        raise NumericalError(
            f"no stable branch found at pressure={P:g} for the jump: the traced path "
            f"ends at pressure={path.pressure[-1]:.6g} ({why})"
        )
    return solve_equilibrium(m, P, phi, initial=best)


def _never_stiffens(material) -> bool:
    """Whether the material is neo-Hookean (built in, or Mooney–Rivlin with α = 0).

    Its equibiaxial tension grows only like λ, so an inflating membrane's
    pressure falls without bound past the maximum: no minimum, no snap-through.
    Mooney–Rivlin with α > 0 stiffens (the I2 term) and may snap; a formula
    may do anything, so it is traced.
    """
    if material.name == "neo-hookean":
        return True
    return material.name == "mooney-rivlin" and material.params.get("alpha") == 0.0


def _snap_stretch_limit(m: Membrane) -> float:
    """Apex stretch at which `snap_through` ends its trace (see there)."""
    lock = locking_stretch(m)
    return 0.98 * lock if np.isfinite(lock) else default_stretch_limit(m)


def _material_words(material) -> str:
    args = ", ".join(f"{k} = {v:g}" for k, v in material.params.items())
    return f"{material.name}" + (f" ({args})" if args else "")


def _refuse_no_snap(m: Membrane, setting: str, path: Path, maxima) -> None:
    """Raise why the traced pressure path shows no snap-through (see `snap_through`)."""
    what = _material_words(m.material)
    top = float(np.max(path.apex_stretch))
    note = path.note or "no reason given"
    if path.end in (PathEnd.MAX_STEPS, PathEnd.STALLED):
        raise NumericalError(
            f"the pressure path at {setting} for {what} ended before it could show whether "
            f"there is a snap-through ({note}; apex stretch {top:.4g} reached); "
            "try a finer mesh (elements, order)"
        )
    if maxima:
        found = (
            f"has a maximum (the critical pressure {maxima[0].pressure:.6g}) but no minimum "
            f"after it up to apex stretch {top:.4g}"
        )
    else:
        found = f"rises without a maximum up to apex stretch {top:.4g}"
    lock = locking_stretch(m)
    lim = m.material.limit
    if path.end is PathEnd.STRETCH_LIMIT:
        note = (
            f"traced to 98% of the equibiaxial stretch at the material's limit {lim.describe()}"
            if np.isfinite(lock)
            else f"traced to apex stretch max(10, 3·prestretch) = {default_stretch_limit(m):.4g}"
        )
    elif path.end is PathEnd.APEX_LIMIT:
        note = f"traced to an apex height of {max(50.0, 20.0 * m.prestretch):g} A"
    if lim is not None and np.isfinite(lock) and lock > 1.5 * top:
        why = (
            f"; its limit {lim.describe()} lies far beyond that, so over the traced range it "
            "behaves like a neo-Hookean membrane, whose pressure only falls past the maximum"
        )
    else:
        why = ""
    raise InputError(
        f"no snap-through at {setting} for {what}: the pressure path {found} ({note}){why}"
    )
