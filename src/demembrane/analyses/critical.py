"""Critical states: where the membrane loses stability (paper §3, Figs 4–5).

* `critical_pressure` — the pressure peak of the p–v curve at fixed voltage,
  where ω1 → 0 (Fig. 4): continuation in P to the first limit point, refined
  by the minimally augmented system to ~1e-10 in P.
* `critical_voltage` — the voltage peak at fixed pressure; at P = 0 the
  membrane stays flat and the critical voltage is where it loses tension,
  1 − λ0⁻⁶ − φ²λ0² = 0 for the neo-Hookean model (found numerically, for
  any material, as the zero of ω1² of the flat state).
* `critical_curve` — the fold traced in the (P, φ) plane by two-parameter
  (fold) continuation: φ is stepped and the fold system solved for (x, P)
  from a secant predictor (Fig. 5).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, NumericalError
from ..membrane import Membrane, check_loads
from ..solvers.continuation import continue_path
from ..solvers.eigen import lowest_eigenpairs
from ..solvers.fold import refine_fold
from .display import SummaryHTML
from .path import _problem


@dataclass(frozen=True, eq=False)
class CriticalState(SummaryHTML):
    """A critical state (limit point) of the membrane, normalised units.

    Attributes
    ----------
    control : "pressure" (critical pressure at fixed voltage) or "voltage"
        (critical voltage at fixed pressure).
    pressure, voltage : the loads at the critical state.
    volume, apex_height, apex_stretch : the state there (units A³, A, 1).
    stretch1, stretch2 : λ1 and λ2 at the apex (equal by symmetry).
    """

    membrane: Membrane
    control: str
    pressure: float
    voltage: float
    volume: float
    apex_height: float
    stretch1: float
    stretch2: float
    x: np.ndarray = field(repr=False)
    stats: dict = field(default_factory=dict, repr=False)

    @property
    def value(self) -> float:
        """The critical value of the controlled load."""
        return self.pressure if self.control == "pressure" else self.voltage

    def _summary_fields(self) -> dict:
        return self.to_dict()

    def to_xarray(self):
        """The critical state's numbers and its shape r(R), z(R) as a Dataset."""
        import xarray as xr

        r, z = self.membrane.fields(self.x)
        ds = xr.Dataset(
            {"r": ("R", r, {"units": "A"}), "z": ("R", z, {"units": "A"})},
            coords={"R": ("R", self.membrane.mesh.nodes, {"units": "A"})},
        )
        ds.attrs.update({k: v for k, v in self.to_dict().items()})
        return ds

    def to_dict(self) -> dict:
        return {
            "prestretch": self.membrane.prestretch,
            "control": self.control,
            "critical": f"{self.control} (the {self.control} at which the "
            "equilibrium loses stability, the other load fixed)",
            "pressure": self.pressure,
            "voltage": self.voltage,
            "volume": self.volume,
            "apex_height": self.apex_height,
            "stretch1": self.stretch1,
            "stretch2": self.stretch2,
        }


def _state(m, control, x, P, phi, stats):
    l1, l2 = m.nodal_stretches(x)
    return CriticalState(
        m,
        control,
        float(P) + 0.0,
        float(phi) + 0.0,
        float(m.volume(x)) + 0.0,  # + 0.0: no negative zero (a flat state's volume)
        float(m.apex_height(x)) + 0.0,
        float(l1[0]),
        float(l2[0]),
        x,
        stats,
    )


def _search_stretch(m) -> float:
    """Apex stretch up to which a path without a limit point is searched.

    A material with a bounded domain is followed to its limit; one without
    (neo-Hookean, Mooney–Rivlin) to max(10, 3λ0), as `solve_equilibrium`
    searches for a return of the load: far past the neo-Hookean peak, whose
    apex stretch is about 2λ0 for a large prestretch.
    """
    from .equilibrium import _default_stretch_limit

    return _default_stretch_limit(m)


def _first_fold(m, parameter, fixed, x0, ds=0.05, mu0=0.0):
    """The first maximum of `parameter` on the path from (x0, μ0), refined.

    The continuation runs in λ0-invariant variables: the shape scales with
    λ0 (the ring's radius is λ0·A) and the loads with 1/λ0 (P_c → 2/λ0,
    φ_c ≈ 1/λ0), so the arclength is measured in x/λ0 and μ·λ0 and a path
    takes about the same number of steps at any prestretch.

    Raises `NoLimitPointError` when the path rises without a limit point up
    to the material's limit (a strain-stiffening material) or, for a material
    without one, up to the apex stretch max(10, 3λ0); `NumericalError` when
    the continuation cannot be followed or its step budget runs out first.
    """
    fun, resid, dfun = _problem(m, parameter, fixed)
    prev = None
    top = {"mu": mu0, "stretch": float(m.nodal_stretches(x0)[1][0]), "steps": 0, "why": ""}
    locked = _locking_stretch(m)
    cap = _search_stretch(m)
    scale = max(1.0, m.prestretch)
    max_steps = 400

    def stop(step):
        lam = float(m.nodal_stretches(step.x)[1][0])
        if step.mu < -1e-12:
            top["why"] = "returned"
        elif lam >= 0.98 * locked:
            top["why"] = "limit"
        elif lam > cap:
            top["why"] = "cap"
        return bool(top["why"])

    for step in continue_path(
        fun,
        dfun,
        m.bandwidth,
        x0,
        mu0,
        ds / scale,
        ds_max=8 * ds / scale,
        max_steps=max_steps,
        stop=stop,
        xw=1.0 / (np.sqrt(len(x0)) * scale**2),
    ):
        top["steps"] += 1
        if step.mu >= top["mu"]:
            top["mu"] = step.mu
            top["stretch"] = float(m.nodal_stretches(step.x)[1][0])
        if prev is not None and prev.tangent[-1] > 0 >= step.tangent[-1]:
            j = step if abs(step.tangent[-1]) < abs(prev.tangent[-1]) else prev
            res = refine_fold(fun, resid, dfun, m.bandwidth, j.x, j.mu, j.tangent[:-1])
            if not res.converged:
                break
            return res
        prev = step
    other = "voltage" if parameter == "pressure" else "pressure"
    setting = f"prestretch={m.prestretch:g}, {other}={fixed:g}"
    lim = getattr(m.material, "limit", None)
    if top["why"] == "limit" and top["stretch"] >= 0.98 * locked:
        raise NoLimitPointError(
            f"no limit point in {parameter} at {setting}: {m.material.name} stiffens and holds "
            f"every {parameter} up to {top['mu']:.6g}, where the apex (stretch "
            f"{top['stretch']:.4g}) reaches the material's limit {lim.describe()}",
            parameter=parameter,
            reached=top["mu"],
        )
    if top["why"] == "cap" and not np.isfinite(locked):
        raise NoLimitPointError(
            f"no limit point in {parameter} at {setting}: {m.material.name} holds every "
            f"{parameter} up to {top['mu']:.6g}, rising all the way to apex stretch "
            f"{top['stretch']:.4g}, beyond the searched range max(10, 3·prestretch) = {cap:.4g}",
            parameter=parameter,
            reached=top["mu"],
        )
    if top["steps"] > max_steps:
        raise NumericalError(
            f"the {parameter} path at {setting} was followed for {max_steps} continuation "
            f"steps, up to {parameter}={top['mu']:.6g} (apex stretch {top['stretch']:.4g}), "
            "without finding a limit point or reaching the end of the searched range; "
            "try a finer mesh (elements, order)"
        )
    raise NumericalError(
        f"the {parameter} path at {setting} could not be followed beyond {parameter}="
        f"{top['mu']:.6g} (apex stretch {top['stretch']:.4g}) and no limit point was found "
        "before it; try a finer mesh (elements, order)"
    )


class NoLimitPointError(InputError):
    """The path has no limit point: the load can rise up to the material's limit.

    Attributes
    ----------
    parameter : "pressure" or "voltage".
    reached : the largest value of the parameter reached (normalised).
    """

    def __init__(self, message: str, parameter: str = "", reached: float | None = None):
        super().__init__(message)
        self.parameter = parameter
        self.reached = reached


def _locking_stretch(m) -> float:
    """The material's equibiaxial limit stretch (the Gent lock, …); inf if none."""
    lam = getattr(getattr(m.material, "limit", None), "equibiaxial", None)
    return float(lam) if lam is not None and np.isfinite(lam) else np.inf


def _holds_tension(m, phi) -> bool:
    """Whether some equibiaxial stretch λ ≥ λ0 keeps a positive tension s(λ, λ; φ) > 0.

    The apex of an inflated membrane is stretched equibiaxially; if no such
    stretch up to the material's limit (or 10λ0) is taut under φ, no inflated
    state is stable and no pressure can be held.
    """
    top = min(_locking_stretch(m), 10.0 * m.prestretch)
    lam = np.linspace(m.prestretch, top, 400)[:-1]
    lam = lam[m.material.admissible(lam, lam, phi)]
    if lam.size == 0:
        return False
    with np.errstate(all="ignore"):
        s1 = m.material.evaluate(lam, lam, phi).s1
    return bool(np.any(s1 > 0))


def _inflated_start(m, phi):
    """(x, P0) of a stable inflated state at voltage φ and a small pressure P0, or None.

    Used where the flat state cannot start the path: an unstretched ring
    (λ0 = 1, no transverse stiffness), or a voltage past the flat loss of
    tension that inflation can still hold (the tension rises with stretch).
    """
    from ..errors import DemembraneError
    from .equilibrium import solve_equilibrium

    if not _holds_tension(m, phi):
        return None
    for P0 in (1e-3, 1e-2, 0.05, 0.2):
        try:
            eq = solve_equilibrium(m, P0, phi)
        except DemembraneError:
            continue
        if eq.stable:
            return eq.x, P0
    return None


def _flat_is_stiff(m) -> bool:
    return m.prestretch > 1.0 + 1e-6


def critical_pressure(membrane: Membrane, voltage: float = 0.0) -> CriticalState:
    """The critical (peak) pressure P_c at fixed voltage φ (Fig. 4), normalised.

    The pressure path at fixed φ is followed from the flat state (or, for an
    unstretched ring λ0 = 1 or a voltage past the flat loss of tension, from
    a stable inflated state at a small pressure) to its first maximum.

    Raises
    ------
    InputError
        No pressure can be held at this voltage, or (`NoLimitPointError`) the
        pressure rises without a maximum up to the material's limit.
    """
    if not isinstance(membrane, Membrane):
        raise InputError(f"membrane must be a demembrane.Membrane, got {membrane!r}")
    _, phi = check_loads(0.0, voltage)
    m = membrane
    t0 = time.perf_counter()
    flat_crit = critical_voltage(m, 0.0).voltage
    if phi < flat_crit and _flat_is_stiff(m):
        x0, P0 = m.flat_state(), 0.0
    else:
        start = _inflated_start(m, phi)
        if start is None:
            raise InputError(
                f"voltage={phi:g} is at or beyond the critical voltage {flat_crit:.6g} of the "
                f"flat membrane at prestretch={m.prestretch:g}, and no inflated state is taut "
                "at it: no pressure can be held"
            )
        x0, P0 = start
    res = _first_fold(m, "pressure", phi, x0, mu0=P0)
    return _state(
        m,
        "pressure",
        res.x,
        res.mu,
        phi,
        {"elapsed_s": time.perf_counter() - t0, "fold_iterations": res.iterations},
    )


def _flat_omega1_sq(m, phi):
    x = m.flat_state()
    _, K = m.residual_and_tangent(x, 0.0, phi)
    return float(lowest_eigenpairs(K, m.mass(), m.bandwidth, 1)[0][0])


def critical_voltage(membrane: Membrane, pressure: float = 0.0) -> CriticalState:
    """The critical voltage φ_c at fixed pressure P (normalised).

    At P = 0 the membrane stays flat and φ_c is where it loses tension, the
    zero of ω1² of the flat state (1 − λ0⁻⁶ − φ²λ0² = 0 for the neo-Hookean
    model, DESIGN.md §2); it is 0 for an unstretched ring (λ0 = 1).  At
    P > 0 it is the first maximum of the voltage path at fixed P.
    """
    if not isinstance(membrane, Membrane):
        raise InputError(f"membrane must be a demembrane.Membrane, got {membrane!r}")
    P, _ = check_loads(pressure, 0.0)
    m = membrane
    t0 = time.perf_counter()
    if P == 0.0:
        if not _flat_is_stiff(m) or _flat_omega1_sq(m, 0.0) <= 0.0:
            # an unstretched ring has no tension to lose: any voltage slackens it
            return _state(
                m, "voltage", m.flat_state(), 0.0, 0.0, {"elapsed_s": time.perf_counter() - t0}
            )
        # ω1²(φ²) of the flat state is linear for an ideal dielectric, so a secant step is
        # exact; it is never evaluated at its root, where every transverse ω² is 0 (a
        # degenerate cluster), but just short of it, and iterated for other materials.
        a = 0.0
        b = 0.3 * (1 - m.prestretch**-6) / m.prestretch**2
        fa, fb = _flat_omega1_sq(m, a), _flat_omega1_sq(m, b**0.5)
        if fb == fa:
            raise NumericalError(
                f"the flat membrane at prestretch={m.prestretch:g} has no critical voltage "
                "(its lowest frequency does not change with the voltage)"
            )
        c = b - fb * (b - a) / (fb - fa)
        for _ in range(30):
            if not c > 0:
                raise NumericalError("the flat membrane has no critical voltage")
            d = c * (1 - 1e-3)
            a, fa, b, fb = b, fb, d, _flat_omega1_sq(m, d**0.5)
            if fb == fa:
                break
            c_new = b - fb * (b - a) / (fb - fa)
            done = abs(c_new - c) < 1e-13 * c
            c = c_new
            if done:
                break
        b = c
        phi = b**0.5
        return _state(
            m, "voltage", m.flat_state(), 0.0, phi, {"elapsed_s": time.perf_counter() - t0}
        )
    from .equilibrium import solve_equilibrium

    x0 = solve_equilibrium(m, P, 0.0).x
    res = _first_fold(m, "voltage", P, x0, ds=0.02)
    return _state(
        m,
        "voltage",
        res.x,
        P,
        res.mu,
        {"elapsed_s": time.perf_counter() - t0, "fold_iterations": res.iterations},
    )


@dataclass(frozen=True, eq=False)
class CriticalCurve(SummaryHTML):
    """The critical curve in the (P, φ) plane at one prestretch (Fig. 5).

    `pressure` and `voltage` run from the pure-pressure end (φ = 0) to the
    pure-voltage end (P = 0).
    """

    prestretch: float
    pressure: np.ndarray
    voltage: np.ndarray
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


# points per critical curve: ~5 ms each at the default mesh, and up to 40× as many where the
# fold goes on past the flat loss of tension, so 2000 is minutes, not hours
MAX_CURVE_POINTS = 2000


def critical_curve(membrane: Membrane, points: int = 40) -> CriticalCurve:
    """Trace the fold in (P, φ) by fold continuation in φ (Fig. 5)."""
    if not (
        isinstance(points, (int, np.integer))
        and not isinstance(points, bool)
        and 3 <= points <= MAX_CURVE_POINTS
    ):
        raise InputError(f"points must be an integer from 3 to {MAX_CURVE_POINTS}, got {points!r}")
    if not isinstance(membrane, Membrane):
        raise InputError(f"membrane must be a demembrane.Membrane, got {membrane!r}")
    m = membrane
    t0 = time.perf_counter()
    start = critical_pressure(m, 0.0)
    phi_end = critical_voltage(m, 0.0).voltage
    # uniform in φ: near φ = 0 the curve is P ≈ P0 − cφ², vertical in the (P, φ) plane.
    # The last point, the flat end (a bifurcation of the flat state), is appended exactly.
    # Where inflation holds more voltage than the flat state (tension rising with the
    # stretch, small λ0), the fold goes on past φ_flat: it is followed at the same spacing
    # until it ends, and no flat end is appended.
    past_flat = _holds_tension(m, phi_end * (1 + 1e-3) + 1e-6)
    if past_flat:
        h = max(phi_end, 0.05) / (points - 1)
        phis = h * np.arange(0, 40 * points)
    else:
        phis = np.linspace(0.0, phi_end, points)[:-1]
    P_list, phi_list = [start.pressure], [0.0]
    # state of the continuation: the last fold (φ, x, P) and the one before it
    cur = (0.0, start.x, start.pressure)
    prev = None
    _, K0 = _problem(m, "pressure", 0.0)[0](start.x, start.pressure)
    b = lowest_eigenpairs(K0, m.mass(), m.bandwidth, 1)[1][:, 0]
    stopped = False
    for phi in phis[1:]:
        target = phi
        for _ in range(10):  # halve the step in φ until the fold system converges
            fun, resid, dfun = _problem(m, "pressure", target)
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
                    break
                target = phi
            else:
                target = 0.5 * (phi0 + target)
        else:
            stopped = True
        if stopped:
            break
        P_list.append(cur[2])
        phi_list.append(phi)
    if not past_flat:
        P_list.append(0.0)
        phi_list.append(phi_end)
    return CriticalCurve(
        m.prestretch,
        np.array(P_list),
        np.array(phi_list),
        {
            "elapsed_s": time.perf_counter() - t0,
            "points": len(P_list),
            "complete": not stopped,
            "end": (
                f"the fold continues past the flat loss of tension (voltage={phi_end:.6g}) "
                f"and was followed to voltage={phi_list[-1]:.6g}, where it ends"
                if past_flat
                else f"the flat membrane's loss of tension at voltage={phi_end:.6g}"
            ),
        },
    )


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


def _snap_stretch_limit(m) -> float:
    """Apex stretch at which `snap_through` ends its trace (see there)."""
    lock = _locking_stretch(m)
    return 0.98 * lock if np.isfinite(lock) else _search_stretch(m)


def _material_words(material) -> str:
    args = ", ".join(f"{k} = {v:g}" for k, v in material.params.items())
    return f"{material.name}" + (f" ({args})" if args else "")


def _refuse_no_snap(m, setting, path, maxima, max_steps) -> None:
    """Raise why the traced pressure path shows no snap-through (see `snap_through`)."""
    what = _material_words(m.material)
    top = float(np.max(path.apex_stretch))
    note = path.note or "no reason given"
    if "max_steps" in note or "could not step further" in note:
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
    lock = _locking_stretch(m)
    lim = m.material.limit
    if note.startswith("stopped at the stretch limit"):
        note = (
            f"traced to 98% of the equibiaxial stretch at the material's limit {lim.describe()}"
            if np.isfinite(lock)
            else f"traced to apex stretch max(10, 3·prestretch) = {_search_stretch(m):.4g}"
        )
    elif note.startswith("stopped at the apex height limit"):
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


@dataclass(frozen=True, eq=False)
class SnapThrough(SummaryHTML):
    """Snap-through of a strain-stiffening membrane at fixed voltage (paper §3).

    Under pressure control the p–v curve rises to a maximum, falls to a
    minimum and rises again.  Loading past the maximum the membrane jumps, at
    that pressure, to the stable state on the upper branch; unloading past
    the minimum it jumps back down.

    Attributes
    ----------
    maximum, minimum : LimitPoint
    jump_up, jump_down : dict with the pressure and the volume and apex
        height before and after each jump.
    path : the traced Path.
    """

    maximum: object
    minimum: object
    jump_up: dict
    jump_down: dict
    path: object = field(repr=False, default=None)

    def _summary_fields(self) -> dict:
        return {
            "maximum pressure": self.maximum.pressure,
            "minimum pressure": self.minimum.pressure,
            **{f"jump up {k}": v for k, v in self.jump_up.items()},
        }

    def to_xarray(self):
        """The traced path, with the limit points and jumps as attributes."""
        import json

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
            "jump_up": self.jump_up,
            "jump_down": self.jump_down,
        }


def snap_through(
    membrane: Membrane, voltage: float = 0.0, *, stop_pressure=None, ds: float = 0.02
) -> SnapThrough:
    """Both limit points of a snap-through and the jumps between stable branches.

    The pressure path is traced until it rises past its maximum again, up to
    98% of the material's equibiaxial limit stretch (the pressure rises
    without bound before it, so a minimum lies well inside) or, for a material
    without one, an apex stretch of max(10, 3λ0), within 2000 steps.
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
    from .equilibrium import solve_equilibrium
    from .path import trace_path

    if not isinstance(membrane, Membrane):
        raise InputError(f"membrane must be a demembrane.Membrane, got {membrane!r}")
    m = membrane
    _, phi = check_loads(0.0, voltage)
    setting = f"prestretch={m.prestretch:g}, voltage={phi:g}"
    if _never_stiffens(m.material):
        raise InputError(
            f"no snap-through at {setting} for {_material_words(m.material)}: it does not "
            "stiffen, so past its maximum (the critical pressure) the pressure only falls as "
            "the membrane inflates and no minimum follows; snap-through needs a "
            "strain-stiffening material (e.g. gent, arruda-boyce)"
        )
    P0 = 0.0 if m.prestretch > 1.0 + 1e-6 else 1e-3  # a slack membrane starts inflated
    max_steps = 2000
    path = trace_path(
        m,
        "pressure",
        fixed=phi,
        start=P0,
        ds=ds,
        ds_max=4 * ds,
        max_steps=max_steps,
        apex_limit=max(50.0, 20.0 * m.prestretch),
        stretch_limit=_snap_stretch_limit(m),
        stop=stop_pressure,
        rise_past_max=True,
    )
    maxima = [p for p in path.limit_points if p.kind == "maximum"]
    minima = [p for p in path.limit_points if p.kind == "minimum" and maxima]
    minima = [p for p in minima if p.volume > maxima[0].volume]
    if not maxima or not minima:
        _refuse_no_snap(m, setting, path, maxima, max_steps)
    mx, mn = maxima[0], minima[0]

    def on_branch(P, upper):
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

    up = on_branch(mx.pressure * (1 - 1e-9), upper=True)
    down = on_branch(mn.pressure * (1 + 1e-9), upper=False)
    jump_up = {
        "pressure": mx.pressure,
        "volume_before": mx.volume,
        "volume_after": up.volume,
        "apex_height_before": mx.apex_height,
        "apex_height_after": up.apex_height,
    }
    jump_down = {
        "pressure": mn.pressure,
        "volume_before": mn.volume,
        "volume_after": down.volume,
        "apex_height_before": mn.apex_height,
        "apex_height_after": down.apex_height,
    }
    return SnapThrough(mx, mn, jump_up, jump_down, path)
