"""The search for the largest worst-case margin of an inverse design (`design`), robust to
a forward evaluation that fails, and honest about whether its optimum is certified.

In the scaled variables u ∈ [0, 1]^d and the slack t, SLSQP solves

    maximise t  subject to  g_i(u) − m_i − t ≥ 0,  r_j(u) = 0,

from the best of the start points.  A design where the forward model raises is not
evaluable: inside SLSQP its constraints read `FAILED_SLACK` (every margin far below any
t SLSQP may take, t ≥ −2), so the line search backs off from it; its gradient is the last
one evaluated.  A design beyond the critical state (`NoEquilibriumError`, or any
`InputError` of the forward model) is a physical answer — no design there — and counts as
infeasible; any other error (a `NumericalError`: a solver that could not follow its path)
is a *solver failure*: the model could not say what happens there, and the optimum may
lie in that region.

The result is **certified** only when the SLSQP run it comes from reported success with
no failed evaluation and no start failed; otherwise `Search.notes` says exactly why.
When the first run is not clean, SLSQP restarts from the next best starts (up to
`RESTARTS` runs in all) and the best design of all the runs is kept.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import DemembraneError, InputError
from ..scaling import loads_in_si
from .design_margins import side_of

#: The slack a design that cannot be evaluated reads inside SLSQP: below any t it may
#: take (t ∈ [−2, 2]), so that each such point violates every constraint by ≥ 8.
FAILED_SLACK = -10.0
#: The residual a design whose frequencies cannot be evaluated reads inside SLSQP.
FAILED_RESIDUAL = 10.0
#: SLSQP runs at most (the best start, then the next best while none is clean).
RESTARTS = 3


class InfeasibleDesign(InputError):
    """No design within the bounds meets the targets (with every margin): the message
    names the binding bound or constraint; `binding` is its name."""

    def __init__(self, message: str, binding: str = ""):
        super().__init__(message, parameter="target")
        self.binding = binding


@dataclass
class Failures:
    """The forward evaluations that raised: (x (SI), message, where) of each solver
    failure, and how many designs were found beyond the critical state (infeasible)."""

    solver: list = field(default_factory=list)
    infeasible: int = 0

    def add(self, pb, u, exc: DemembraneError, where: str) -> None:
        if isinstance(exc, InputError):
            self.infeasible += 1
        else:
            line = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            scales = getattr(getattr(pb.at(u), "case", None), "scales", None)
            self.solver.append((pb.x(u), loads_in_si(line, scales), where))

    def count(self, where: str) -> int:
        return sum(1 for f in self.solver if f[2] == where)

    def example(self, pb, where: str) -> str:
        """ "prestretch = 3.55654, pressure = 3.2 Pa: <the message>" of the first one."""
        x, message, _ = next(f for f in self.solver if f[2] == where)
        at = ", ".join(
            f"{f.name} = {v:.6g}{' ' + f.variable.unit if f.variable.unit else ''}"
            for f, v in zip(pb.free, x)
        )
        return f"{at}: {message}"


@dataclass
class Run:
    """One SLSQP run: its design `u`, worst slack `t`, iterations, whether it is
    `clean` (success, no failed evaluation) and, when not, why."""

    u: np.ndarray
    t: float
    iterations: int
    clean: bool
    why: str = ""


@dataclass
class Search:
    """The search's outcome: the design `u`, its worst slack `t`, SLSQP iterations (all
    runs), whether the optimum is `certified` and, when not, the `notes` saying why."""

    u: np.ndarray
    t: float
    iterations: int
    certified: bool
    notes: tuple = ()
    runs: int = 1


def best_margin(pb, points, failures: Failures) -> Search:
    """The largest worst slack t = min_i(g_i − m_i): SLSQP on (u, t) with the targets as
    equalities from the best of `points`, and from the next best while no run is clean."""
    scored = []
    for u in points:
        try:
            scored.append((float(pb.margins(u)[0].min()), tuple(u)))
        except DemembraneError as exc:
            failures.add(pb, u, exc, "start")
    if not scored:
        why = ""
        if failures.count("start"):
            why = f" (the solver failed at {failures.example(pb, 'start')})"
        raise InfeasibleDesign(
            f"no design within the bounds could be solved{why}: narrow the bounds"
        )
    order = sorted(scored, reverse=True)
    runs = []
    for t0, u0 in order[:RESTARTS]:
        runs.append(_slsqp(pb, np.array(u0), t0, failures))
        if runs[-1].clean:
            break
    best = max(runs, key=lambda r: r.t)
    notes = _notes(pb, best, runs, failures, len(points))
    return Search(best.u, best.t, sum(r.iterations for r in runs), not notes, notes, len(runs))


def _notes(pb, best: Run, runs, failures: Failures, n_starts: int) -> tuple:
    """The reasons the optimum `best` is not certified (none: it is)."""
    out = []
    if not best.clean:
        out.append(f"the SLSQP run that gave the design {best.why}")
    started = failures.count("start")
    if started:
        out.append(
            f"the forward model failed at {started} of {n_starts} start points (e.g. at "
            f"{failures.example(pb, 'start')})"
        )
    moved = failures.count("search")
    if moved and best.clean:
        out.append(
            f"the forward model failed at {moved} point(s) SLSQP tried in another run (e.g. "
            f"at {failures.example(pb, 'search')})"
        )
    if not out:
        return ()
    tried = f" ({len(runs)} SLSQP runs from the best starts)" if len(runs) > 1 else ""
    return (
        "not certified: "
        + "; ".join(out)
        + f"{tried}; a better design may lie where the model could not be evaluated",
    )


def _slsqp(pb, u0, t0: float, failures: Failures) -> Run:
    """One SLSQP run on (u, t) from (u0, t0), a failed evaluation read as infeasible."""
    from scipy.optimize import minimize

    d = len(u0)
    sides = [side_of(c, pb.at(u0), pb.evaluate(u0)[0]) for c in pb.cons]
    before = len(failures.solver)
    guard = _Guard(pb, sides, d, failures)
    cons = [{"type": "ineq", "fun": guard.slack, "jac": guard.slack_jac}]
    if pb.targets:
        cons.append({"type": "eq", "fun": guard.residual, "jac": guard.residual_jac})
    res = minimize(
        lambda z: (-z[d], np.append(np.zeros(d), -1.0)),
        np.append(u0, t0),
        jac=True,
        method="SLSQP",
        bounds=[(0.0, 1.0)] * d + [(-2.0, 2.0)],
        constraints=cons,
        options={"ftol": 1e-9, "maxiter": 60},
    )
    failed = len(failures.solver) - before
    why = []
    if not res.success:
        why.append(f"did not report success (SLSQP: {res.message})")
    if failed:
        why.append(
            f"met {failed} point(s) where the forward model failed and backed off from them "
            f"(e.g. at {failures.example(pb, 'search')})"
        )
    u = np.clip(res.x[:d], 0, 1)
    try:
        ok = not pb.targets or np.max(np.abs(pb.residuals(u)[0])) < 1e-6
        t = float(pb.margins(u)[0].min()) if ok else -np.inf
    except DemembraneError as exc:
        failures.add(pb, u, exc, "search")
        why.append("ended where the forward model fails")
        t = -np.inf
    if t < t0:  # SLSQP ended below its start: keep the start
        if not why:
            why.append("ended below its start point")
        return Run(u0, t0, int(res.nit), False, " and ".join(why))
    return Run(u, t, int(res.nit), not why, " and ".join(why))


class _Guard:
    """SLSQP's constraint functions on z = (u, t), a failed forward evaluation read as an
    infeasible point (`FAILED_SLACK`, `FAILED_RESIDUAL`; the last gradient evaluated)."""

    def __init__(self, pb, sides, d, failures: Failures):
        self.pb, self.sides, self.d, self.failures = pb, sides, d, failures
        self.bad = set()  # the designs (u, rounded) whose evaluation failed
        n = len(pb.cons)
        self.last = {
            "slack": np.hstack([np.zeros((n, d)), -np.ones((n, 1))]),
            "residual": np.zeros((len(pb.targets), d + 1)),
        }

    def _failed(self, z, exc) -> None:
        self.bad.add(self._key(z))
        self.failures.add(self.pb, np.clip(z[: self.d], 0, 1), exc, "search")

    def _key(self, z) -> tuple:
        return tuple(np.round(np.clip(z[: self.d], 0, 1), 15))

    def slack(self, z):
        try:
            if self._key(z) in self.bad:  # failed before: not evaluated again
                raise _Known
            return self.pb.margins(z[: self.d], self.sides)[0] - z[self.d]
        except _Known:
            return np.full(len(self.pb.cons), FAILED_SLACK - z[self.d])
        except DemembraneError as exc:
            self._failed(z, exc)
            return np.full(len(self.pb.cons), FAILED_SLACK - z[self.d])

    def slack_jac(self, z):
        if self._key(z) in self.bad:
            return self.last["slack"]
        try:
            g = self.pb.margins(z[: self.d], self.sides, grad=True)[1]
        except DemembraneError:
            return self.last["slack"]
        self.last["slack"] = np.hstack([g, -np.ones((len(self.pb.cons), 1))])
        return self.last["slack"]

    def residual(self, z):
        try:
            return self.pb.residuals(z[: self.d])[0]
        except DemembraneError as exc:
            self._failed(z, exc)
            return np.full(len(self.pb.targets), FAILED_RESIDUAL)

    def residual_jac(self, z):
        if self._key(z) in self.bad:
            return self.last["residual"]
        try:
            J = self.pb.residuals(z[: self.d], grad=True)[1]
        except DemembraneError:
            return self.last["residual"]
        self.last["residual"] = np.hstack([J, np.zeros((len(self.pb.targets), 1))])
        return self.last["residual"]


class _Known(Exception):
    """A design whose evaluation failed before (`_Guard.bad`)."""
