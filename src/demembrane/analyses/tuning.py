"""Tuning of the natural frequencies by prestretch, pressure and voltage (paper §5, Figs 8–9).

The frequencies are those of one harmonic n (default 0: the paper's axisymmetric r–z
modes; n ≥ 1: the modes with n nodal diameters, `membrane.harmonics`), and each point's
`stable` is stability against every harmonic checked (`Equilibrium.stable`).

The points are the Cartesian product of the given prestretches, pressures and
voltages.  Consecutive points reuse the neighbouring solution as the initial
guess (its r scaled to the new ring radius), so a sweep follows the branch it
is on (each point's `branch` says how its state was reached, see
`Equilibrium.branch`); a point with no stable equilibrium gets no frequencies
and an error message instead of aborting the sweep.  Once a load of one voltage is
refused, the pressure path at that voltage, followed once, refuses the later loads of
that column above it (`pressure_ceiling`, where the proof is) instead of each
following its own loading ray.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import DemembraneError, InadmissibleStateError, InputError, NoEquilibriumError
from ..membrane import Membrane, MembraneSpec, as_spec
from ..membrane.harmonics import FULL, MAX_HARMONIC, harmonic_system, layout
from ..solvers.eigen import lowest_eigenpairs_compiled, signed_sqrt
from .checks import above, integer_in, loads
from .critical import checked_harmonics
from .display import SummaryHTML
from .equilibrium import span
from .harmonic_stability import DEFAULT_HARMONICS
from .modes import natural_modes
from .pressure_ceiling import pressure_ceiling
from .solve import solve_equilibrium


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
    unstable_harmonics: tuple = ()  # `Equilibrium.unstable_harmonics`

    def to_dict(self) -> dict:
        d = {
            "prestretch": self.prestretch,
            "pressure": self.pressure,
            "voltage": self.voltage,
            "omega": self.omega,
            "stable": self.stable,
            "unstable_harmonics": list(self.unstable_harmonics),
            "flags": list(self.flags),
            "branch": self.branch,
        }
        if self.error:
            d["error"] = self.error
        return d


@dataclass(frozen=True, eq=False)
class Tuning(SummaryHTML):
    """Frequencies of harmonic `harmonic` over a grid of (λ0, P, φ); each point's
    stability is checked against `harmonics`."""

    points: list
    count: int
    stats: dict = field(default_factory=dict, repr=False)
    harmonic: int = 0
    harmonics: tuple = tuple(range(DEFAULT_HARMONICS + 1))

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
            attrs={"harmonic": self.harmonic, "harmonics": span(self.harmonics)},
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
        raise InputError(
            f"{name} must be a number or a sequence of numbers, got {values!r}", parameter=name
        )
    return list(values.ravel()) if isinstance(values, np.ndarray) else list(values)


def tune(
    membrane: Membrane | MembraneSpec,
    pressures,
    voltages,
    *,
    prestretches=None,
    count: int = 1,
    breakdown_field: float | None = None,
    harmonic: int = 0,
    harmonics=None,
    progress=None,
) -> Tuning:
    """Natural frequencies at every (λ0, P, φ) of the Cartesian product (Figs 8–9).

    Parameters
    ----------
    membrane : Membrane or MembraneSpec
        The membrane (material, electrode mass, mesh) at every point; its prestretch λ0
        is the one prestretch unless `prestretches` are given.
    pressures, voltages : number or sequence
        P = pA/(μH) ≥ 0 and φ = Φ/(H√(μ/ε)) ≥ 0 (normalised).
    prestretches : number or sequence, optional
        λ0 values to vary the membrane's prestretch over.
    count : int
        Frequencies per point (1 to the number of unknowns − 1).
    breakdown_field : float, optional
        Each point carries `Equilibrium.flags(breakdown_field)`: loss of tension, and a
        true field above `breakdown_field` (normalised, units √(μ/ε)) when given.
    harmonic : int
        The harmonic n (0 … 200) whose frequencies are tuned: 0, the paper's r–z modes
        (`natural_modes`); n ≥ 1, the modes with n nodal diameters (each one of a pair).
    harmonics : optional
        What each point's `stable` is checked against (default 0 … 8).
    progress : callable, optional
        Called as ``progress("points", done, total)`` after each prestretch's points.

    Every value is checked before any work (an `InputError` naming the parameter); a
    prestretch outside the material's domain, or a load with no stable equilibrium,
    is a point with an error and no frequencies.
    """
    spec = as_spec(membrane)
    # every value is checked before any work (as the CLI does): a bad value, or a bad
    # argument shared by the whole grid, is an InputError, not a failed point
    base = spec.with_prestretch(1.0).build()  # material, mass and mesh
    harmonic = int(integer_in("harmonic", harmonic, 0, MAX_HARMONIC))
    ns = checked_harmonics(harmonics)
    n_modes = base.n_dof if harmonic == 0 else layout(base, harmonic, FULL).n_dof
    integer_in("count", count, 1, n_modes - 1)  # the modes of this mesh
    lams = [spec.prestretch] if prestretches is None else _values("prestretches", prestretches)
    lams = [_prestretch(base, v) for v in lams]
    pressures = [loads(v, 0.0)[0] for v in _values("pressures", pressures)]
    voltages = [loads(0.0, v)[1] for v in _values("voltages", voltages)]
    n_points = len(lams) * len(pressures) * len(voltages)
    if n_points > MAX_POINTS:
        raise InputError(
            f"the grid has {n_points} points (prestretches × pressures × voltages); "
            f"at most {MAX_POINTS} are allowed"
        )
    if breakdown_field is not None:
        breakdown_field = above("breakdown_field", breakdown_field)
    t0 = time.perf_counter()
    points = []
    for lam in lams:
        points += _tune_at(
            spec.with_prestretch(lam), pressures, voltages, (count, breakdown_field, harmonic, ns)
        )
        if progress is not None:
            progress("points", len(points), n_points)
    stats = {"elapsed_s": time.perf_counter() - t0, "points": len(points)}
    return Tuning(points, count, stats, harmonic, ns)


def _prestretch(base: Membrane, value) -> float:
    """λ0 checked against the accepted range (InputError); one outside the material's
    domain is kept (its points fail, with the reason)."""
    try:
        return base.with_prestretch(value).prestretch
    except InadmissibleStateError:
        return float(value)


def harmonic_omega(eq, n: int, count: int) -> np.ndarray:
    """The `count` lowest ω of harmonic n about `eq` (n = 0: the r–z modes), signed
    (−√|ω²| where ω² < 0)."""
    if n == 0:
        return natural_modes(eq, count=count).omega
    m = eq.membrane
    lay = layout(m, n, FULL)
    K, M = harmonic_system(m, m.gauss_state(eq.x, eq.voltage), eq.pressure, lay)
    return signed_sqrt(lowest_eigenpairs_compiled(K, M, lay.bandwidth, count)[0])


def _tune_at(spec: MembraneSpec, pressures, voltages, options, columns: bool = True) -> list:
    """The points at one prestretch, each from the last point's state; `options` are
    (count, breakdown field, harmonic tuned, harmonics checked).

    Once a point of a voltage's column has no equilibrium (refused by its own loading
    ray), the pressure path at that voltage is followed once (`pressure_ceiling`), and
    every later point of the column above its highest pressure is refused from it
    without a ray of its own (the proof is in `pressure_ceiling`); `columns=False`
    solves every point on its own (the reference the tests compare with).
    """
    lam = spec.prestretch
    try:
        mem = spec.build()
    except DemembraneError as exc:
        return [
            TuningPoint(float(lam), float(P), float(f), None, False, str(exc))
            for P, f in itertools.product(pressures, voltages)
        ]
    points = []
    guess = None
    ceilings = {}  # voltage -> its column's Ceiling (or None), once a point there failed
    for i, P in enumerate(pressures):
        for phi in voltages:  # the order of itertools.product(pressures, voltages)
            ceiling = ceilings.get(phi)
            if ceiling is not None and ceiling.refuses(P):
                error = ceiling.refusal(mem, P)
                points.append(TuningPoint(float(lam), float(P), float(phi), None, False, error))
                continue
            point, x, error = tune_point(mem, P, phi, guess, options)
            points.append(point)
            guess = guess if x is None else x
            if columns and isinstance(error, NoEquilibriumError) and phi not in ceilings:
                pc = error.critical_pressure
                # the column's path costs about one refusal: followed only where a later
                # pressure of the column lies beyond the critical pressure just named
                if pc is not None and any(p > pc for p in pressures[i + 1 :]):
                    ceilings[phi] = pressure_ceiling(mem, phi)
    return points


def tune_point(mem: Membrane, P: float, phi: float, guess, options) -> tuple:
    """(TuningPoint, its state or None, the error or None) at (P, φ), solved from `guess`
    (`solve_equilibrium`); `options` as in `_tune_at`."""
    count, breakdown_field, harmonic, ns = options
    lam = mem.prestretch
    try:
        eq = solve_equilibrium(mem, P, phi, initial=guess, harmonics=ns)
        omega = harmonic_omega(eq, harmonic, count)
        point = TuningPoint(
            float(lam),
            float(P),
            float(phi),
            omega.tolist(),
            eq.stable,
            flags=tuple(eq.flags(breakdown_field)),
            branch=eq.branch,
            unstable_harmonics=eq.unstable_harmonics,
        )
        return point, eq.x, None
    except DemembraneError as exc:
        return TuningPoint(float(lam), float(P), float(phi), None, False, str(exc)), None, exc
