"""Equilibrium by loading from the flat state (paper §3; docs/numerics.md, Equilibrium).

Newton's method with a line search on the exact discrete residual, and automatic load
stepping along the proportional path s·(P, φ), s: 0 → 1, from the flat prestretched
state.  Each accepted step must be a stable state of the axisymmetric (r–z) problem
(positive-definite tangent), so the solution stays on the branch reached by loading.
When the steps shrink below `min_step` before s = 1 (a limit point of the loading path,
or a hard stretch of it), arclength continuation takes over (`through_limit.continue_to_load`).

Where no state is found, the refusal names the critical state the load is beyond; that
needs the critical states (analyses.critical), which themselves start from equilibria,
so the caller passes the function that names it (`explain`, normally
`critical.beyond_critical`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

from ..errors import NoEquilibriumError
from ..membrane import Membrane
from ..solvers import banded
from ..solvers.newton import NewtonResult, newton, tangent_scale
from .equilibrium import Equilibrium, SolveStats, build_equilibrium
from .through_limit import continue_to_load

#: explain(m, P, φ, P_c=None) -> (sentence, P_c, φ_c): the critical state the load (P, φ)
#: is beyond, as a sentence starting "; " (or ""), and its critical pressure P_c or the
#: flat loss-of-tension voltage φ_c (None where not known).
Explain = Callable[..., tuple]


def newton_at(m: Membrane, x0, P: float, phi: float, max_iter: int = 25) -> NewtonResult:
    """Newton from x0 at loads (P, φ): ‖F‖∞ < 1e-11 relative to `newton.tangent_scale`."""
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


@dataclass
class Loading:
    """The loading path s·(P, φ) of membrane `m`, and the work done on it so far."""

    m: Membrane
    P: float
    phi: float
    iterations: int = 0
    steps: int = 0
    continuation: int = 0

    def newton(self, x0, P: float, phi: float, max_iter: int = 25) -> NewtonResult:
        """`newton_at`, counting its iterations."""
        res = newton_at(self.m, x0, P, phi, max_iter=max_iter)
        self.iterations += res.iterations
        return res

    def attempt(self, x0, s: float):
        """The stable state Newton reaches from x0 at load fraction s, or None."""
        # a full step may need many iterations; a failed small step is cut short
        res = self.newton(x0, s * self.P, s * self.phi, max_iter=25 if self.steps < 2 else 12)
        if res.converged and banded.is_positive_definite(res.tangent, self.m.bandwidth):
            return res.x
        return None

    def stats(self, elapsed: float) -> SolveStats:
        return SolveStats(self.iterations, self.steps, self.continuation, elapsed, self.m.n_dof)


def equilibrium_by_loading(
    m: Membrane,
    P: float,
    phi: float,
    *,
    explain: Explain,
    initial=None,
    min_step: float = 1e-3,
    stretch_limit: float | None = None,
    harmonics=None,
) -> Equilibrium:
    """The stable equilibrium at (P, φ) reached by loading (see `solve.solve_equilibrium`,
    which checks the arguments; here they are taken as valid).  The steps follow the
    axisymmetric branch (r–z tangent positive definite); `harmonics` is what the
    result's `Equilibrium.stable` checks."""
    t0 = time.perf_counter()
    path = Loading(m, P, phi)
    x = None
    branch, note = "loading", ""
    if initial is not None:
        x = path.attempt(initial, 1.0)
        path.steps += 1
        if x is not None:
            branch, note = "initial", "the stable state reached from the given initial state"
    if x is None and P == 0.0 and phi == 0.0:
        x = m.flat_state()  # the unloaded state, an exact equilibrium for any λ0
        branch = "unloaded"
    if x is None:
        x, branch, note = _load_from_flat(path, min_step, stretch_limit, explain)
    elapsed = time.perf_counter() - t0
    return build_equilibrium(
        m, x, P, phi, stats=path.stats(elapsed), branch=branch, note=note, harmonics=harmonics
    )


def _load_from_flat(path: Loading, min_step: float, stretch_limit, explain: Explain):
    """(x, branch, note) of the state reached by loading from the flat state."""
    m, P, phi = path.m, path.P, path.phi
    s, ds = 0.0, 1.0
    xs = m.flat_state()
    if not _flat_is_stiff(m):
        # λ0 ≈ 1: the flat state has no transverse stiffness, so loading cannot
        # start from it; start from a cap-shaped guess at a fraction of the load
        xs, s = _slack_start(path)
        path.steps += 1
        if xs is None:
            raise _no_slack_start(m, P, phi)
        ds = 1.0 - s if s < 1.0 else 1.0
    xs, s = _step_load(path, xs, s, ds, min_step)
    if s < 1.0 and P == 0.0:
        # voltage alone keeps the membrane flat: past the loss of tension nothing holds
        text, _, phi_flat = explain(m, P, phi)
        raise NoEquilibriumError(
            f"no stable equilibrium at pressure={P:g}, voltage={phi:g} for "
            f"prestretch={m.prestretch:g}: the load is beyond the critical state" + text,
            reached={"pressure": 0.0, "voltage": s * phi, "fraction": s},
            pressure=P,
            voltage=phi,
            critical_voltage=phi_flat,
        )
    if s < 1.0:
        return continue_to_load(path, xs, s, stretch_limit, explain)
    return xs, "loading", ""


def _step_load(path: Loading, xs, s: float, ds: float, min_step: float):
    """Load steps from the stable state xs at fraction s towards s = 1: (x, s) reached.

    A step that converges to a stable state doubles the next; one that does not is
    halved, until it falls below `min_step`.  The predictor is the secant through the
    last two states.
    """
    x_prev, s_prev = None, None
    while s < 1.0:
        s_try = min(1.0, s + ds)
        pred = xs if x_prev is None else xs + (s_try - s) / (s - s_prev) * (xs - x_prev)
        xn = path.attempt(pred, s_try)
        path.steps += 1
        if xn is not None:
            x_prev, s_prev, xs, s = xs, s, xn, s_try
            ds *= 2.0
        else:
            ds *= 0.5
            if ds < min_step:
                break
    return xs, s


def _no_slack_start(m: Membrane, P: float, phi: float) -> NoEquilibriumError:
    """The refusal when no cap-shaped start of a slack membrane converges."""
    return NoEquilibriumError(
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


def _flat_is_stiff(m: Membrane) -> bool:
    """Whether the unloaded flat state is a stable start (positive transverse tension)."""
    x = m.flat_state()
    K = m.residual_and_tangent(x, 0.0, 0.0)[1]
    return banded.is_positive_definite(K, m.bandwidth) and m.prestretch > 1.0 + 1e-6


def _slack_start(path: Loading):
    """First stable state of a slack membrane: caps of height ~ (sP)^(1/3).

    A membrane without prestretch deflects as P^(1/3) (its stiffness comes from
    the stretching the deflection itself causes).  Returns (x, s) or (None, 0).
    """
    m, P = path.m, path.P
    if P <= 0.0:
        return None, 0.0
    for s in (1.0, 0.3, 0.1, 0.03, 0.01):
        for c in (0.6, 0.3, 1.2):
            x = path.attempt(m.cap_state(c * (s * P) ** (1 / 3)), s)
            if x is not None:
                return x, s
    return None, 0.0
