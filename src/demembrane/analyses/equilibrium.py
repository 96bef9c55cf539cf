"""Static equilibrium at given (λ0, P, φ) (paper §3).

Newton's method with a line search on the exact discrete residual, and
automatic load stepping along the proportional path s·(P, φ), s: 0 → 1, from
the flat prestretched state.  Each accepted step must be a stable state
(positive-definite tangent), so the solution stays on the branch reached by
loading.  When the steps shrink below `min_step` before s = 1 (a limit point
of the loading path, or a hard stretch of it), pseudo-arclength continuation
in the load magnitude μ = s·|(P, φ)| follows the path through the limit
points until it regains the requested load at a stable state: for a
strain-stiffening membrane that is the upper branch reached by the
snap-through (`Equilibrium.branch` = "upper", with the jump's load in
`Equilibrium.note`).  Only when the path never comes back to the load (the
pressure falls as a neo-Hookean membrane inflates without bound) does
`NoEquilibriumError` say that the load is beyond the critical state.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, NoEquilibriumError, NumericalError, check_finite
from ..membrane import Membrane, check_loads
from ..solvers import banded
from ..solvers.continuation import continue_path
from ..solvers.fold import refine_fold
from ..solvers.newton import newton, tangent_scale

#: Values of `Equilibrium.branch`.
BRANCHES = ("loading", "upper", "initial", "unloaded")


@dataclass(frozen=True, eq=False)
class Equilibrium:
    """A state of equilibrium of the membrane (normalised units, DESIGN.md §1).

    Attributes
    ----------
    membrane : Membrane
    pressure : P = pA/(μH).
    voltage : φ = Φ/(H√(μ/ε)).
    x : state vector (free nodal r, z).
    R, r, z : nodes and their deformed coordinates (units A).
    stretch1, stretch2 : λ1 (eq 1), λ2 (eq 2) at the nodes.
    true_field : E = λ1λ2φ at the nodes (units √(μ/ε)).
    s1, s2 : nominal stresses (eqs 15–16, units μ).
    sigma1, sigma2 : true stresses λ1 s1, λ2 s2 (eqs 18–19, units μ).
    apex_height : z(0), units A.
    volume : v (eq 3), units A³.
    stable : whether the tangent is positive definite (pressure control).
    branch : which equilibrium this is, where several may exist at one load:
        "loading" (reached by loading s·(P, φ) from the flat state without a
        jump), "upper" (reached by loading after a snap-through: the loading
        path passed a limit point and jumped to the upper branch), "initial"
        (continued from a given initial state) or "unloaded" (P = φ = 0).
    note : one sentence on how the state was reached (empty when by plain
        load stepping), e.g. "upper branch, reached after a snap-through at
        pressure=1.75263".
    stats : solver statistics (newton iterations, load steps, elapsed_s).
    """

    membrane: Membrane
    pressure: float
    voltage: float
    x: np.ndarray = field(repr=False)
    R: np.ndarray = field(repr=False)
    r: np.ndarray = field(repr=False)
    z: np.ndarray = field(repr=False)
    stretch1: np.ndarray = field(repr=False)
    stretch2: np.ndarray = field(repr=False)
    true_field: np.ndarray = field(repr=False)
    s1: np.ndarray = field(repr=False)
    s2: np.ndarray = field(repr=False)
    sigma1: np.ndarray = field(repr=False)
    sigma2: np.ndarray = field(repr=False)
    apex_height: float = 0.0
    volume: float = 0.0
    stable: bool = True
    stats: dict = field(default_factory=dict, repr=False)
    branch: str = "loading"
    note: str = ""

    @property
    def tension_lost(self) -> np.ndarray:
        """Nodes where a principal true stress is compressive (σ1 < 0 or σ2 < 0): the
        membrane would wrinkle there and membrane theory no longer holds."""
        return (self.sigma1 < 0) | (self.sigma2 < 0)

    def field_exceeds(self, breakdown_field: float) -> np.ndarray:
        """Nodes where the true field is above `breakdown_field` (normalised, √(μ/ε))."""
        return self.true_field > breakdown_field

    def flags(self, breakdown_field: float | None = None) -> list[str]:
        """Physical limits reached at this state, as sentences (empty when none)."""
        out = []
        lost = self.tension_lost
        if lost.any():
            R = self.R[lost]
            out.append(
                f"loss of tension (compressive principal stress) at R/A in "
                f"[{R.min():.3g}, {R.max():.3g}]: the membrane would wrinkle"
            )
        if breakdown_field is not None:
            over = self.field_exceeds(breakdown_field)
            if over.any():
                out.append(
                    f"true field above the breakdown field at R/A in "
                    f"[{self.R[over].min():.3g}, {self.R[over].max():.3g}] "
                    f"(max {self.true_field.max() / breakdown_field:.3g}× breakdown)"
                )
        return out

    @property
    def prestretch(self) -> float:
        return self.membrane.prestretch

    @property
    def apex_stretch(self) -> float:
        """λ1 = λ2 at the centre (the membrane's most stretched point)."""
        return float(self.stretch2[0])

    def tangent(self) -> np.ndarray:
        """The tangent stiffness K at this state (band form)."""
        return self.membrane.residual_and_tangent(self.x, self.pressure, self.voltage)[1]

    def table(self) -> dict:
        """Column name -> nodal array: the shape and stretch table."""
        return {
            "R": self.R,
            "r": self.r,
            "z": self.z,
            "stretch1": self.stretch1,
            "stretch2": self.stretch2,
            "true_field": self.true_field,
            "s1": self.s1,
            "s2": self.s2,
            "sigma1": self.sigma1,
            "sigma2": self.sigma2,
        }

    def summary(self) -> dict:
        return {
            "prestretch": self.prestretch,
            "pressure": self.pressure,
            "voltage": self.voltage,
            "material": repr(self.membrane.material),
            "apex_height": self.apex_height,
            "volume": self.volume,
            "apex_stretch": self.apex_stretch,
            "stable": self.stable,
            "branch": self.branch,
            "note": self.note,
            "flags": self.flags(),
        }

    def to_xarray(self):
        """An `xarray.Dataset` over the nodes R, units in attributes."""
        import xarray as xr

        units = {
            "R": "A",
            "r": "A",
            "z": "A",
            "stretch1": "1",
            "stretch2": "1",
            "true_field": "sqrt(mu/epsilon)",
            "s1": "mu",
            "s2": "mu",
            "sigma1": "mu",
            "sigma2": "mu",
        }
        t = self.table()
        ds = xr.Dataset(
            {k: ("R", v, {"units": units[k]}) for k, v in t.items() if k != "R"},
            coords={"R": ("R", t["R"], {"units": "A", "long_name": "reference radius"})},
        )
        ds.attrs.update(
            {k: (str(v) if isinstance(v, (bool, str)) else v) for k, v in self.summary().items()}
        )
        return ds

    def plot(self, ax=None):
        """Deformed shape z(r) (paper Fig. 2); returns the axes."""
        from ..plotting import plot_shape

        return plot_shape([self], ax=ax)

    def _repr_html_(self) -> str:
        s = self.summary()
        rows = "".join(f"<tr><td>{k}</td><td>{v}</td></tr>" for k, v in s.items())
        return f"<table><caption>Equilibrium</caption>{rows}</table>"


def _newton_at(m: Membrane, x0, P, phi, max_iter=25):
    u = m.bandwidth
    return newton(
        lambda x: m.residual(x, P, phi),
        lambda x: m.residual_and_tangent(x, P, phi),
        lambda K, f: banded.solve(K, u, f),
        x0,
        rtol=1e-11,
        max_iter=max_iter,
        scale=tangent_scale,
    )


def solve_equilibrium(
    membrane: Membrane,
    pressure: float,
    voltage: float = 0.0,
    *,
    initial=None,
    min_step: float = 1e-3,
    stretch_limit: float | None = None,
) -> Equilibrium:
    """Equilibrium of `membrane` under pressure P and voltage φ (normalised).

    The state is the stable one reached by loading along s·(P, φ), s: 0 → 1,
    from the flat prestretched state (DESIGN.md §3): by load stepping while
    it converges, then, past a limit point of the loading path, by
    pseudo-arclength continuation to the first stable state at the requested
    load (`Equilibrium.branch` and `Equilibrium.note` say which).

    Parameters
    ----------
    membrane : Membrane
    pressure : float
        P = pA/(μH) ≥ 0 (dimensionless).
    voltage : float
        φ = Φ/(H√(μ/ε)) ≥ 0 (dimensionless).
    initial : array, optional
        A starting state vector (e.g. a neighbouring solution); tried first
        with a full step, and the result (branch "initial") is the stable
        state Newton reaches from it.
    min_step : float
        Load-step fraction, in (0, 0.5], below which stepping hands over to
        arclength continuation.
    stretch_limit : float, optional
        Apex stretch λ1 = λ2 at which the continuation gives up looking for a
        return of the load (default: the material's equibiaxial limit, e.g.
        the Gent lock; for a material without one, max(10, 3λ0)).

    Raises
    ------
    InputError
        An argument out of range.
    NoEquilibriumError
        No stable equilibrium at this load: the loading path passes the
        critical state and never regains the load (beyond the critical state).
    NumericalError
        Neither stepping nor continuation could follow the loading path.
    """
    if not isinstance(membrane, Membrane):
        raise InputError(f"membrane must be a demembrane.Membrane, got {membrane!r}")
    P, phi = check_loads(pressure, voltage)
    P, phi = P + 0.0, phi + 0.0  # a given −0.0 is 0.0 (no "-0" in outputs)
    min_step = check_finite("min_step", min_step)
    if not 0.0 < min_step <= 0.5:
        raise InputError(f"min_step must be in (0, 0.5], got {min_step:g}")
    if stretch_limit is not None:
        stretch_limit = check_finite("stretch_limit", stretch_limit)
        if not stretch_limit > 1.0:
            raise InputError(f"stretch_limit must be a finite number > 1, got {stretch_limit:g}")
    m = membrane
    u = m.bandwidth
    t0 = time.perf_counter()
    count = {"iters": 0, "steps": 0, "continuation": 0}

    def attempt(x0, s):
        # a full step may need many iterations; a failed small step is cut short
        res = _newton_at(m, x0, s * P, s * phi, max_iter=25 if count["steps"] < 2 else 12)
        count["iters"] += res.iterations
        if res.converged and banded.is_positive_definite(res.tangent, u):
            return res.x
        return None

    x = None
    branch, note = "loading", ""
    if initial is not None:
        x0 = np.asarray(initial, float)
        if x0.shape != (m.n_dof,):
            raise InputError(
                f"initial must be a state vector of {m.n_dof} entries, got shape {x0.shape}"
            )
        x = attempt(x0, 1.0)
        count["steps"] += 1
        if x is not None:
            branch, note = "initial", "the stable state reached from the given initial state"
    if x is None and P == 0.0 and phi == 0.0:
        x = m.flat_state()  # the unloaded state, an exact equilibrium for any λ0
        branch = "unloaded"
    if x is None:
        s, ds = 0.0, 1.0
        xs, x_prev, s_prev = m.flat_state(), None, None
        if not _flat_is_stiff(m):
            # λ0 ≈ 1: the flat state has no transverse stiffness, so loading cannot
            # start from it; start from a cap-shaped guess at a fraction of the load
            xs, s = _slack_start(m, P, attempt)
            count["steps"] += 1
            if xs is None:
                raise NoEquilibriumError(
                    f"no stable equilibrium at pressure={P:g}, voltage={phi:g} for "
                    f"prestretch={m.prestretch:g}: the unstretched membrane has no "
                    "transverse stiffness and voltage alone makes it lose tension"
                    if P == 0.0
                    else f"no stable equilibrium found at pressure={P:g}, voltage={phi:g} for "
                    f"prestretch={m.prestretch:g} from a slack start",
                    reached={"pressure": 0.0, "voltage": 0.0, "fraction": 0.0},
                    pressure=P,
                    voltage=phi,
                    critical_voltage=0.0 if P == 0.0 else None,
                )
            ds = 1.0 - s if s < 1.0 else 1.0
        while s < 1.0:
            s_try = min(1.0, s + ds)
            pred = xs if x_prev is None else xs + (s_try - s) / (s - s_prev) * (xs - x_prev)
            xn = attempt(pred, s_try)
            count["steps"] += 1
            if xn is not None:
                x_prev, s_prev, xs, s = xs, s, xn, s_try
                ds *= 2.0
            else:
                ds *= 0.5
                if ds < min_step:
                    break
        if s < 1.0 and P == 0.0:
            # voltage alone keeps the membrane flat: past the loss of tension nothing holds
            text, _, phi_flat = _explain(m, P, phi)
            raise NoEquilibriumError(
                f"no stable equilibrium at pressure={P:g}, voltage={phi:g} for "
                f"prestretch={m.prestretch:g}: the load is beyond the critical state" + text,
                reached={"pressure": 0.0, "voltage": s * phi, "fraction": s},
                pressure=P,
                voltage=phi,
                critical_voltage=phi_flat,
            )
        if s < 1.0:
            xs, branch, note = _continue_to_load(m, xs, s, P, phi, stretch_limit, count)
        x = xs
    elapsed = time.perf_counter() - t0
    return build_equilibrium(
        m,
        x,
        P,
        phi,
        stats={
            "newton_iterations": count["iters"],
            "load_steps": count["steps"],
            "continuation_steps": count["continuation"],
            "elapsed_s": elapsed,
            "unknowns": m.n_dof,
        },
        branch=branch,
        note=note,
    )


def _locking_stretch(m: Membrane) -> float:
    """The material's equibiaxial limit stretch (the Gent lock, …); inf if none."""
    lam = getattr(getattr(m.material, "limit", None), "equibiaxial", None)
    return float(lam) if lam is not None and np.isfinite(lam) else np.inf


def _default_stretch_limit(m: Membrane) -> float:
    """Apex stretch at which the search for a return of the load ends.

    A material with a bounded domain (the Gent lock, Arruda–Boyce locking)
    stiffens without bound before its equibiaxial limit, so the loading path
    must come back before it (5% margin: the apex node may pass it slightly
    while every Gauss point is inside); one without (neo-Hookean) is followed
    to max(10, 3λ0), far past its peak, where the pressure only falls.
    """
    locked = _locking_stretch(m)
    if np.isfinite(locked):
        return 1.05 * locked
    return max(10.0, 3.0 * m.prestretch)


def _continue_to_load(m: Membrane, x0, s0, P, phi, stretch_limit, count):
    """Follow the loading path s·(P, φ) from the stable state x0 at fraction s0.

    Pseudo-arclength continuation (solvers.continuation) in μ = s·L,
    L = |(P, φ)|, through limit points, to the first stable state at μ = L.
    Returns (x, branch, note); raises `NoEquilibriumError` when the path never
    regains the load before the apex stretch reaches `stretch_limit`.
    """
    L = float(np.hypot(P, phi))
    eP, ef = P / L, phi / L
    u = m.bandwidth
    locked = _locking_stretch(m)
    lam_max = stretch_limit if stretch_limit is not None else _default_stretch_limit(m)

    def fun(x, mu):
        return m.residual_and_tangent(x, mu * eP, mu * ef)

    def resid(x, mu):
        return m.residual(x, mu * eP, mu * ef)

    def dfun(x, mu, h=1e-6):
        d = eP * m.dresidual_dpressure(x)
        if ef:
            # ∂F/∂φ by a central difference (F is smooth in φ; only the Jacobian uses it)
            f = mu * ef
            d = d + ef * (m.residual(x, mu * eP, f + h) - m.residual(x, mu * eP, f - h)) / (2 * h)
        return d

    found = {"x": None, "folds": [], "stretch": 0.0, "why": "ended", "stop": False}
    last = None
    for step in continue_path(
        fun,
        dfun,
        u,
        np.asarray(x0, float),
        s0 * L,
        0.02,
        ds_max=0.1,
        max_steps=2000,
        stop=lambda step: found["stop"],
    ):
        count["continuation"] += 1
        lam = float(m.nodal_stretches(step.x)[1][0])
        found["stretch"] = lam
        if last is not None and last.tangent[-1] > 0 >= step.tangent[-1]:
            found["folds"].append((last, step))
        if last is not None and last.mu < L <= step.mu:
            # the path regains the load: Newton at s = 1 from the interpolated state
            w = (L - last.mu) / (step.mu - last.mu)
            res = _newton_at(m, (1 - w) * last.x + w * step.x, P, phi)
            count["iters"] += res.iterations
            if res.converged and banded.is_positive_definite(res.tangent, u):
                found["x"] = res.x
                found["stop"] = True
        if lam > lam_max:
            found["why"] = "stretch"
            found["stop"] = True
        if step.mu < 0.0:
            found["why"] = "returned"
            found["stop"] = True
        last = step
    folds = [_fold_load(fun, resid, dfun, u, a, b) for a, b in found["folds"]]
    if found["x"] is not None:
        if not folds:
            return (
                found["x"],
                "loading",
                (
                    f"reached by arclength continuation from load fraction {s0:.3g} "
                    "(load stepping stalled there without a limit point)"
                ),
            )
        mu = folds[0]
        where = f"pressure={mu * eP:.6g}" + (f", voltage={mu * ef:.6g}" if phi else "")
        return (
            found["x"],
            "upper",
            (
                f"upper branch, reached after a snap-through at {where} "
                "(the lower branch ends at that limit point)"
            ),
        )
    reached = {"pressure": s0 * P, "voltage": s0 * phi, "fraction": s0}
    if not folds:
        _refuse_stall(m, last.x if last is not None else x0, P, phi, reached, locked)
        raise NumericalError(
            f"could not follow the loading path to pressure={P:g}, voltage={phi:g} at "
            f"prestretch={m.prestretch:g}: stepping and continuation stalled at load "
            f"fraction {s0:.4g}; try a finer mesh (elements, order)"
        )
    lam = found["stretch"]
    if found["why"] == "stretch" and lam_max < locked:
        # name the keyword only when it was passed: the default is no one's option to change
        end = (
            f"stretch_limit = {lam_max:g}"
            if stretch_limit is not None
            else f"the end of the search, max(10, 3·prestretch) = {lam_max:g}"
        )
        past = (
            f"; past it the load falls as the membrane inflates, followed to apex stretch "
            f"{lam:.3g} ({end}) without regaining the load"
        )
    elif found["why"] == "stretch":
        past = (
            f"; past it the load falls, followed to the material's limit (apex stretch "
            f"{lam:.3g}) without regaining the load"
        )
    elif found["why"] == "returned":
        past = "; past it the loading path turns back to zero load without regaining the load"
    else:
        past = (
            f"; past it the load falls, and the path ends at apex stretch {lam:.3g} "
            "without regaining the load"
        )
    crit = folds[0] * eP if phi == 0.0 else None
    text, crit_p, crit_v = _explain(m, P, phi, crit)
    raise NoEquilibriumError(
        f"no stable equilibrium at pressure={P:g}, voltage={phi:g} for "
        f"prestretch={m.prestretch:g}: the load is beyond the critical state" + text + past,
        reached=reached,
        pressure=P,
        voltage=phi,
        critical_pressure=crit_p,
        critical_voltage=crit_v,
    )


def _refuse_stall(m: Membrane, x, P, phi, reached, locked) -> None:
    """Raise the input error behind a stall of the loading path, if there is one.

    A path that stalls without passing a limit point either ran into the
    material's limit (the Gent lock, Arruda–Boyce locking: `InadmissibleStateError`
    naming it) or, for a material that does not stiffen, lies beyond the critical
    state at this voltage (`NoEquilibriumError`, checked against an independent
    critical-state solve).  Returns when neither holds (a genuine numerical stall).
    """
    err = m.limit_stall_error(x, "the loading path (load stepping and continuation stall there)")
    if err is not None:
        raise err
    if np.isfinite(locked):
        _refuse_flat_stall(m, P, phi, reached)
        return  # a stiffening material may hold the load further on: no verdict here
    text, crit_p, crit_v = _explain(m, P, phi)
    if crit_v is not None or (crit_p is not None and P > crit_p):
        raise NoEquilibriumError(
            f"no stable equilibrium at pressure={P:g}, voltage={phi:g} for "
            f"prestretch={m.prestretch:g}: the load is beyond the critical state" + text,
            reached=reached,
            pressure=P,
            voltage=phi,
            critical_pressure=crit_p,
            critical_voltage=crit_v,
        )


def _refuse_flat_stall(m: Membrane, P, phi, reached) -> None:
    """Refuse a stall of a stiffening material at the flat membrane's loss of tension.

    Loading along s·(P, φ) with little pressure keeps the membrane nearly flat,
    and it loses tension where the flat state does, at φ_flat (the zero of its
    ω1²).  When the loading path stalls there (the voltage reached is within 1%
    of φ_flat: load stepping resolves the fraction to `min_step`) and the
    continuation past it never regained the load at a stable state (checked by
    the caller), no equilibrium lies on the loading path within the material's
    domain: `NoEquilibriumError` naming φ_flat.  Returns otherwise.
    """
    from ..errors import DemembraneError
    from .critical import critical_voltage

    if phi == 0.0:
        return
    try:
        phi_flat = critical_voltage(m, 0.0).voltage
    except DemembraneError:
        return
    if not (phi_flat > 0.0 and reached["voltage"] >= 0.99 * phi_flat):
        return
    raise NoEquilibriumError(
        f"no stable equilibrium at pressure={P:g}, voltage={phi:g} for "
        f"prestretch={m.prestretch:g}: the loading path reaches the flat membrane's loss of "
        f"tension at voltage={phi_flat:.6g} (load fraction {reached['fraction']:.3g}, pressure "
        f"{reached['pressure']:.3g}), and past it the continuation never regains the load at "
        "a stable state within the material's domain (the pressure is too small to keep the "
        "membrane taut)",
        reached=reached,
        pressure=P,
        voltage=phi,
        critical_voltage=phi_flat,
    )


def _fold_load(fun, resid, dfun, u, a, b) -> float:
    """The load μ at the limit point between continuation steps a and b (refined)."""
    j = b if abs(b.tangent[-1]) < abs(a.tangent[-1]) else a
    res = refine_fold(fun, resid, dfun, u, j.x, j.mu, j.tangent[:-1])
    if res.converged and min(a.mu, b.mu) - 1e-3 <= res.mu <= max(a.mu, b.mu) + 1e-3:
        return float(res.mu)
    return float(max(a.mu, b.mu))


def _explain(m: Membrane, P: float, phi: float, critical_pressure=None):
    """('; the critical pressure at voltage=… is …', P_c, φ_c) or the flat loss of tension.

    `critical_pressure`, when known (from the loading path at φ = 0), is used
    as is; otherwise it is computed.  Unknown values are None.
    """
    from ..errors import DemembraneError
    from .critical import critical_pressure as _critical_pressure
    from .critical import critical_voltage

    Pc = critical_pressure
    try:
        if Pc is None:
            phi_flat = critical_voltage(m, 0.0).voltage
            if phi >= phi_flat:
                return (
                    f"; the flat membrane loses tension at voltage={phi_flat:.6g}, "
                    "so no pressure can be held",
                    None,
                    phi_flat,
                )
            Pc = _critical_pressure(m, phi).pressure
    except DemembraneError:
        return "", None, None
    return f"; the critical pressure at voltage={phi:g} is {Pc:.6g}", Pc, None


def _flat_is_stiff(m: Membrane) -> bool:
    """Whether the unloaded flat state is a stable start (positive transverse tension)."""
    x = m.flat_state()
    K = m.residual_and_tangent(x, 0.0, 0.0)[1]
    return banded.is_positive_definite(K, m.bandwidth) and m.prestretch > 1.0 + 1e-6


def _slack_start(m: Membrane, P: float, attempt):
    """First stable state of a slack membrane: caps of height ~ (sP)^(1/3).

    A membrane without prestretch deflects as P^(1/3) (its stiffness comes from
    the stretching the deflection itself causes).  Returns (x, s) or (None, 0).
    """
    if P <= 0.0:
        return None, 0.0
    for s in (1.0, 0.3, 0.1, 0.03, 0.01):
        for c in (0.6, 0.3, 1.2):
            x = attempt(m.cap_state(c * (s * P) ** (1 / 3)), s)
            if x is not None:
                return x, s
    return None, 0.0


def build_equilibrium(
    m: Membrane, x, P, phi, stable=None, stats=None, branch="loading", note=""
) -> Equilibrium:
    """Post-process a solved state vector into an `Equilibrium` (see its attributes)."""
    m.check_admissible(x, phi, where="the equilibrium")
    r, z = m.fields(x)
    l1, l2 = m.nodal_stretches(x)
    if not (np.all(np.isfinite(l1)) and np.all(l1 > 0)):
        raise NumericalError("equilibrium has a non-positive stretch; refine the mesh")
    st = m.material.evaluate(l1, l2, phi)
    if stable is None:
        stable = banded.is_positive_definite(m.residual_and_tangent(x, P, phi)[1], m.bandwidth)
    # + 0.0 turns a negative zero (the flat state's volume, −0.0) into 0.0: no "-0" in outputs
    r, z, l1, l2 = r + 0.0, z + 0.0, l1 + 0.0, l2 + 0.0
    s1, s2 = st.s1 + 0.0, st.s2 + 0.0
    return Equilibrium(
        membrane=m,
        pressure=P,
        voltage=phi,
        x=np.asarray(x),
        R=m.mesh.nodes.copy(),
        r=r,
        z=z,
        stretch1=l1,
        stretch2=l2,
        true_field=l1 * l2 * phi + 0.0,
        s1=s1,
        s2=s2,
        sigma1=l1 * s1 + 0.0,
        sigma2=l2 * s2 + 0.0,
        apex_height=float(m.apex_height(x)) + 0.0,
        volume=float(m.volume(x)) + 0.0,
        stable=bool(stable),
        stats=stats or {},
        branch=branch,
        note=note,
    )
