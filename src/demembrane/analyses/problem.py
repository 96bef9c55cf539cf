"""The membrane's equilibrium F(x; μ) = ∂Π/∂x = 0 in one load parameter μ.

The physics-free solvers (`solvers.continuation`, `solvers.fold`) take a problem as three
callables (`LoadProblem`): F and its tangent K = ∂F/∂x, F alone, and ∂F/∂μ.  μ is the
pressure P, the voltage φ or the prestretch λ0 with the other loads fixed
(`load_problem`), or the magnitude of the load along a ray (P, φ) = μ·(e_P, e_φ)
(`ray_problem`).  All values are normalised (docs/model.md, Normalisation).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from ..errors import InputError
from ..membrane import Membrane

#: The load parameters a path can be traced in.
PARAMETERS = ("pressure", "voltage", "prestretch")


class LoadProblem(NamedTuple):
    """F(x; μ) = 0 for the solvers: ``fun(x, μ) -> (F, K band)``, ``resid(x, μ) -> F``,
    ``dfun(x, μ) -> ∂F/∂μ``."""

    fun: Callable
    resid: Callable
    dfun: Callable


def load_problem(m: Membrane, parameter: str, fixed) -> LoadProblem:
    """F(x; μ) with μ the `parameter` and the other loads `fixed`.

    `fixed` is the voltage φ for a pressure path, the pressure P for a voltage path and
    the pair (P, φ) for a prestretch path.  ∂F/∂P = −∇v/(2π) is exact; ∂F/∂φ and ∂F/∂λ0
    are central differences of step 1e-6 (F is smooth in both).
    """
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
        raise InputError(
            f"parameter must be one of {', '.join(PARAMETERS)}, got {parameter!r}",
            parameter="parameter",
        )
    return LoadProblem(fun, resid, dfun)


def ray_problem(m: Membrane, eP: float, ef: float) -> LoadProblem:
    """F(x; μ) along the loading ray (P, φ) = μ·(e_P, e_φ), μ the load magnitude.

    ∂F/∂μ = e_P ∂F/∂P + e_φ ∂F/∂φ, the second term by a central difference in φ of step
    1e-6 (F is smooth in φ; only the Jacobian uses it).
    """

    def fun(x, mu):
        return m.residual_and_tangent(x, mu * eP, mu * ef)

    def resid(x, mu):
        return m.residual(x, mu * eP, mu * ef)

    def dfun(x, mu, h=1e-6):
        d = eP * m.dresidual_dpressure(x)
        if ef:
            f = mu * ef
            d = d + ef * (m.residual(x, mu * eP, f + h) - m.residual(x, mu * eP, f - h)) / (2 * h)
        return d

    return LoadProblem(fun, resid, dfun)


def setting(m: Membrane, parameter: str, mu: float, fixed) -> tuple[Membrane, float, float]:
    """(membrane, P, φ) at the value μ of `parameter` (see `load_problem` for `fixed`)."""
    if parameter == "pressure":
        return m, mu, fixed
    if parameter == "voltage":
        return m, fixed, mu
    return m.with_prestretch(mu), fixed[0], fixed[1]


def locking_stretch(m: Membrane) -> float:
    """The material's equibiaxial limit stretch (the Gent lock, …); inf if it has none."""
    lam = getattr(getattr(m.material, "limit", None), "equibiaxial", None)
    return float(lam) if lam is not None and np.isfinite(lam) else np.inf


def default_stretch_limit(m: Membrane) -> float:
    """Apex stretch up to which a loading path is searched for a return of the load or
    for a limit point.

    A material with a bounded domain (the Gent lock, Arruda–Boyce locking) stiffens
    without bound before its equibiaxial limit, so the loading path must come back
    before it (5% margin: the apex node may pass it slightly while every Gauss point is
    inside); one without (neo-Hookean, Mooney–Rivlin) is followed to max(10, 3λ0), far
    past the neo-Hookean peak, whose apex stretch is about 2λ0 for a large prestretch,
    where the pressure only falls.
    """
    locked = locking_stretch(m)
    if np.isfinite(locked):
        return 1.05 * locked
    return max(10.0, 3.0 * m.prestretch)
