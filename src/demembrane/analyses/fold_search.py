"""The first limit point of a one-parameter equilibrium path (paper §3, Fig. 4).

The path F(x; μ) = 0 (`problem.load_problem`) is followed by pseudo-arclength
continuation from a stable state to its first maximum of μ, which is refined by the
minimally augmented system of `solvers.fold` (docs/numerics.md, Continuation).  A path
that rises without one up to the material's limit, or for a material without one up to
an apex stretch of max(10, 3λ0), has no limit point: `NoLimitPointError`.

`first_instability` follows the same path and watches every harmonic family on the way
(`bifurcation`): the first instability is the fold or, where one comes before it, a
bifurcation into a harmonic n ≥ 1 or the n = 0 torsional family.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DemembraneError, InputError, NumericalError
from ..membrane import Membrane
from ..solvers.continuation import continue_path
from ..solvers.fold import FoldResult, refine_fold
from .bifurcation import Bifurcation, HarmonicWatch, refine
from .problem import default_stretch_limit, load_problem, locking_stretch

#: Continuation steps a search for the first limit point may take.
MAX_STEPS = 400


class NoLimitPointError(InputError):
    """The path has no limit point: the load can rise up to the material's limit.

    Attributes
    ----------
    load : "pressure" or "voltage", the load traced.
    reached : the largest value of that load reached (normalised).
    """

    def __init__(self, message: str, load: str = "", reached: float | None = None):
        super().__init__(message)
        self.load = load
        self.reached = reached


@dataclass
class _Top:
    """The highest point of the path so far and why the search ended."""

    mu: float
    stretch: float
    steps: int = 0
    why: str = ""  # "returned", "limit" (the material's) or "cap" (the searched range)


def first_fold(
    m: Membrane, parameter: str, fixed: float, x0, ds: float = 0.05, mu0: float = 0.0
) -> FoldResult:
    """The first maximum of `parameter` ("pressure" or "voltage") on the path from
    (x0, μ0) with the other load `fixed`, refined.

    The continuation runs in λ0-invariant variables: the shape scales with
    λ0 (the ring's radius is λ0·A) and the loads with 1/λ0 (P_c → 2/λ0,
    φ_c ≈ 1/λ0), so the arclength is measured in x/λ0 and μ·λ0 and a path
    takes about the same number of steps at any prestretch.

    Raises `NoLimitPointError` when the path rises without a limit point up
    to the material's limit (a strain-stiffening material) or, for a material
    without one, up to the apex stretch max(10, 3λ0); `NumericalError` when
    the continuation cannot be followed or its step budget runs out first.
    """
    return _search(m, parameter, fixed, x0, ds, mu0, None)


@dataclass(frozen=True)
class Instability:
    """The first instability of a path: its fold and the first bifurcation before it.

    `fold` is the refined fold (None where the path has none, `fold_error` says why);
    `bifurcation` the first bifurcation into a watched family before the fold (None if
    none); `first` is "bifurcation" or "fold".  `tension_lost` is the load at the first
    continuation step with a compressive principal stress (None if none up to the end).
    """

    fold: FoldResult | None
    bifurcation: Bifurcation | None
    fold_error: Exception | None = None
    tension_lost: float | None = None

    @property
    def first(self) -> str:
        return "fold" if self.bifurcation is None else "bifurcation"


def first_instability(
    m: Membrane, parameter: str, fixed: float, x0, harmonics, ds: float = 0.05, mu0: float = 0.0
) -> Instability:
    """`first_fold`, watching the harmonic families of `harmonics` at every step.

    The path's start must be stable against them (`InputError` naming the families
    otherwise).  A bifurcation found before the fold is refined (`bifurcation.refine`);
    the fold is still located, for reference.  Where the path has no fold but a
    bifurcation, the bifurcation is the answer (the fold's error is kept); without
    either, the fold's error is raised.
    """
    watch = HarmonicWatch(m, parameter, fixed, tuple(harmonics))
    fold, error = None, None
    try:
        fold = _search(m, parameter, fixed, x0, ds, mu0, watch)
    except DemembraneError as exc:
        if watch.bracket is None:
            raise
        error = exc
    bif = None
    if watch.bracket is not None:
        problem = load_problem(m, parameter, fixed)
        bif = refine(watch, problem, _xw(m, x0))
    return Instability(fold, bif, error, watch.tension_lost)


def _xw(m: Membrane, x0) -> float:
    """The weight of x in the arclength metric (λ0-invariant, see `first_fold`)."""
    return 1.0 / (np.sqrt(len(x0)) * max(1.0, m.prestretch) ** 2)


def _search(m, parameter, fixed, x0, ds, mu0, watch: HarmonicWatch | None) -> FoldResult:
    """The loop of `first_fold`; `watch`, when given, sees every step and the fold."""
    problem = load_problem(m, parameter, fixed)
    top = _Top(mu0, float(m.nodal_stretches(x0)[1][0]))
    locked = locking_stretch(m)
    cap = default_stretch_limit(m)
    scale = max(1.0, m.prestretch)

    def stop(step):
        lam = float(m.nodal_stretches(step.x)[1][0])
        if step.mu < -1e-12:
            top.why = "returned"
        elif lam >= 0.98 * locked:
            top.why = "limit"
        elif lam > cap:
            top.why = "cap"
        return bool(top.why)

    prev = None
    for step in continue_path(
        problem.fun,
        problem.dfun,
        m.bandwidth,
        x0,
        mu0,
        ds / scale,
        ds_max=8 * ds / scale,
        max_steps=MAX_STEPS,
        stop=stop,
        xw=_xw(m, x0),
    ):
        if watch is not None and prev is None:
            _check_start(watch, step, parameter)
        top.steps += 1
        if step.mu >= top.mu:
            top.mu = step.mu
            top.stretch = float(m.nodal_stretches(step.x)[1][0])
        if prev is not None and prev.tangent[-1] > 0 >= step.tangent[-1]:
            j = step if abs(step.tangent[-1]) < abs(prev.tangent[-1]) else prev
            res = refine_fold(*problem, m.bandwidth, j.x, j.mu, j.tangent[:-1])
            if not res.converged:
                break
            if watch is not None:
                watch.see_end(res.x, res.mu)  # the steps past the fold are not watched
            return res
        if watch is not None and prev is not None:
            watch.see(step)
        prev = step
    raise _no_fold(m, parameter, fixed, top, locked, cap)


def _check_start(watch: HarmonicWatch, step, parameter: str) -> None:
    """Refuse a path whose start is already unstable against a watched family."""
    lost = watch.start(step)
    if lost:
        names = ", ".join(f"n = {n}" + (" (torsion)" if n == 0 else "") for n, _ in lost[:4])
        raise InputError(
            f"the {parameter} path starts at {parameter}={step.mu:.6g} from a state already "
            f"unstable against harmonic {names}"
            + (" (the membrane has lost tension: it wrinkles)" if watch.tension_lost else "")
            + ", so no first instability can be located along it",
            parameter="harmonics",
        )


def _no_fold(m: Membrane, parameter: str, fixed: float, top: _Top, locked, cap) -> Exception:
    """Why the search found no limit point, as the error to raise."""
    other = "voltage" if parameter == "pressure" else "pressure"
    setting = f"prestretch={m.prestretch:g}, {other}={fixed:g}"
    lim = getattr(m.material, "limit", None)
    if top.why == "limit" and top.stretch >= 0.98 * locked:
        return NoLimitPointError(
            f"no limit point in {parameter} at {setting}: {m.material.name} stiffens and holds "
            f"every {parameter} up to {top.mu:.6g}, where the apex (stretch "
            f"{top.stretch:.4g}) reaches the material's limit {lim.describe()}",
            load=parameter,
            reached=top.mu,
        )
    if top.why == "cap" and not np.isfinite(locked):
        return NoLimitPointError(
            f"no limit point in {parameter} at {setting}: {m.material.name} holds every "
            f"{parameter} up to {top.mu:.6g}, rising all the way to apex stretch "
            f"{top.stretch:.4g}, beyond the searched range max(10, 3·prestretch) = {cap:.4g}",
            load=parameter,
            reached=top.mu,
        )
    if top.steps > MAX_STEPS:
        return NumericalError(
            f"the {parameter} path at {setting} was followed for {MAX_STEPS} continuation "
            f"steps, up to {parameter}={top.mu:.6g} (apex stretch {top.stretch:.4g}), "
            "without finding a limit point or reaching the end of the searched range; "
            "try a finer mesh (elements, order)"
        )
    return NumericalError(
        f"the {parameter} path at {setting} could not be followed beyond {parameter}="
        f"{top.mu:.6g} (apex stretch {top.stretch:.4g}) and no limit point was found "
        "before it; try a finer mesh (elements, order)"
    )
