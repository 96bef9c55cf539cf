"""The loading path past a limit point, back to the requested load (paper §3).

When load stepping stalls at fraction s0 < 1 of (P, φ), pseudo-arclength continuation
(`solvers.continuation`) in the load magnitude μ = s·|(P, φ)| follows the path through its
limit points until it regains the requested load at a stable state: for a
strain-stiffening membrane that is the upper branch reached by the snap-through
(`Equilibrium.branch` = "upper", the jump's load in `Equilibrium.note`).  Only when the
path never comes back to the load (the pressure falls as a neo-Hookean membrane inflates
without bound) is the load refused (`NoEquilibriumError`, naming the critical state), and
a stall at the material's limit is an `InadmissibleStateError` naming it
(docs/numerics.md, Equilibrium).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import DemembraneError, NoEquilibriumError, NumericalError
from ..membrane import Membrane
from ..solvers import banded
from ..solvers.continuation import ContinuationStep, continue_path
from ..solvers.fold import refine_fold
from .flat import flat_critical_voltage
from .problem import LoadProblem, default_stretch_limit, locking_stretch, ray_problem


@dataclass
class _Search:
    """What the continuation along the loading ray found."""

    x: np.ndarray | None = None  # the stable state at the requested load
    folds: list = field(default_factory=list)  # (step, next step) around each maximum of μ
    stretch: float = 0.0  # the apex stretch of the last step
    why: str = "ended"  # why it ended: "stretch", "returned" or "ended"
    stop: bool = False
    last: ContinuationStep | None = None


def continue_to_load(path, x0, s0: float, stretch_limit, explain):
    """Follow the loading path of `path` (a `loading.Loading`) from the stable state x0
    at fraction s0 to the first stable state at s = 1.

    Returns (x, branch, note); raises `NoEquilibriumError` when the path never regains
    the load before the apex stretch reaches `stretch_limit` (default
    `problem.default_stretch_limit`), or `NumericalError` when it stalls without a
    reason found.  `explain` names the critical state (see `loading.Explain`).
    """
    m, P, phi = path.m, path.P, path.phi
    L = float(np.hypot(P, phi))
    eP, ef = P / L, phi / L
    problem = ray_problem(m, eP, ef)
    lam_max = stretch_limit if stretch_limit is not None else default_stretch_limit(m)
    found = _follow(path, problem, np.asarray(x0, float), s0 * L, L, lam_max)
    folds = [_fold_load(problem, m.bandwidth, a, b) for a, b in found.folds]
    if found.x is not None:
        return (found.x, *_branch_note(folds, s0, eP, ef, phi))
    reached = {"pressure": s0 * P, "voltage": s0 * phi, "fraction": s0}
    if not folds:
        last_x = found.last.x if found.last is not None else x0
        _refuse_stall(m, last_x, P, phi, reached, explain)
        raise NumericalError(
            f"could not follow the loading path to pressure={P:g}, voltage={phi:g} at "
            f"prestretch={m.prestretch:g}: stepping and continuation stalled at load "
            f"fraction {s0:.4g}; try a finer mesh (elements, order)"
        )
    crit = folds[0] * eP if phi == 0.0 else None
    text, crit_p, crit_v = explain(m, P, phi, crit)
    raise NoEquilibriumError(
        f"no stable equilibrium at pressure={P:g}, voltage={phi:g} for "
        f"prestretch={m.prestretch:g}: the load is beyond the critical state"
        + text
        + _past_the_fold(m, found, lam_max, stretch_limit),
        reached=reached,
        pressure=P,
        voltage=phi,
        critical_pressure=crit_p,
        critical_voltage=crit_v,
    )


def _follow(path, problem: LoadProblem, x0, mu0: float, L: float, lam_max: float) -> _Search:
    """Continuation in μ from (x0, μ0) until a stable state at μ = L, an apex stretch above
    `lam_max`, or μ < 0 (at most 2000 steps)."""
    m = path.m
    u = m.bandwidth
    found = _Search()
    for step in continue_path(
        problem.fun,
        problem.dfun,
        u,
        x0,
        mu0,
        0.02,
        ds_max=0.1,
        max_steps=2000,
        stop=lambda step: found.stop,
    ):
        path.continuation += 1
        lam = float(m.nodal_stretches(step.x)[1][0])
        found.stretch = lam
        last = found.last
        if last is not None and last.tangent[-1] > 0 >= step.tangent[-1]:
            found.folds.append((last, step))
        if last is not None and last.mu < L <= step.mu:
            # the path regains the load: Newton at s = 1 from the interpolated state
            w = (L - last.mu) / (step.mu - last.mu)
            res = path.newton((1 - w) * last.x + w * step.x, path.P, path.phi)
            if res.converged and banded.is_positive_definite(res.tangent, u):
                found.x = res.x
                found.stop = True
        if lam > lam_max:
            found.why = "stretch"
            found.stop = True
        if step.mu < 0.0:
            found.why = "returned"
            found.stop = True
        found.last = step
    return found


def _branch_note(folds, s0: float, eP: float, ef: float, phi: float) -> tuple[str, str]:
    """(branch, note) of a state regained by continuation."""
    if not folds:
        return (
            "loading",
            f"reached by arclength continuation from load fraction {s0:.3g} "
            "(load stepping stalled there without a limit point)",
        )
    mu = folds[0]
    where = f"pressure={mu * eP:.6g}" + (f", voltage={mu * ef:.6g}" if phi else "")
    return (
        "upper",
        f"upper branch, reached after a snap-through at {where} "
        "(the lower branch ends at that limit point)",
    )


def _past_the_fold(m: Membrane, found: _Search, lam_max: float, stretch_limit) -> str:
    """How the path went on past its limit point without regaining the load."""
    lam = found.stretch
    if found.why == "stretch" and lam_max < locking_stretch(m):
        # name the keyword only when it was passed: the default is no one's option to change
        end = (
            f"stretch_limit = {lam_max:g}"
            if stretch_limit is not None
            else f"the end of the search, max(10, 3·prestretch) = {lam_max:g}"
        )
        return (
            f"; past it the load falls as the membrane inflates, followed to apex stretch "
            f"{lam:.3g} ({end}) without regaining the load"
        )
    if found.why == "stretch":
        return (
            f"; past it the load falls, followed to the material's limit (apex stretch "
            f"{lam:.3g}) without regaining the load"
        )
    if found.why == "returned":
        return "; past it the loading path turns back to zero load without regaining the load"
    return (
        f"; past it the load falls, and the path ends at apex stretch {lam:.3g} "
        "without regaining the load"
    )


def _refuse_stall(m: Membrane, x, P, phi, reached, explain) -> None:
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
    if np.isfinite(locking_stretch(m)):
        _refuse_flat_stall(m, P, phi, reached)
        return  # a stiffening material may hold the load further on: no verdict here
    text, crit_p, crit_v = explain(m, P, phi)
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
    if phi == 0.0:
        return
    try:
        phi_flat = flat_critical_voltage(m)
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


def _fold_load(problem: LoadProblem, u: int, a, b) -> float:
    """The load μ at the limit point between continuation steps a and b (refined)."""
    j = b if abs(b.tangent[-1]) < abs(a.tangent[-1]) else a
    res = refine_fold(*problem, u, j.x, j.mu, j.tangent[:-1])
    if res.converged and min(a.mu, b.mu) - 1e-3 <= res.mu <= max(a.mu, b.mu) + 1e-3:
        return float(res.mu)
    return float(max(a.mu, b.mu))
