"""Equilibrium paths by pseudo-arclength continuation (paper §3, Fig. 4).

The path F(x; μ) = ∂Π/∂x = 0 is traced in one load parameter μ — the
pressure P or the voltage φ — through and past limit points, or under
volume control (the enclosed volume prescribed, P the Lagrange multiplier),
which is well posed through the pressure peak.  Every point carries the
loads, volume, apex height and stretch, the lowest natural frequencies
under pressure control, and whether it is stable (K positive definite).
Limit points (sign changes of dμ/ds) are refined with the minimally
augmented system of `solvers.fold`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InadmissibleStateError, InputError, NumericalError, check_finite
from ..membrane import Membrane, check_loads
from ..solvers import banded
from ..solvers.bordered import solve_bordered
from ..solvers.continuation import continue_path
from ..solvers.eigen import lowest_eigenpairs, signed_sqrt
from ..solvers.fold import refine_fold
from .display import SummaryHTML
from .equilibrium import build_equilibrium, solve_equilibrium

PARAMETERS = ("pressure", "voltage", "prestretch")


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
    """Points of an equilibrium path (arrays over the points)."""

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
    limit_points: list
    states: list = field(repr=False, default_factory=list)
    note: str = ""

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
            },
            coords={"point": np.arange(n), "mode": np.arange(1, self.omega.shape[1] + 1)},
        )
        ds.attrs.update(parameter=self.parameter, material=repr(self.membrane.material))
        return ds

    def plot(self, ax=None):
        """p–v curve with ω1 on a twin axis (paper Fig. 4)."""
        from ..plotting import plot_path

        return plot_path([self], ax=ax)


def _problem(m: Membrane, parameter: str, fixed: float):
    """(fun, resid, dfun) of F(x; μ) for the chosen parameter."""
    if parameter == "pressure":
        phi = fixed

        def fun(x, mu):
            return m.residual_and_tangent(x, mu, phi)

        def resid(x, mu):
            return m.residual(x, mu, phi)

        def dfun(x, mu):
            return m.dresidual_dpressure(x)

    elif parameter == "voltage":
        P = fixed

        def fun(x, mu):
            return m.residual_and_tangent(x, P, mu)

        def resid(x, mu):
            return m.residual(x, P, mu)

        def dfun(x, mu, h=1e-6):
            return (m.residual(x, P, mu + h) - m.residual(x, P, mu - h)) / (2 * h)

    elif parameter == "prestretch":
        P, phi = fixed

        def fun(x, mu):
            return m.with_prestretch(mu).residual_and_tangent(x, P, phi)

        def resid(x, mu):
            return m.with_prestretch(mu).residual(x, P, phi)

        def dfun(x, mu, h=1e-6):
            return (resid(x, mu + h) - resid(x, mu - h)) / (2 * h)

    else:
        raise InputError(f"parameter must be one of {', '.join(PARAMETERS)}, got {parameter!r}")
    return fun, resid, dfun


def _is_int(v) -> bool:
    return isinstance(v, (int, np.integer)) and not isinstance(v, (bool, np.bool_))


#: The most continuation steps one path may take (each costs a few ms; 1e5 is minutes).
MAX_STEPS = 100_000

#: A path stops when a Gauss point reaches this fraction of the material's limit (the Gent
#: lock, Arruda–Boyce locking): the load rises without bound towards it, so a path in P would
#: otherwise crawl on for ever at an apex stretch that no longer changes.
LIMIT_FRACTION = 0.99


def _check_path_inputs(m, count, ds=1.0, max_steps=1):
    if not isinstance(m, Membrane):
        raise InputError(f"membrane must be a demembrane.Membrane, got {m!r}")
    if not (_is_int(count) and 1 <= count < m.n_dof):
        raise InputError(f"count must be an integer from 1 to {m.n_dof - 1}, got {count!r}")
    ds = check_finite("ds (the arclength step)", ds)
    if not ds > 0:
        raise InputError(f"ds (the arclength step) must be a finite number > 0, got {ds!r}")
    if not (_is_int(max_steps) and 1 <= max_steps <= MAX_STEPS):
        raise InputError(f"max_steps must be an integer from 1 to {MAX_STEPS}, got {max_steps!r}")


def _positive(name: str, value, above: float = 0.0) -> float:
    v = check_finite(name, value)
    if not v > above:
        raise InputError(f"{name} must be a finite number > {above:g}, got {value!r}")
    return v


def _check_trace_inputs(parameter, fixed, start, stop, ds_max, apex_limit, stretch_limit):
    """Validate `trace_path`'s arguments (InputError naming the parameter)."""
    if parameter not in PARAMETERS:
        raise InputError(f"parameter must be one of {', '.join(PARAMETERS)}, got {parameter!r}")
    if parameter == "prestretch":
        if not (isinstance(fixed, (tuple, list)) and len(fixed) == 2):
            raise InputError(f"fixed must be the pair (pressure, voltage), got {fixed!r}")
        fixed = tuple(v + 0.0 for v in check_loads(*fixed))
        start = check_finite("start", start)
        if not start >= 1.0:
            raise InputError(f"start (the prestretch) must be ≥ 1, got {start:g}")
    else:
        other = "voltage" if parameter == "pressure" else "pressure"
        if isinstance(fixed, (tuple, list)):
            raise InputError(f"fixed must be the {other} (a number), got {fixed!r}")
        fixed = check_finite(f"fixed (the {other})", fixed)
        if fixed < 0:
            raise InputError(f"fixed (the {other}) must be ≥ 0, got {fixed:g}")
        start = check_finite("start", start)
        if start < 0:
            raise InputError(f"start (the {parameter}) must be ≥ 0, got {start:g}")
    if stop is not None:
        stop = check_finite("stop", stop)
        if not stop > start:
            raise InputError(f"stop must be greater than start = {start:g}, got {stop:g}")
    if ds_max is not None:
        ds_max = _positive("ds_max", ds_max)
    if not isinstance(fixed, tuple):
        fixed = fixed + 0.0  # a given −0.0 is 0.0 (no "-0" in outputs)
    return (
        fixed,
        start + 0.0,
        stop,
        ds_max,
        _positive("apex_limit", apex_limit),
        None if stretch_limit is None else _positive("stretch_limit", stretch_limit, 1.0),
    )


def _point_data(m, x, P, phi, count):
    _, K = m.residual_and_tangent(x, P, phi)
    w2, _ = lowest_eigenpairs(K, m.mass(), m.bandwidth, count)
    l1, l2 = m.nodal_stretches(x)
    stable = banded.is_positive_definite(K, m.bandwidth)
    # + 0.0: no negative zero (the flat state's volume is −0.0)
    return (m.volume(x) + 0.0, m.apex_height(x) + 0.0, float(l2[0]), signed_sqrt(w2), stable)


def trace_path(
    membrane: Membrane,
    parameter: str = "pressure",
    *,
    fixed: float | tuple = 0.0,
    start: float = 0.0,
    stop: float | None = None,
    max_steps: int = 200,
    ds: float = 0.02,
    ds_max: float | None = None,
    count: int = 1,
    apex_limit: float = 3.0,
    stretch_limit: float | None = None,
    initial=None,
    rise_past_max: bool = False,
) -> Path:
    """Trace the equilibrium path in `parameter` with the other load `fixed`.

    Parameters
    ----------
    parameter : "pressure", "voltage" or "prestretch".
    fixed : the other load (normalised); for "prestretch", the pair (P, φ).
    start : the parameter value of the first point (solved by `solve_equilibrium`).
    stop : end the path when the parameter falls back below `start` after a
        maximum, passes `stop`, or the apex height exceeds `apex_limit`.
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
    """
    m = membrane
    _check_path_inputs(m, count, ds, max_steps)
    fixed, start, stop, ds_max, apex_limit, stretch_limit = _check_trace_inputs(
        parameter, fixed, start, stop, ds_max, apex_limit, stretch_limit
    )
    fun, resid, dfun = _problem(m, parameter, fixed)
    if initial is None:
        m0, P0, phi0 = _setting(m, parameter, start, fixed)
        initial = solve_equilibrium(m0, P0, phi0).x
    u = m.bandwidth

    seen = {"max": None, "min": False, "dir": 1.0, "why": ""}

    def stop_rule(step):
        seen["why"] = _stop_reason(step)
        return bool(seen["why"])

    def _stop_reason(step):
        h = abs(m.apex_height(step.x))
        if h > apex_limit:
            return f"stopped at the apex height limit: {h:.4g} > apex_limit = {apex_limit:g} (A)"
        lam = _apex_stretch(m, step.x)
        limit = stretch_limit
        if limit is None:
            lam0 = step.mu if parameter == "prestretch" else m.prestretch
            limit = max(10.0, 3.0 * lam0)
        if lam > limit:
            return (
                f"stopped at the stretch limit: apex stretch {lam:.4g} > stretch_limit = "
                f"{limit:g}"
                + (" (the default, max(10, 3·prestretch))" if stretch_limit is None else "")
                + "; pass a larger stretch_limit to go further"
            )
        if m.material.limit is not None:
            g = _setting(m, parameter, step.mu, fixed)[0].gauss_state(step.x, 0.0)
            ratio = m.material.limit_ratio(g.l1, g.l2)
            if ratio >= LIMIT_FRACTION:
                lim = m.material.limit
                return (
                    f"stopped at {100 * ratio:.1f}% of the material's limit "
                    f"({lim.quantity} < {lim.parameter} = {lim.bound:g}): the load rises "
                    "without bound towards it"
                )
        if stop is not None and step.mu >= stop:
            return f"reached stop = {stop:g}"
        d = np.sign(step.tangent[-1])
        if d < 0 < seen["dir"] and seen["max"] is None:
            seen["max"] = step.mu
        if d > 0 > seen["dir"] and seen["max"] is not None:
            seen["min"] = True
        seen["dir"] = d if d != 0 else seen["dir"]
        if rise_past_max and seen["min"] and step.mu > seen["max"]:
            return f"the {parameter} rose past its maximum again (the snap-through is complete)"
        if step.mu < start - 1e-12:
            return f"the {parameter} fell back below start = {start:g}"
        return ""

    steps = list(
        continue_path(
            fun,
            dfun,
            u,
            np.asarray(initial, float),
            start,
            ds,
            ds_max=ds_max or 4 * ds,
            max_steps=max_steps,
            stop=stop_rule,
        )
    )
    if len(steps) < 2:
        raise NumericalError(f"continuation in {parameter} made no progress from {start:g}")
    note = seen["why"]
    if not note:
        note = (
            f"stopped after max_steps = {max_steps} steps"
            if len(steps) > max_steps
            else f"the continuation could not step further at {parameter} = {steps[-1].mu:.6g}"
        )
    steps, note = _admissible_steps(m, parameter, fixed, steps, note)
    limits = []
    for i in range(1, len(steps)):
        a, b = steps[i - 1].tangent[-1], steps[i].tangent[-1]
        if a * b < 0:
            j = i if abs(b) < abs(a) else i - 1
            res = refine_fold(fun, resid, dfun, u, steps[j].x, steps[j].mu, steps[j].tangent[:-1])
            if res.converged:
                mm, P, phi = _setting(m, parameter, res.mu, fixed)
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
    rows = []
    for s in steps:
        mm, P, phi = _setting(m, parameter, s.mu, fixed)
        rows.append((mm.prestretch, P, phi) + _point_data(mm, s.x, P, phi, count))
    return _make_path(m, parameter, rows, limits, [s.x for s in steps], note)


def _admissible_steps(m, parameter, fixed, steps, note):
    """The leading steps inside the material's domain, and the note (`check_admissible`)."""
    for i, s in enumerate(steps):
        mm, P, phi = _setting(m, parameter, s.mu, fixed)
        try:
            mm.check_admissible(s.x, phi, where=f"the path point at {parameter} = {s.mu:.6g}")
        except InadmissibleStateError as exc:
            if i < 2:
                raise
            return steps[:i], f"stopped at the material's limit: {exc}"
    return steps, note


def _apex_stretch(m, x):
    """λ1 = λ2 at the apex, r'(0), from the first element."""
    return float(m.mesh.dN_nodes[0, 0] @ m.fields(x)[0][: m.order + 1])


def _setting(m, parameter, mu, fixed):
    """(membrane, P, φ) at parameter value μ."""
    if parameter == "pressure":
        return m, mu, fixed
    if parameter == "voltage":
        return m, fixed, mu
    return m.with_prestretch(mu), fixed[0], fixed[1]


def _make_path(m, parameter, rows, limits, states, note=""):
    """A Path from rows (λ0, P, φ, volume, apex height, apex stretch, ω, stable)."""
    cols = [np.array(c) for c in zip(*rows)]
    return Path(m, parameter, *cols, limits, states, note)


def solve_at_volume(membrane: Membrane, volume: float, voltage: float, guess, pressure_guess):
    """Equilibrium with prescribed enclosed volume v (eq 3); P is the multiplier.

    Newton on [∂Π/∂x = 0, v(x) = v*] with the bordered Jacobian
    [[K, F_P], [∇vᵀ, 0]], where F_P = ∂F/∂P = −∇v/(2π) (the load is −pv).
    Returns (x, P).
    """
    m = membrane
    x = np.array(guess, float)
    P = float(pressure_guess)
    for _ in range(30):
        F, K = m.residual_and_tangent(x, P, voltage)
        FP = m.dresidual_dpressure(x)
        gv = -2 * np.pi * FP  # ∇v
        c = m.volume(x) - volume
        if np.linalg.norm(F, np.inf) < 1e-11 and abs(c) < 1e-12 * max(1.0, volume):
            return x, P
        try:
            dx, dP = solve_bordered(K, m.bandwidth, FP, gv, 0.0, -F, -c)
        except np.linalg.LinAlgError:
            break
        x = x + dx
        P = P + float(dP)
    raise NumericalError(
        f"volume control did not converge at volume={volume:g}, "
        f"voltage={voltage:g}; use smaller volume steps"
    )


def states_at_volumes(
    membrane: Membrane, volumes, voltage: float = 0.0, stop_on_failure: bool = False
):
    """(x, P) at each of the increasing `volumes` by volume control, with sub-steps.

    Returns (states, pressures, note); with `stop_on_failure` a volume that
    cannot be reached ends the lists early, with the reason in `note`.
    """
    m = membrane
    vols = np.asarray(volumes, float)
    if np.any(vols <= 0) or np.any(np.diff(vols) <= 0):
        raise InputError("volumes must be positive and increasing")
    x = m.cap_state(vols[0] * 2 / (np.pi * m.prestretch**2))
    P = 0.0
    v_done = None
    states, pressures = [], []
    for v in vols:
        # sub-step from the last solved volume when a full step does not converge
        target, lo = v, v_done
        for _ in range(12):
            try:
                x_new, P_new = solve_at_volume(m, target, voltage, x, P)
            except NumericalError:
                if lo is None:
                    raise
                target = 0.5 * (lo + target)
                continue
            x, P, lo = x_new, P_new, target
            if target == v:
                break
            target = v
        else:
            msg = (
                f"volume control failed at volume={v:g}, voltage={voltage:g} even with "
                "sub-steps; the apex may have localised (electromechanical thinning)"
            )
            if stop_on_failure and len(states) >= 2:
                return states, pressures, msg
            raise NumericalError(msg)
        v_done = v
        states.append(x)
        pressures.append(P)
    return states, pressures, ""


def volume_path(
    membrane: Membrane, volumes, voltage: float = 0.0, count: int = 1, stop_on_failure: bool = False
) -> Path:
    """Equilibria at the given enclosed volumes (increasing), fixed voltage.

    With `stop_on_failure`, a volume that cannot be reached (past the peak under
    voltage the apex can thin without bound: electromechanical localisation)
    ends the path there, with the reason in `Path.note`, instead of raising.
    """
    _check_path_inputs(membrane, count)
    m = membrane
    states, pressures, note = states_at_volumes(m, volumes, voltage, stop_on_failure)
    for i, x in enumerate(states):
        try:
            m.check_admissible(x, voltage, where=f"the path point at volume {volumes[i]:.6g}")
        except InadmissibleStateError as exc:
            if i < 2:
                raise
            states, pressures, note = (
                states[:i],
                pressures[:i],
                f"stopped at the material's limit: {exc}",
            )
            break
    data = [
        (m.prestretch, P, voltage) + _point_data(m, x, P, voltage, count)
        for x, P in zip(states, pressures)
    ]
    return _make_path(m, "volume", data, [], states, note)


__all__ = [
    "LimitPoint",
    "Path",
    "build_equilibrium",
    "solve_at_volume",
    "states_at_volumes",
    "trace_path",
    "volume_path",
]
