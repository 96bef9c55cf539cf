"""Tuning of the natural frequencies by prestretch, pressure and voltage (§5, Figs 8–9).

The points are the Cartesian product of the given prestretches, pressures and
voltages.  Consecutive points reuse the neighbouring solution as the initial
guess (its r scaled to the new ring radius), so a sweep follows the branch it
is on (each point's `branch` says how its state was reached, see
`Equilibrium.branch`); a point with no stable equilibrium gets no frequencies
and an error message instead of aborting the sweep.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import DemembraneError, InputError, check_finite
from ..materials import Material, neo_hookean
from ..membrane import DEFAULT_ELEMENTS, DEFAULT_ORDER, Membrane, check_loads
from ..membrane.model import _check_prestretch
from .display import SummaryHTML
from .equilibrium import solve_equilibrium
from .modes import natural_modes


@dataclass(frozen=True)
class TuningPoint:
    prestretch: float
    pressure: float
    voltage: float
    omega: list | None
    stable: bool
    error: str | None = None
    flags: tuple = ()
    branch: str = ""  # `Equilibrium.branch` of the point's state ("" without one)

    def to_dict(self) -> dict:
        d = {
            "prestretch": self.prestretch,
            "pressure": self.pressure,
            "voltage": self.voltage,
            "omega": self.omega,
            "stable": self.stable,
            "flags": list(self.flags),
            "branch": self.branch,
        }
        if self.error:
            d["error"] = self.error
        return d


@dataclass(frozen=True, eq=False)
class Tuning(SummaryHTML):
    """Frequencies over a grid of (λ0, P, φ)."""

    points: list
    count: int
    stats: dict = field(default_factory=dict, repr=False)

    def _summary_fields(self) -> dict:
        ok = [p for p in self.points if p.omega is not None]
        return {
            "points": len(self.points),
            "with an equilibrium": len(ok),
            "omega1": [p.omega[0] for p in ok],
        }

    def grid(self):
        """(prestretches, pressures, voltages, ω array of shape (λ0, P, φ, count))."""
        lams = sorted({p.prestretch for p in self.points})
        Ps = sorted({p.pressure for p in self.points})
        phis = sorted({p.voltage for p in self.points})
        w = np.full((len(lams), len(Ps), len(phis), self.count), np.nan)
        for p in self.points:
            if p.omega is not None:
                w[lams.index(p.prestretch), Ps.index(p.pressure), phis.index(p.voltage)] = p.omega
        return np.array(lams), np.array(Ps), np.array(phis), w

    def to_xarray(self):
        import xarray as xr

        lams, Ps, phis, w = self.grid()
        return xr.Dataset(
            {
                "omega": (
                    ("prestretch", "pressure", "voltage", "mode"),
                    w,
                    {
                        "units": "sqrt(mu/rho)/A",
                        "note": "NaN where no stable equilibrium exists (beyond critical)",
                    },
                )
            },
            coords={
                "prestretch": lams,
                "pressure": ("pressure", Ps, {"units": "mu*H/A"}),
                "voltage": ("voltage", phis, {"units": "H*sqrt(mu/epsilon)"}),
                "mode": np.arange(1, self.count + 1),
            },
        )

    def plot(self, x="prestretch", ax=None):
        """ω1 against `x` ("prestretch" or "pressure"), one line per other value."""
        from ..plotting import plot_tuning

        return plot_tuning(self, x=x, ax=ax)


# grid points of one tuning: each is an equilibrium and an eigensolve (~5 ms at the
# default mesh), so 100 000 points are minutes; more is a mistake, not a study
MAX_POINTS = 100_000


def _values(name: str, values) -> list:
    """`values` as a list: a number is one value; anything else must be a sequence."""
    if isinstance(values, (int, float, np.integer, np.floating)) and not isinstance(values, bool):
        return [values]
    if isinstance(values, (str, bytes)) or not np.iterable(values):
        raise InputError(f"{name} must be a number or a sequence of numbers, got {values!r}")
    return list(values.ravel()) if isinstance(values, np.ndarray) else list(values)


def tune(
    prestretches,
    pressures,
    voltages,
    count: int = 1,
    *,
    material: Material | None = None,
    electrode_mass: float = 0.0,
    elements: int = DEFAULT_ELEMENTS,
    order: int = DEFAULT_ORDER,
    breakdown_field: float | None = None,
) -> Tuning:
    """Natural frequencies at every (λ0, P, φ) of the Cartesian product.

    Each point carries `Equilibrium.flags(breakdown_field)`: loss of tension, and a
    true field above `breakdown_field` (normalised, units √(μ/ε)) when given.
    """
    material = neo_hookean() if material is None else material
    if not (isinstance(count, (int, np.integer)) and not isinstance(count, bool) and count >= 1):
        raise InputError(f"count must be an integer ≥ 1, got {count!r}")
    # every value is checked before any work (as the CLI does): a bad value, or a bad
    # argument shared by the whole grid, is an InputError, not a failed point
    prestretches = [_check_prestretch(v) for v in _values("prestretches", prestretches)]
    pressures = [check_loads(v, 0.0)[0] for v in _values("pressures", pressures)]
    voltages = [check_loads(0.0, v)[1] for v in _values("voltages", voltages)]
    n_points = len(prestretches) * len(pressures) * len(voltages)
    if n_points > MAX_POINTS:
        raise InputError(
            f"the grid has {n_points} points (prestretches × pressures × voltages); "
            f"at most {MAX_POINTS} are allowed"
        )
    Membrane(1.0, material, electrode_mass, elements, order)  # material, mass and mesh
    if breakdown_field is not None:
        breakdown_field = check_finite("breakdown_field", breakdown_field)
        if not breakdown_field > 0.0:
            raise InputError(f"breakdown_field must be > 0, got {breakdown_field:g}")
    t0 = time.perf_counter()
    points = []
    for lam in prestretches:
        try:
            mem = Membrane(lam, material, electrode_mass, elements, order)
        except DemembraneError as exc:
            points += [
                TuningPoint(float(lam), float(P), float(f), None, False, str(exc))
                for P, f in itertools.product(pressures, voltages)
            ]
            continue
        if count >= mem.n_dof:  # the mesh, not the point: an input error for the whole grid
            raise InputError(
                f"count must be an integer from 1 to {mem.n_dof - 1} (the modes of this mesh), "
                f"got {count!r}"
            )
        guess = None
        for P, phi in itertools.product(pressures, voltages):
            try:
                eq = solve_equilibrium(mem, P, phi, initial=guess)
                md = natural_modes(eq, count)
                guess = eq.x
                points.append(
                    TuningPoint(
                        float(lam),
                        float(P),
                        float(phi),
                        md.omega.tolist(),
                        eq.stable,
                        flags=tuple(eq.flags(breakdown_field)),
                        branch=eq.branch,
                    )
                )
            except DemembraneError as exc:
                points.append(TuningPoint(float(lam), float(P), float(phi), None, False, str(exc)))
    return Tuning(points, count, {"elapsed_s": time.perf_counter() - t0, "points": len(points)})
