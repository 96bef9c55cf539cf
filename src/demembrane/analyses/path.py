"""Equilibrium paths by pseudo-arclength continuation (paper §3, Fig. 4).

The path F(x; μ) = ∂Π/∂x = 0 is traced in one load parameter μ — the pressure P, the
voltage φ or the prestretch λ0 (`problem.load_problem`) — through and past limit points.
Every point carries the loads, volume, apex height and stretch, the lowest natural
frequencies under pressure control, and whether it is stable: K_n positive definite for
every harmonic n checked (`harmonic_stability`, n = 0 … 8 by default), with the harmonics
that are not.
Limit points (sign changes of dμ/ds) are refined with the minimally augmented system of
`solvers.fold` (docs/numerics.md, Continuation).  Paths under volume control are in
`volume`.  All values are normalised (docs/model.md, Normalisation).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InadmissibleStateError, InputError, NumericalError
from ..membrane import Membrane, MembraneSpec, as_membrane
from ..solvers.continuation import continue_path
from ..solvers.eigen import lowest_eigenpairs, signed_sqrt
from ..solvers.fold import refine_fold
from .checks import above, finite, integer_in, loads
from .display import SummaryHTML
from .equilibrium import span
from .harmonic_stability import DEFAULT_HARMONICS, harmonic_numbers, harmonic_stability
from .path_stop import LIMIT_FRACTION, PathEnd, PathStop
from .problem import PARAMETERS, load_problem, setting
from .solve import solve_equilibrium

#: The most continuation steps one path may take (each costs a few ms; 1e5 is minutes).
MAX_STEPS = 100_000

__all__ = ["LIMIT_FRACTION", "MAX_STEPS", "LimitPoint", "Path", "PathEnd", "trace_path"]


@dataclass(frozen=True)
class LimitPoint:
    """A refined limit point (fold) of a path."""

    parameter: str
    value: float
    pressure: float
    voltage: float
    volume: float
    apex_height: float
    apex_stretch: float
    kind: str  # "maximum" or "minimum" of the parameter along the path
    x: np.ndarray = field(repr=False, default=None)


@dataclass(frozen=True, eq=False)
class Path(SummaryHTML):
    """Points of an equilibrium path (arrays over the points).

    `stable` is stability against every harmonic of `harmonics` under pressure control;
    `unstable_harmonics` holds, per point, the tuple of those that are not.  `end` says
    why the path ends (`PathEnd`), `note` says it in words.
    """

    membrane: Membrane
    parameter: str
    prestretch: np.ndarray
    pressure: np.ndarray
    voltage: np.ndarray
    volume: np.ndarray
    apex_height: np.ndarray
    apex_stretch: np.ndarray
    omega: np.ndarray  # (points, count); negative = −√|ω²| (unstable)
    stable: np.ndarray
    unstable_harmonics: list
    limit_points: list
    states: list = field(repr=False, default_factory=list)
    note: str = ""
    end: PathEnd | None = None
    harmonics: tuple = tuple(range(DEFAULT_HARMONICS + 1))

    @staticmethod
    def from_rows(m, parameter, rows, limits, states, note="", end=None, harmonics=None) -> Path:
        """A Path from rows (λ0, P, φ, volume, apex height, apex stretch, ω, stable,
        unstable harmonics)."""
        cols = list(zip(*rows))
        cols = [np.array(c) for c in cols[:-1]] + [list(cols[-1])]
        ns = harmonic_numbers(range(DEFAULT_HARMONICS + 1) if harmonics is None else harmonics)
        return Path(m, parameter, *cols, limits, states, note, end, ns)

    def _summary_fields(self) -> dict:
        return {
            "parameter": self.parameter,
            "points": len(self.pressure),
            "pressure": self.pressure,
            "volume": self.volume,
            "limit points": [
                f"{lp.kind} {lp.parameter} = {lp.value:.8g}" for lp in self.limit_points
            ],
            "note": self.note,
        }

    def to_xarray(self):
        import xarray as xr

        n = len(self.pressure)
        ds = xr.Dataset(
            {
                "prestretch": ("point", self.prestretch, {"units": "1"}),
                "pressure": ("point", self.pressure, {"units": "mu*H/A"}),
                "voltage": ("point", self.voltage, {"units": "H*sqrt(mu/epsilon)"}),
                "volume": ("point", self.volume, {"units": "A^3"}),
                "apex_height": ("point", self.apex_height, {"units": "A"}),
                "apex_stretch": ("point", self.apex_stretch, {"units": "1"}),
                "omega": (("point", "mode"), self.omega, {"units": "sqrt(mu/rho)/A"}),
                "stable": ("point", self.stable),
                "unstable_harmonics": (
                    "point",
                    np.array([",".join(map(str, u)) for u in self.unstable_harmonics], str),
                ),
            },
            coords={"point": np.arange(n), "mode": np.arange(1, self.omega.shape[1] + 1)},
        )
        ds.attrs.update(
            parameter=self.parameter,
            material=repr(self.membrane.material),
            harmonics=span(self.harmonics),
        )
        return ds

    def plot(self, ax=None):
        """p–v curve with ω1 on a twin axis (paper Fig. 4)."""
        from ..plotting import plot_path

        return plot_path([self], ax=ax)


def path_point(m: Membrane, x, P: float, phi: float, count: int, harmonics=None) -> tuple:
    """(volume, apex height, apex stretch, ω of the `count` lowest modes, stable, unstable
    harmonics) at x; stable against every harmonic of `harmonics` (default 0 … 8)."""
    _, K = m.residual_and_tangent(x, P, phi)
    w2, _ = lowest_eigenpairs(K, m.mass(), m.bandwidth, count)
    l1, l2 = m.nodal_stretches(x)
    hs = harmonic_stability(m, x, P, phi, harmonics)
    # + 0.0: no negative zero (the flat state's volume is −0.0)
    return (
        m.volume(x) + 0.0,
        m.apex_height(x) + 0.0,
        float(l2[0]),
        signed_sqrt(w2),
        hs.stable,
        hs.unstable,
    )


def trace_path(
    membrane: Membrane | MembraneSpec,
    pressure: float = 0.0,
    voltage: float = 0.0,
    *,
    parameter: str = "pressure",
    stop: float | None = None,
    max_steps: int = 200,
    ds: float = 0.02,
    ds_max: float | None = None,
    count: int = 1,
    apex_limit: float = 3.0,
    stretch_limit: float | None = None,
    initial=None,
    rise_past_max: bool = False,
    harmonics=None,
    progress=None,
) -> Path:
    """Trace the equilibrium path in `parameter` from (λ0, P, φ), the other loads fixed.

    Parameters
    ----------
    membrane : Membrane or MembraneSpec; its prestretch λ0 starts a prestretch path.
    pressure, voltage : the loads P, φ at the first point (normalised); the one that is
        not `parameter` stays fixed.  The first point is solved by `solve_equilibrium`
        (or from `initial`, a state vector there).
    parameter : "pressure", "voltage" or "prestretch".
    stop : end the path when the parameter passes `stop`.  It also ends when the
        parameter falls back below its start after a maximum, or the apex height
        exceeds `apex_limit`.
    ds : initial arclength step (metric: RMS change of x and change of μ);
        steps grow to at most `ds_max` (default 4·ds), small enough not to
        step over a pair of limit points.
    count : number of natural frequencies per point.
    apex_limit, stretch_limit : stop when the apex height (units A) or the
        apex stretch exceeds these.  The default stretch limit is relative to
        the prestretch, max(10, 3λ0) (λ0 at each point of a prestretch path),
        as `solve_equilibrium` uses: the neo-Hookean pressure peak lies at an
        apex stretch of about 2λ0.  Past the peak under voltage the apex of a
        neo-Hookean membrane thins without bound (electromechanical
        localisation); the path is meaningless there, and resolving it would
        need a mesh graded to the apex.
    rise_past_max : also stop once the parameter, after a maximum and a
        minimum, rises above that maximum again (a complete snap-through).
    harmonics : the harmonic numbers n each point's stability is checked against
        (`harmonic_stability.harmonic_numbers`; default 0 … 8).
    progress : None, or called as ``progress(stage, done, total)`` as the work goes:
        stage "continuation" after each step (total `max_steps`, an upper bound), then
        "points" after each point's frequencies and stability (total: the points).
    """
    m = as_membrane(membrane)
    ns = harmonic_numbers(range(DEFAULT_HARMONICS + 1) if harmonics is None else harmonics)
    check_path_options(m, count, ds, max_steps)
    rule = _stop_rule(
        m, pressure, voltage, parameter, stop, apex_limit, stretch_limit, rise_past_max
    )
    ds_max = None if ds_max is None else above("ds_max", ds_max)
    problem = load_problem(m, parameter, rule.fixed)
    if initial is None:
        m0, P0, phi0 = setting(m, parameter, rule.start, rule.fixed)
        initial = solve_equilibrium(m0, P0, phi0).x
    steps = _continued(problem, m, initial, rule, (ds, ds_max or 4 * ds, max_steps), progress)
    if len(steps) < 2:
        raise NumericalError(f"continuation in {parameter} made no progress from {rule.start:g}")
    end, note = _end(rule, steps, max_steps)
    steps, end, note = _admissible_steps(m, parameter, rule.fixed, steps, end, note)
    limits = _limit_points(m, parameter, rule.fixed, problem, steps)
    rows = []
    for s in steps:
        mm, P, phi = setting(m, parameter, s.mu, rule.fixed)
        rows.append((mm.prestretch, P, phi) + path_point(mm, s.x, P, phi, count, ns))
        if progress is not None:
            progress("points", len(rows), len(steps))
    return Path.from_rows(m, parameter, rows, limits, [s.x for s in steps], note, end, ns)


def _continued(problem, m, initial, rule, sizes, progress) -> list:
    """The steps of `continue_path` from `initial` at `rule.start`, `sizes` = (ds, ds_max,
    max_steps); each step reported as ``progress("continuation", done, max_steps)``."""
    ds, ds_max, max_steps = sizes
    steps = []
    for s in continue_path(
        problem.fun,
        problem.dfun,
        m.bandwidth,
        np.asarray(initial, float),
        rule.start,
        ds,
        ds_max=ds_max,
        max_steps=max_steps,
        stop=rule,
    ):
        steps.append(s)
        if progress is not None:
            progress("continuation", len(steps), max_steps)
    return steps


def _end(rule: PathStop, steps, max_steps: int) -> tuple[PathEnd, str]:
    """(end, note) of a path: its stop rule's reason, else the step budget or a stall."""
    if rule.why:
        return rule.end, rule.why
    if len(steps) > max_steps:
        return PathEnd.MAX_STEPS, f"stopped after max_steps = {max_steps} steps"
    return (
        PathEnd.STALLED,
        f"the continuation could not step further at {rule.parameter} = {steps[-1].mu:.6g}",
    )


def check_path_options(m: Membrane, count, ds=1.0, max_steps=1) -> None:
    """Refuse a `count`, `ds` or `max_steps` out of range (InputError naming it)."""
    integer_in("count", count, 1, m.n_dof - 1)
    ds = finite("ds (the arclength step)", ds, "ds")
    if not ds > 0:
        raise InputError(
            f"ds (the arclength step) must be a finite number > 0, got {ds!r}", parameter="ds"
        )
    integer_in("max_steps", max_steps, 1, MAX_STEPS)


def _stop_rule(m, pressure, voltage, parameter, stop, apex_limit, stretch_limit, rise) -> PathStop:
    """The checked arguments of `trace_path` as its `PathStop` (InputError naming one)."""
    if parameter not in PARAMETERS:
        raise InputError(
            f"parameter must be one of {', '.join(PARAMETERS)}, got {parameter!r}",
            parameter="parameter",
        )
    P, phi = loads(pressure, voltage)
    P, phi = P + 0.0, phi + 0.0  # a given −0.0 is 0.0 (no "-0" in outputs)
    fixed = {"pressure": phi, "voltage": P, "prestretch": (P, phi)}[parameter]
    start = {"pressure": P, "voltage": phi, "prestretch": m.prestretch + 0.0}[parameter]
    if stop is not None:
        stop = finite("stop", stop)
        if not stop > start:
            raise InputError(
                f"stop must be greater than the {parameter} at the start, {start:g}, got {stop:g}",
                parameter="stop",
            )
    return PathStop(
        m,
        parameter,
        fixed,
        start,
        stop,
        above("apex_limit", apex_limit),
        None if stretch_limit is None else above("stretch_limit", stretch_limit, 1.0),
        rise,
    )


def _admissible_steps(m, parameter, fixed, steps, end, note):
    """The leading steps inside the material's domain, and (end, note) (`check_admissible`)."""
    for i, s in enumerate(steps):
        mm, P, phi = setting(m, parameter, s.mu, fixed)
        try:
            mm.check_admissible(s.x, phi, where=f"the path point at {parameter} = {s.mu:.6g}")
        except InadmissibleStateError as exc:
            if i < 2:
                raise
            return steps[:i], PathEnd.MATERIAL_LIMIT, f"stopped at the material's limit: {exc}"
    return steps, end, note


def _limit_points(m, parameter, fixed, problem, steps) -> list[LimitPoint]:
    """The refined limit points between steps where dμ/ds changes sign."""
    limits = []
    for i in range(1, len(steps)):
        a, b = steps[i - 1].tangent[-1], steps[i].tangent[-1]
        if a * b < 0:
            j = i if abs(b) < abs(a) else i - 1
            s = steps[j]
            res = refine_fold(*problem, m.bandwidth, s.x, s.mu, s.tangent[:-1])
            if res.converged:
                mm, P, phi = setting(m, parameter, res.mu, fixed)
                l1, l2 = mm.nodal_stretches(res.x)
                kind = "maximum" if a > 0 else "minimum"
                limits.append(
                    LimitPoint(
                        parameter,
                        res.mu,
                        P,
                        phi,
                        mm.volume(res.x),
                        mm.apex_height(res.x),
                        float(l2[0]),
                        kind,
                        res.x,
                    )
                )
    return limits
