"""Inverse design (issue 18, item 3): the design that meets the targets with the largest
worst-case margin.

Given a case (SI), free variables with bounds (`design_spec.Free`), targets (`Target`:
a natural frequency in Hz, or a ratio of two) and least margins (`Margins`), `design`
solves, in the scaled variables u = (x − low)/(high − low) ∈ [0, 1]^d,

    maximise t  subject to  r_j(u) = f_j(u)/f_j* − 1 = 0  (each target),
                            g_i(u) − m_i ≥ t              (each constraint, `design_margins`),

with SLSQP (scipy.optimize) and the exact gradients of the frequencies and critical loads
(`demembrane.sensitivities`; `design_model`).  The global start: a scrambled Sobol sample
of the box (scipy.stats.qmc); each point is first brought onto the targets (SLSQP on
½Σr_j² within the box; frequencies only, cheap), the margins are evaluated at those
points and the best starts the SLSQP above (`design_search`: a design where the forward
model fails reads as infeasible, SLSQP restarts from the next best starts while a run is
not clean, and the result says whether its optimum is certified and, if not, why).  A
last Gauss–Newton step holds the targets to round-off.  When the targets cannot be met
within the bounds, or no design meets them with every margin, `InfeasibleDesign` names
the binding bound or constraint.
"""

from __future__ import annotations

import time

import numpy as np

from ..errors import DemembraneError, InputError
from .design_margins import At, constraints, margin, needs
from .design_model import DesignModel
from .design_result import DesignResult
from .design_search import Failures, InfeasibleDesign, best_margin
from .design_spec import Free, Margins, Target, free_variable, target

#: Targets are met when every |r_j| is below this (relative; SLSQP's equality
#: constraints and the Gauss–Newton step reach ~1e-12, so 1e-9 leaves room).
TARGET_TOL = 1e-9
#: A bound is active when u is this close to 0 or 1.
ACTIVE = 1e-6


class _Problem:
    """The design problem in the scaled variables u; caches each u's evaluation."""

    def __init__(self, case, free, targets, margins, tongue_modes):
        self.case, self.free, self.targets = case, tuple(free), tuple(targets)
        self.cons = constraints(case, self.free, margins, tongue_modes)
        freqs = [f for t in self.targets for f in (t.top, t.bottom) if f is not None]
        if case.band is not None:
            from .design_spec import Frequency

            freqs.append(Frequency(0, 1))
        self.model = DesignModel(case, self.free, freqs, needs(self.cons), tongue_modes)
        self.low = np.array([f.low for f in self.free])
        self.width = np.array([f.high - f.low for f in self.free])
        self.index = {f.name: i for i, f in enumerate(self.free)}
        self._cache = {}

    def x(self, u):
        return self.low + np.clip(np.asarray(u, float), 0.0, 1.0) * self.width

    def at(self, u) -> At:
        return At(self.model.case_at(self.x(u)), self.index, self.width)

    def evaluate(self, u, full: bool = True, grad: bool = False):
        """(raw, gradients in u or None) at `u`, cached; `full`: the margins' quantities too."""
        key = (tuple(np.round(np.clip(u, 0, 1), 15)), full)
        hit = self._cache.get(key)
        if hit is None or (grad and hit[1] is None):
            raw = hit[0] if hit else self.model.raw(self.x(u), full=full)
            g = None
            if grad:
                gx = self.model.gradients(self.x(u), raw)
                g = {k: v * self.width for k, v in gx.items()}  # d/du = d/dx · width
            hit = (raw, g)
            self._cache[key] = hit
            if len(self._cache) > 256:
                self._cache.pop(next(iter(self._cache)))
        return hit

    def residuals(self, u, grad: bool = False, full: bool = False):
        """r_j at `u` and, with `grad`, dr_j/du (rows)."""
        raw, g = self.evaluate(u, full, grad)
        r = np.array([t.of(raw.values) / t.value - 1 for t in self.targets])
        if not grad:
            return r, None
        rows = []
        for t in self.targets:
            v = raw.values
            if t.bottom is None:
                d = g[t.top.name]
            else:
                top, bot = v[t.top.name], v[t.bottom.name]
                d = g[t.top.name] / bot - top / bot**2 * g[t.bottom.name]
            rows.append(d / t.value)
        return r, np.array(rows).reshape(len(self.targets), len(self.free))

    def margins(self, u, sides=None, grad: bool = False):
        """g_i − m_i at `u` (and, with `grad`, their gradients in u)."""
        raw, g = self.evaluate(u, True, grad)
        at = self.at(u)
        sides = sides or [None] * len(self.cons)
        vals, rows = [], []
        for c, s in zip(self.cons, sides):
            gi, di = margin(c, at, raw, g, s)
            vals.append(gi - c.required)
            rows.append(di)
        return np.array(vals), (np.array(rows) if grad else None)


def design(
    case,
    targets=(),
    free=(),
    *,
    margins: Margins | None = None,
    starts: int = 16,
    tongue_modes: int = 3,
    seed: int = 0,
) -> DesignResult:
    """The design of `case` that meets `targets` with the largest worst-case margin.

    Parameters
    ----------
    case : Case
        The membrane and its loads (SI, `load_case`); its values start nothing, they fix
        every variable that is not free.
    targets : dict {name: value}, or a sequence of `design_spec.Target` or (name, value)
        Each a natural frequency (Hz) or a ratio of two, met as an equality, e.g.
        ``{"f1": 70.0}``, ``{"f(2,1)": 300.0}``, ``{"f2/f1": 1.8}``.
    free : dict {name: (low, high)}, or a sequence of `design_spec.Free` or triples
        The free variables with their bounds (SI: Pa, V, m), at least one, e.g.
        ``{"prestretch": (2, 4), "pressure": (20, 150)}``: prestretch (on the case's
        ring), pressure, voltage (Φdc), thickness, electrode_mass.
    margins : `design_spec.Margins`
        The least margins (fractions): critical loads (default 10%), breakdown field
        (10%), band (0).
    starts : int
        Points of the Sobol sample of the box (a power of 2 is best), ≥ 1.
    tongue_modes : int
        r–z modes whose principal tongue at the operating AC amplitude must stay out
        of the band (where the case has one and an AC amplitude).

    Returns `DesignResult`; raises `InfeasibleDesign` (an `InputError`) naming the
    binding bound or constraint when no design meets the targets with every margin.
    """
    t0 = time.perf_counter()
    free, targets = _as_free(free), _as_targets(targets)
    _check(free, targets, starts, tongue_modes)
    tongue = tuple(range(1, tongue_modes + 1)) if case.ac_voltage > 0 else ()
    pb = _Problem(case, free, targets, margins or Margins(), tongue if case.band else ())
    _probe(pb)
    points = _sobol(len(free), starts, seed)
    failures = Failures()
    if targets:
        points = _onto_targets(pb, points, failures)
    found = best_margin(pb, points, failures)
    u = _newton(pb, found.u) if targets else found.u
    slack, _ = pb.margins(u)
    if slack.min() < -1e-9:
        message = _margin_message(pb, u, slack)
        if not found.certified:  # the search that says so could not see everywhere
            message += " (" + "; ".join(found.notes) + ")"
        raise InfeasibleDesign(message, pb.cons[int(slack.argmin())].name)
    stats = {
        "evaluations": pb.model.evaluations,
        "starts": starts,
        "iterations": found.iterations,
        "slsqp_runs": found.runs,
        "solver_failures": len(failures.solver),
        "elapsed_s": time.perf_counter() - t0,
    }
    return DesignResult.build(pb, u, stats, found.certified, found.notes)


def _as_targets(targets) -> tuple:
    """`Target`s from Targets, (name, value) pairs or a dict {name: value}."""
    items = targets.items() if isinstance(targets, dict) else targets
    return tuple(t if isinstance(t, Target) else target(*t) for t in items)


def _as_free(free) -> tuple:
    """`Free` variables from Frees, (name, low, high) triples or a dict {name: (low, high)}."""
    if isinstance(free, dict):
        free = [(k, *v) for k, v in free.items()]
    return tuple(f if isinstance(f, Free) else free_variable(*f) for f in free)


def _check(free, targets, starts, tongue_modes):
    if not free:
        raise InputError("give at least one free design variable", parameter="free")
    names = [f.name for f in free]
    for n in names:
        if names.count(n) > 1:
            raise InputError(f"design variable {n!r} is given twice", parameter="free")
    given = [t.name for t in targets]
    for n in given:
        if given.count(n) > 1:
            raise InputError(
                f"target {n!r} is given twice; give each target once", parameter="target"
            )
    if len(targets) > len(free):
        raise InputError(
            f"{len(targets)} targets need at least as many free variables, got {len(free)}",
            parameter="target",
        )
    for key, v, least in (("starts", starts, 1), ("tongue_modes", tongue_modes, 0)):
        if isinstance(v, bool) or not isinstance(v, int) or v < least:
            raise InputError(f"{key} must be an integer ≥ {least}, got {v!r}", parameter=key)


def _probe(pb: _Problem) -> None:
    """The targets' frequencies at the box's centre, so that a mode that does not exist
    (no out-of-plane mode k of harmonic n) is refused at once, naming the target; a
    centre beyond the critical state proves nothing and is passed over."""
    from ..errors import NoEquilibriumError

    try:
        pb.evaluate(np.full(len(pb.free), 0.5), full=False)
    except NoEquilibriumError:
        pass


def _sobol(d: int, n: int, seed: int) -> np.ndarray:
    """`n` points of a scrambled Sobol sample of [0, 1]^d (scipy.stats.qmc)."""
    import warnings

    from scipy.stats import qmc

    with warnings.catch_warnings():  # n not a power of 2: still a good spread
        warnings.simplefilter("ignore")
        return qmc.Sobol(d, scramble=True, seed=seed).random(n)


def _onto_targets(pb: _Problem, points, failures: Failures | None = None) -> np.ndarray:
    """Each point moved onto the targets (SLSQP on ½Σr² in the box); those that reach
    them, or `InfeasibleDesign` naming the binding bounds when none does.  A point whose
    forward evaluation raises is passed over and recorded in `failures`."""
    from scipy.optimize import minimize

    def fun(u):
        r, J = pb.residuals(u, grad=True)
        return 0.5 * float(r @ r), J.T @ r

    reached, best = [], None
    for u0 in points:
        try:
            res = minimize(
                fun,
                u0,
                jac=True,
                method="SLSQP",
                bounds=[(0.0, 1.0)] * len(u0),
                options={"ftol": 1e-24, "maxiter": 100},
            )
            u = _newton(pb, np.clip(res.x, 0, 1))
            r, _ = pb.residuals(u)
        except DemembraneError as exc:
            if failures is not None:
                failures.add(pb, u0, exc, "start")
            continue
        if np.max(np.abs(r)) < TARGET_TOL:
            reached.append(u)
        elif best is None or r @ r < best[1] @ best[1]:
            best = (u, r)
    if reached:
        _, first = np.unique(np.round(reached, 6), axis=0, return_index=True)
        return np.array(reached)[np.sort(first)]  # one of each (u to 1e-6), unrounded
    if best is None:
        raise InfeasibleDesign("no design within the bounds could be solved: narrow the bounds")
    raise InfeasibleDesign(*_target_message(pb, *best))


def _newton(pb: _Problem, u, steps: int = 8):
    """Gauss–Newton steps u ← u − J⁺r (least-norm, clipped to the box) until every
    |r_j| < TARGET_TOL/10: the targets to round-off, the margins barely moved."""
    u = np.array(u, float)
    for _ in range(steps):
        r, J = pb.residuals(u, grad=True)
        if np.max(np.abs(r)) < TARGET_TOL / 10:
            break
        free = ~(((u <= 0) & (J.T @ r > 0)) | ((u >= 1) & (J.T @ r < 0)))
        step = np.zeros_like(u)
        step[free] = np.linalg.lstsq(J[:, free], r, rcond=None)[0]
        u = np.clip(u - step, 0.0, 1.0)
    return u


def _bounds_text(pb: _Problem, u, grad) -> list[str]:
    """The bounds active at `u` that the objective with gradient `grad` pushes against."""
    out = []
    for i, f in enumerate(pb.free):
        if u[i] >= 1 - ACTIVE and grad[i] < 0:
            out.append(f.bound_text(upper=True))
        elif u[i] <= ACTIVE and grad[i] > 0:
            out.append(f.bound_text(upper=False))
    return out


def _target_message(pb: _Problem, u, r):
    """ "f1 = 500 Hz is beyond what the bounds allow: prestretch ≤ 4 binds (f1 ≤ 212 Hz
    there)" — the closest design `u` (residuals `r`) and the bounds that stop it."""
    _, J = pb.residuals(u, grad=True)
    bounds = _bounds_text(pb, u, J.T @ r)
    raw, _ = pb.evaluate(u, full=False)
    wanted = " and ".join(t.describe() for t in pb.targets)
    reach = ", ".join(
        f"{t.name} {'≤' if ri < 0 else '≥'} {t.of(raw.values):.4g}{' Hz' if t.unit else ''}"
        for t, ri in zip(pb.targets, r)
    )
    if bounds:
        verb = "binds" if len(bounds) == 1 else "bind"
        return (
            f"{wanted} is beyond what the bounds allow: {' and '.join(bounds)} {verb} "
            f"({reach} there)",
            bounds[0],
        )
    return f"{wanted} cannot be met within the bounds: the closest design reaches {reach}", ""


def _margin_message(pb: _Problem, u, slack) -> str:
    """The constraint that binds at the best design `u` and how short it falls."""
    i = int(slack.argmin())
    c = pb.cons[i]
    got = slack[i] + c.required
    wanted = " and ".join(t.describe() for t in pb.targets) or "the constraints"
    return (
        f"no design within the bounds meets {wanted} with every margin: the {c.name} "
        f"margin binds (at best {100 * got:.3g}%, {100 * c.required:.3g}% required)"
    )
